/**
 * What a biped's walk looks like against how robust it is (session 29). For each run's best,
 * from its nominal episode:
 * - the stride period: the fitness's step period, the mean time between two counted steps of one foot;
 * - the mirror residual: how far the right leg is from repeating the left leg's motion, shifted
 *   by the best lag in 0.1–1.5 s (joint angles as the network sees them, means removed, from 2 s
 *   to 8 s): 0 for a mirror-symmetric gait, about 1 for no resemblance;
 * - the posture offset: the mean over hip, knee and ankle of |left's mean angle − right's|, in
 *   the network's units (±1 spans a joint's range);
 * - the lateral centre of mass: its mean position from the feet's midpoint along the pelvis's
 *   left axis, in half the feet's spacing along it (+1: over the left foot), from 1 s to 9 s;
 * - robustness: the share of the 40 disturbed starts of the robustness series it still walks 3 m from.
 * Then Spearman's ρ of each measure against robustness over the gaits that walk: 3 m without a
 * penalty in the nominal episode, made on the model as it is now (by the run file's fingerprint):
 *   npx tsx scripts/gait-shape.ts experiments/biped/*.json experiments/results/runs/biped-*.run.json
 */
import { sampleRankCorrelation } from 'simple-statistics';
import { isSameModel } from '../src/characters/registry.ts';
import { defaultCriteria, penaltyFree, robustness } from '../src/sim/assess.ts';
import { inputOffsets } from '../src/sim/sensors.ts';
import { eachRun } from './each-run.ts';

const MEASURES = ['period', 'mirror', 'posture', 'lateral'] as const;
type Shape = Record<(typeof MEASURES)[number] | 'robustness', number>;
const shapes: Shape[] = [];

/** The least misfit, over the lags (physics steps) of the right leg behind the left, of the right leg's angles to the left's, means removed, as a share of their spread. */
function mirrorResidual(angles: Float64Array[], legJoints: number, from: number, to: number, lags: [number, number]): number {
  let best = Infinity;
  const n = to - from;
  for (let lag = lags[0]; lag <= lags[1]; lag++) {
    let misfit = 0;
    let spread = 0;
    for (let j = 0; j < legJoints; j++) {
      let meanL = 0;
      let meanR = 0;
      for (let t = from; t < to; t++) {
        meanL += angles[t][j];
        meanR += angles[t + lag][j + legJoints];
      }
      meanL /= n;
      meanR /= n;
      for (let t = from; t < to; t++) {
        const l = angles[t][j] - meanL;
        const r = angles[t + lag][j + legJoints] - meanR;
        misfit += (l - r) ** 2;
        spread += l * l + r * r;
      }
    }
    best = Math.min(best, misfit / spread);
  }
  return best;
}

await eachRun(process.argv.slice(2), (file, runner, genome, model) => {
  const { spec, sim } = runner;
  if (spec.feet.length !== 2) return console.log(`${file}: skipped, not a biped`);
  // A run file without a fingerprint may be older than the model (the hips were 0.2 m apart until session 8).
  if (!isSameModel(spec.id, model)) return console.log(`${file}: skipped, made on ${model === undefined ? 'a model it does not record' : `another model (${model})`}`);
  const dt = sim.timestep;
  const { angles: first, contacts: end } = inputOffsets(spec);
  const legJoints = (end - first) / 2; // the left leg's joints, then the right's (biped.ts)
  const [footL, footR] = spec.feet.map((f) => sim.id('body', f.name));
  const angles: Float64Array[] = [];
  const lateral: number[] = [];
  const { terms } = runner.run(genome, (s, _network, inputs) => {
    angles.push(Float64Array.from(inputs.subarray(first, end)));
    const x = s.data.xpos as Float64Array;
    const com = s.data.subtree_com as Float64Array; // of the world body: the whole character
    // The pelvis's (the root body's) left axis, level: with 1-DOF hips the legs move in planes square to it.
    const xmat = s.data.xmat as Float64Array;
    const norm = Math.hypot(xmat[9 + 1], xmat[9 + 4]);
    const ax = xmat[9 + 1] / norm;
    const ay = xmat[9 + 4] / norm;
    const half = ((x[3 * footL] - x[3 * footR]) * ax + (x[3 * footL + 1] - x[3 * footR + 1]) * ay) / 2;
    const mx = (x[3 * footL] + x[3 * footR]) / 2;
    const my = (x[3 * footL + 1] + x[3 * footR + 1]) / 2;
    lateral.push(((com[0] - mx) * ax + (com[1] - my) * ay) / half);
  });
  const steps = (seconds: number): number => Math.round(seconds / dt);
  if (angles.length < steps(9.5) || terms.distance < 3 || !penaltyFree(terms)) return console.log(`${file}: skipped, does not walk 3 m without a penalty`);
  let posture = 0;
  for (let j = 0; j < legJoints; j++) {
    let difference = 0;
    for (const a of angles) difference += a[j] - a[j + legJoints];
    posture += Math.abs(difference / angles.length) / legJoints;
  }
  const window = lateral.slice(steps(1), steps(9));
  const shape: Shape = {
    period: terms.stepPeriod,
    mirror: mirrorResidual(angles, legJoints, steps(2), steps(8), [steps(0.1), steps(1.5)]),
    posture,
    lateral: window.reduce((a, b) => a + b, 0) / window.length,
    robustness: robustness(runner, genome, defaultCriteria(spec.id, runner.settings.fitness.command)),
  };
  shapes.push(shape);
  const f = (x: number): string => x.toFixed(3);
  console.log(`${file}: period ${shape.period.toFixed(2)} s, mirror residual ${f(shape.mirror)}, posture offset ${f(shape.posture)}, lateral COM ${f(shape.lateral)}, robustness ${Math.round(100 * shape.robustness)} % of 40`);
});

if (shapes.length >= 3) {
  const robust = shapes.map((s) => s.robustness);
  const rho = MEASURES.map((m) => `${m} ${sampleRankCorrelation(shapes.map((s) => (m === 'lateral' ? Math.abs(s[m]) : s[m])), robust).toFixed(2)}`);
  console.log(`Spearman's ρ against robustness over ${shapes.length} gaits (the lateral COM's size): ${rho.join(', ')}`);
}
