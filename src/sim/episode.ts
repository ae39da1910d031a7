/**
 * One episode: the controller drives a character from its initial pose for the episode's
 * length (or until a fall's grace period or an instability ends it) while the fitness
 * accumulates. An episode is a pure function of (genome, settings): same inputs, same terms,
 * bit for bit, in any thread.
 */
import type { CharacterSpec } from '../core/character.ts';
import { FitnessAccumulator, emptyTerms, score, type FitnessTerms } from '../core/fitness.ts';
import { Network, measureOscillation, type NetworkShape } from '../core/network.ts';
import type { Settings } from '../core/settings.ts';
import { characterShape, floorContact, mapSensors, readInputs, writeControls, type SensorMap } from './sensors.ts';
import type { Sim } from './sim.ts';

/** How often (in physics steps) MuJoCo's warning counters are read: a read costs about 16 µs. */
const WARNING_CHECK_INTERVAL = 250;

export interface EpisodeResult {
  terms: FitnessTerms;
  fitness: number;
}

/** Called after each physics step of a recorded episode (replays, trajectories, plots). */
export type StepObserver = (sim: Sim, network: Network, inputs: Float64Array) => void;

/**
 * Runs episodes of one character on one Sim, reusing its MjData. Resolve once, run many.
 */
export class EpisodeRunner {
  readonly map: SensorMap;
  readonly shape: NetworkShape;
  private readonly inputs: Float64Array;
  private readonly footForces: Float64Array;

  constructor(
    readonly sim: Sim,
    readonly spec: CharacterSpec,
    readonly settings: Settings,
  ) {
    this.map = mapSensors(sim, spec);
    this.shape = characterShape(spec, settings.controller.neurons);
    this.inputs = new Float64Array(this.map.inputs);
    this.footForces = new Float64Array(this.map.touchAdr.length);
  }

  run(genome: ArrayLike<number>, observe?: StepObserver): EpisodeResult {
    const { settings, sim, map, spec, inputs, footForces } = this;
    const network = new Network(this.shape, genome);
    if (settings.controller.eligibility && this.shape.neurons > 0 && !measureOscillation(this.shape, genome, { dt: sim.timestep }).oscillates) {
      const terms = emptyTerms({ ineligible: true });
      return { terms, fitness: score(terms, settings.fitness) };
    }
    sim.reset();
    const dt = sim.timestep;
    const { qpos, qvel, qacc, ctrl, xpos } = sim.views;
    const head = 3 * map.headBody;
    const fitness = new FitnessAccumulator(settings.fitness, footForces.length);
    readInputs(sim, map, inputs, footForces);
    fitness.begin(xpos[head], xpos[head + 1], xpos[head + 2], footForces);

    const sample = { hx: 0, hy: 0, hz: 0, sumSqAcc: 0, fallen: false, floorContact: false };
    const steps = Math.round(settings.episode.seconds / dt);
    const graceSteps = Math.round(settings.episode.fallGrace / dt);
    const nu = map.outputs;
    let fallStep = -1;
    let unstable = '';
    for (let step = 0; step < steps; step++) {
      writeControls(map, network.step(inputs, dt), ctrl);
      sim.step();

      unstable = instability(qpos, qvel, spec.maxJointSpeed);
      if (!unstable && (step + 1) % WARNING_CHECK_INTERVAL === 0) unstable = warningText(sim);
      readInputs(sim, map, inputs, footForces);
      let sumSq = 0;
      for (let k = 0; k < nu; k++) {
        const a = qacc[map.actuatedDof[k]];
        sumSq += a * a;
      }
      sample.hx = xpos[head];
      sample.hy = xpos[head + 1];
      sample.hz = xpos[head + 2];
      sample.sumSqAcc = sumSq;
      sample.fallen = sample.hz < spec.fallHeight;
      sample.floorContact = floorContact(sim, map);
      const penalty = sample.fallen || sample.floorContact || unstable !== '';
      fitness.addStep(dt, sample, footForces, penalty);
      observe?.(sim, network, inputs);
      if (unstable) break;
      if (sample.fallen && fallStep < 0) fallStep = step;
      if (fallStep >= 0 && step - fallStep >= graceSteps) break;
    }
    if (!unstable) unstable = warningText(sim);
    const terms = fitness.finish(xpos[head], xpos[head + 1], xpos[head + 2]);
    terms.unstable = unstable;
    return { terms, fitness: score(terms, settings.fitness) };
  }
}

/** A reason when the state is not finite or a dof moves implausibly fast, else ''. */
function instability(qpos: Float64Array, qvel: Float64Array, maxSpeed: number): string {
  for (let i = 0; i < qpos.length; i++) if (!Number.isFinite(qpos[i])) return 'non-finite position';
  for (let i = 0; i < qvel.length; i++) {
    const v = qvel[i];
    if (!(v <= maxSpeed && v >= -maxSpeed)) return Number.isFinite(v) ? `speed ${Math.abs(v).toFixed(1)} beyond ${maxSpeed}` : 'non-finite velocity';
  }
  return '';
}

function warningText(sim: Sim): string {
  const w = sim.warnings();
  const names = Object.keys(w);
  return names.length ? `MuJoCo warning ${names.map((n) => `${n} ×${w[n]}`).join(', ')}` : '';
}
