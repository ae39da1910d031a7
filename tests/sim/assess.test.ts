import fc from 'fast-check';
import { afterAll, describe, expect, it } from 'vitest';
import { getCharacter } from '../../src/characters/registry.ts';
import { createCharacterSim } from '../../src/characters/model-xml-node.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import { assessGait, assessmentStart, bipedGait, checkEpisode, gaitName, defaultCriteria, pairPhases, quadrupedGait, reaches, rhythmOf, robustness, type Footfall } from '../../src/sim/assess.ts';
import { emptyTerms } from '../../src/core/fitness.ts';
import { mirrorGenome } from '../../src/core/mirror.ts';
import { mirrorFor } from '../../src/evaluate/evolution.ts';
import { controllerShape } from '../../src/sim/sensors.ts';
import { keptRun, shippedRun } from '../fixtures/shipped.ts';
import { PERTURBATION } from '../../src/sim/perturb.ts';
import { EpisodeRunner } from '../../src/sim/episode.ts';
import type { Sim } from '../../src/sim/sim.ts';
import { loadMujoco } from '../../wasm/mujoco.ts';
import { testSettings } from '../fixtures/settings.ts';
import { cloneSettings } from '../../src/core/settings.ts';

const sims: Sim[] = [];
afterAll(() => sims.forEach((s) => s.dispose()));

async function runnerFor(id: string, seconds = 3) {
  const spec = getCharacter(id);
  const sim = createCharacterSim(await loadMujoco(), spec);
  sims.push(sim);
  return new EpisodeRunner(sim, spec, testSettings(id, { seconds }));
}

describe('rhythmOf', () => {
  it('gives the median same-foot interval and the longest silence after the first second', () => {
    const r = rhythmOf([[0.5, 1.5, 2.5, 3.5], [1.0, 2.0, 3.0]], 5);
    expect(r.touchdowns).toBe(7);
    expect(r.period).toBeCloseTo(1, 12);
    expect(r.maxGap).toBeCloseTo(1.5, 12); // from 3.5 to the end at 5
  });

  it('counts a character that never lifts a foot as without rhythm', () => {
    const r = rhythmOf([[], []], 10);
    expect(r.touchdowns).toBe(0);
    expect(r.period).toBeNaN();
    expect(r.maxGap).toBe(9);
  });
});

/** Each of the quadruped's feet (front left, front right, rear left, rear right) in its mirror image, left and right swapped. */
const MIRRORED_FEET = [1, 0, 3, 2];

/** A footfall whose feet land at these phases of one cycle (the first foot's at 0), every pair's phase their difference. */
function footfallOf(dutyFactors: number[], phases: number[], flight?: number): Footfall {
  const pairs = phases.map((pi) => phases.map((pj) => (((pj - pi) % 1) + 1) % 1));
  return { dutyFactors, pairPhases: pairs, flight: flight ?? 0 };
}

describe('the footfall', () => {
  it("places each foot's touchdowns in the other's cycles and the other's in its own, in phase across the wrap", () => {
    const left = [1, 2, 3, 4, 5];
    const p = pairPhases([left, [1.5, 2.5, 3.5, 4.5], [1.98, 3.01, 3.99, 5.02]]);
    expect(p[0][0]).toBe(0);
    expect(p[0][1]).toBeCloseTo(0.5, 12);
    expect(p[1][0]).toBeCloseTo(0.5, 12);
    expect(Math.min(p[0][2], 1 - p[0][2])).toBeLessThan(0.02); // just before and just after the left foot
    for (let i = 0; i < 3; i++) for (let j = i + 1; j < 3; j++) expect(p[j][i]).toBe(1 - p[i][j] === 1 ? 0 : 1 - p[i][j]);
    expect(pairPhases([[2], [2.5]])).toEqual([[NaN, NaN], [NaN, NaN]]); // no whole cycle of either foot
    const once = pairPhases([left, [3]]); // one touchdown, with the left foot's third: a phase, but no cycle of its own
    expect(once[0][1]).toBeCloseTo(0, 12);
    expect(once[1][1]).toBeNaN();
    expect(pairPhases([[1, 2], [3, 4]])[0][1]).toBeNaN(); // neither lands within the other's cycle
  });

  it('gives every pair a phase in [0, 1) or none, one minus its reverse, and relabelled feet the relabelled matrix', () => {
    const foot = fc.uniqueArray(fc.double({ min: 0, max: 10, noNaN: true }), { maxLength: 12 }).map((ts) => ts.sort((a, b) => a - b));
    fc.assert(
      fc.property(fc.array(foot, { minLength: 1, maxLength: 4 }), fc.array(fc.integer(), { minLength: 4, maxLength: 4 }), (touchdowns, keys) => {
        const p = pairPhases(touchdowns);
        const n = touchdowns.length;
        for (let i = 0; i < n; i++) {
          expect(p[i][i]).toBe(touchdowns[i].length >= 2 ? 0 : NaN);
          for (let j = 0; j < n; j++) {
            if (i === j) continue;
            if (Number.isNaN(p[i][j])) expect(p[j][i]).toBeNaN();
            else {
              expect(p[i][j]).toBeGreaterThanOrEqual(0);
              expect(p[i][j]).toBeLessThan(1);
              if (i < j) expect(p[j][i]).toBe(1 - p[i][j] === 1 ? 0 : 1 - p[i][j]);
            }
          }
        }
        // The feet in another order (by the keys): each pair's phase is that pair's, measured from the other end or not (to rounding).
        const order = [...Array(n).keys()].sort((a, b) => keys[a] - keys[b] || a - b);
        const q = pairPhases(order.map((f) => touchdowns[f]));
        for (let a = 0; a < n; a++) {
          for (let b = 0; b < n; b++) {
            const [x, y] = [q[a][b], p[order[a]][order[b]]];
            if (Number.isNaN(y)) expect(x).toBeNaN();
            else expect(Math.min(Math.abs(x - y), 1 - Math.abs(x - y))).toBeLessThan(1e-9);
          }
        }
      }),
    );
  });

  it('measures a foot against one that lands more often, and the other way round: the same phase', () => {
    // The second foot lands a quarter cycle after every other touchdown of the first: placed in
    // the first foot's cycles it reads 0.25; the first foot's touchdowns in its cycles read 0.375
    // and 0.875, half a cycle apart, and cancel.
    const first = [1, 2, 3, 4, 5, 6, 7, 8, 9];
    const second = [1.25, 3.25, 5.25, 7.25];
    const forward = pairPhases([first, second]);
    const reversed = pairPhases([second, first]);
    expect(forward[0][1]).toBeCloseTo(0.25, 12);
    expect(reversed[1][0]).toBeCloseTo(forward[0][1], 12);
    expect(reversed[0][1]).toBeCloseTo(forward[1][0], 12);
  });

  it('names a two-footed gait by its phase and duty factors', () => {
    expect(bipedGait(footfallOf([0.6, 0.62], [0, 0.52]))).toBe('walk');
    expect(bipedGait(footfallOf([0.6, 0.45], [0, 0.45]))).toBe('run');
    expect(bipedGait(footfallOf([0.3, 0.3], [0, 0.95]))).toBe('hop');
    expect(bipedGait(footfallOf([0.7, 0.6], [0, 0.22]))).toBe('skip');
    expect(bipedGait(footfallOf([0.7, 0.6], [0, 0.78]))).toBe('skip'); // its mirror image
    expect(bipedGait(footfallOf([1, 1], [NaN, NaN]))).toBe('none');
    expect(bipedGait(footfallOf([0.5], [0]))).toBe('none');
  });

  it('names a four-footed gait by its phases (front left, front right, rear left, rear right)', () => {
    const gait = (...phases: number[]) => quadrupedGait(footfallOf([0.5, 0.5, 0.5, 0.5], phases));
    expect(gait(0, 0.5, 0.5, 0)).toBe('trot');
    expect(gait(0, 0.5, 0.62, 0.12)).toBe('trot'); // the mirrored quadruped's seed 1 (session 46)
    expect(gait(0, 0.55, 0.02, 0.45)).toBe('pace');
    expect(gait(0, 0.5, 0.75, 0.25)).toBe('walk');
    expect(gait(0, 0.45, 0.3, 0.8)).toBe('walk');
    expect(quadrupedGait(footfallOf([0.38, 0.38, 0.3, 0.3], [0, 0.5, 0.86, 0.35], 0.25))).toBe('running walk'); // the mirrored seed 5
    expect(quadrupedGait(footfallOf([0.51, 0.51, 0.45, 0.46], [0, 0.5, 0.78, 0.28], 0))).toBe('walk'); // seed 4
    expect(gait(0.02, 0.98, 0.5, 0.55)).toBe('bound'); // the front left's phase wraps: 0.98 lands with it
    expect(gait(0, 0, 0.27, 0.27)).toBe('bound'); // the rear pair a quarter cycle behind (the swap-mirrored seed 1, session 46)
    expect(gait(0, 0.05, 0.95, 0)).toBe('pronk');
    expect(gait(0, 0.87, 0.74, 0.89)).toBeUndefined(); // the default preset's seed 2: its front feet 0.13 apart
    expect(gait(0, 0.5, 0.21, 0.21)).toBeUndefined(); // its seed 4: the rear feet together, the front ones apart
    expect(gait(0, 0.5, 0.5, NaN)).toBeUndefined();
    expect(quadrupedGait(footfallOf([0.5, 0.5, 0.05, 0.5], [0, 0.5, 0.5, 0]))).toBeUndefined(); // a foot held up
    expect(gait(0, 0.5)).toBeUndefined();
  });

  it('reads a pattern from every pair: one side trotting and the other pacing is neither', () => {
    // The left side's lag 0.5, the right side's 0: measured against the front left alone, the rear
    // left says trot and the rear right's lag behind it says symmetrical.
    const p = footfallOf([0.5, 0.5, 0.5, 0.5], [0, 0.5, 0.5, 0]).pairPhases;
    p[1][3] = 0;
    p[3][1] = 0;
    expect(quadrupedGait({ dutyFactors: [0.5, 0.5, 0.5, 0.5], pairPhases: p })).toBeUndefined();
  });

  it('gives a gait and its mirror image one name', () => {
    const mirrored = (f: Footfall): Footfall => {
      const swap = MIRRORED_FEET;
      return { ...f, dutyFactors: swap.map((k) => f.dutyFactors[k]), pairPhases: swap.map((i) => swap.map((j) => f.pairPhases[i][j])) };
    };
    // Footfalls near each pattern, every pair's phase then moved on its own (as measured ones are).
    const patterns = [[0, 0.5, 0.5, 0], [0, 0.5, 0, 0.5], [0, 0.5, 0.75, 0.25], [0, 0.5, 0.25, 0.75], [0, 0, 0.3, 0.3], [0, 0, 0, 0]];
    const rng = createRng(11);
    const names = new Set<string>();
    for (let n = 0; n < 3000; n++) {
      const f = footfallOf([0.5, 0.5, 0.5, 0.5], patterns[n % patterns.length].map((x) => x + rng.uniform(-0.15, 0.15)), n % 2 ? 0.2 : 0);
      for (let i = 0; i < 4; i++) {
        for (let j = i + 1; j < 4; j++) {
          const moved = (((f.pairPhases[i][j] + rng.uniform(-0.1, 0.1)) % 1) + 1) % 1;
          f.pairPhases[i][j] = moved;
          f.pairPhases[j][i] = 1 - moved;
        }
      }
      names.add(gaitName(f));
      expect(gaitName(mirrored(f))).toBe(gaitName(f));
    }
    expect([...names].sort()).toEqual(['bound', 'on 4 of 4 feet', 'pace', 'pronk', 'running walk', 'trot', 'walk']);
  });

  it("names any gait for the table: a hop on one foot, a biped's by its phase, a quadruped's by its phases, and how many feet the others use", () => {
    expect(gaitName(footfallOf([0.36], [0]))).toBe('hop');
    expect(gaitName(footfallOf([1], [NaN]))).toBe('none');
    expect(gaitName(footfallOf([0.3, 0.3], [0, 0.02]))).toBe('hop');
    expect(gaitName(footfallOf([0.86, 0.49, 0, 0.57], [0, 0.58, NaN, 0.09]))).toBe('on 3 of 4 feet');
    expect(gaitName(footfallOf([0.48, 0.56, 0.85, 0.6], [0, 0.5, 0.21, 0.21]))).toBe('on 4 of 4 feet');
    expect(gaitName(footfallOf([0.52, 0.53, 0.57, 0.56], [0, 0.5, 0.62, 0.12]))).toBe('trot');
  });

  it("tells the shipped biped, which walks, from the preset's seed 5, which meets every criterion hopping on both feet", async () => {
    // Session 35: the rhythm the criteria ask is met by a hop as well as by a walk.
    const spec = getCharacter('biped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const gaitOf = (file: ReturnType<typeof shippedRun>): string => bipedGait(checkEpisode(new EpisodeRunner(sim, spec, file.settings), Float32Array.from(file.best.genome)).footfall);
    expect(gaitOf(shippedRun('biped'))).toBe('walk');
    expect(gaitOf(keptRun('experiments/results/runs/biped-default-seed5.run.json', 'biped'))).toBe('hop');
  });

  it('tells the shipped quadruped trot, tied left to right, from the untied gaits', async () => {
    // Session 46: the antiphase mirror; the untied row's (the preset until session 47) seed 3 walks on three feet, seed 2 on four in no pattern.
    const spec = getCharacter('quadruped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const check = (file: ReturnType<typeof keptRun>) => checkEpisode(new EpisodeRunner(sim, spec, file.settings), Float32Array.from(file.best.genome));
    const trot = keptRun('public/genomes/quadruped-trot.json', 'quadruped');
    const mirror = mirrorFor(trot.settings, spec, controllerShape(spec, trot.settings.controller))!;
    const genome = Float32Array.from(trot.best.genome);
    expect(mirrorGenome(mirror, Float32Array.from(genome))).toEqual(genome);
    const episode = check(trot);
    expect([episode.terms.distance, episode.terms.sumZ]).toEqual([trot.best.terms.distance, trot.best.terms.sumZ]); // as recorded, bit for bit
    expect(gaitName(episode.footfall)).toBe('trot');
    expect(episode.terms.postureOffset).toBeLessThan(0.01);
    expect(gaitName(check(keptRun('experiments/results/runs/quadruped-untied-seed3.run.json', 'quadruped')).footfall)).toBe('on 3 of 4 feet');
    const limp = check(keptRun('experiments/results/runs/quadruped-untied-seed2.run.json', 'quadruped'));
    expect(gaitName(limp.footfall)).toBe('on 4 of 4 feet');
    expect(limp.terms.postureOffset).toBeGreaterThan(0.1);
  });

  it("the shipped quadruped's left turn, tied left to right, trots left and, told to turn right, trots right (session 50)", async () => {
    const spec = getCharacter('quadruped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const turn = keptRun('public/genomes/quadruped-left.json', 'quadruped');
    expect(turn.settings.controller).toMatchObject({ mirror: 'antiphase', turnInput: true });
    expect(turn.settings.fitness.command).toBe('left');
    const genome = Float32Array.from(turn.best.genome);
    for (const command of ['left', 'right'] as const) {
      const settings = cloneSettings(turn.settings);
      settings.fitness.command = command;
      const a = assessGait(new EpisodeRunner(sim, spec, settings), genome, defaultCriteria('quadruped', command));
      expect(a.success, command).toBe(true);
      expect(gaitName(a.nominal.footfall), command).toBe('trot');
      if (command === 'left') expect([a.nominal.terms.distance, a.nominal.terms.sumZ]).toEqual([turn.best.terms.distance, turn.best.terms.sumZ]); // as recorded, bit for bit
    }
  });

  it("reads a tied turner's right turn, its left turn's mirror image, as the mirror image of its footfall, and names both alike", async () => {
    // Session 50's seed 1: its right turn is its left turn with left and right swapped, bit for
    // bit. Measured against the front left foot alone, it read a trot one way and no pattern the other.
    const spec = getCharacter('quadruped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const turner = keptRun('experiments/quadruped/q-anti-turn-left-s1.json', 'quadruped');
    const genome = Float32Array.from(turner.best.genome);
    const [left, right] = (['left', 'right'] as const).map((command) => {
      const settings = cloneSettings(turner.settings);
      settings.fitness.command = command;
      return checkEpisode(new EpisodeRunner(sim, spec, settings), genome).footfall;
    });
    const swap = MIRRORED_FEET;
    expect(right.dutyFactors).toEqual(swap.map((k) => left.dutyFactors[k]));
    swap.forEach((i, a) => swap.forEach((j, b) => expect(right.pairPhases[a][b]).toBeCloseTo(left.pairPhases[i][j], 12)));
    expect(gaitName(right)).toBe(gaitName(left));
  });
});

describe('disturbed starts', () => {
  it('are seeded, small and different from each other', async () => {
    const runner = await runnerFor('biped');
    const a = assessmentStart(runner, 7, 0);
    expect(assessmentStart(runner, 7, 0)).toEqual(a);
    expect(assessmentStart(runner, 7, 1).jointOffsets).not.toEqual(a.jointOffsets);
    const { ctrlLo, ctrlHi } = runner.map;
    Array.from(a.jointOffsets!).forEach((o, k) => expect(Math.abs(o)).toBeLessThanOrEqual(PERTURBATION.jointFraction * (ctrlHi[k] - ctrlLo[k])));
    expect(Math.hypot(...a.push!)).toBeCloseTo(PERTURBATION.pushSpeed, 12);
  });

  it('change the episode, and the same disturbance replays bit for bit', async () => {
    const runner = await runnerFor('quadruped');
    const genome = centerCrossingGenome(runner.shape, createRng(2), { targetPeriod: 0.8 });
    const start = assessmentStart(runner, 1, 0);
    const nominal = checkEpisode(runner, genome);
    const first = checkEpisode(runner, genome, start);
    const again = checkEpisode(runner, genome, start);
    expect(again.terms).toEqual(first.terms);
    expect(first.terms.sumZ).not.toBe(nominal.terms.sumZ);
    // The nominal episode is unaffected by the disturbed ones run before it.
    expect(checkEpisode(runner, genome).terms).toEqual(nominal.terms);
  });

  it('refuse offsets of the wrong length', async () => {
    const runner = await runnerFor('monoped');
    const genome = centerCrossingGenome(runner.shape, createRng(2), { targetPeriod: 0.8 });
    expect(() => runner.run(genome, undefined, { jointOffsets: [0.1] })).toThrow(/needs 3 joint offsets/);
  });
});

describe('assessGait', () => {
  it('fails an untrained controller on distance and says why', async () => {
    const runner = await runnerFor('biped');
    const genome = centerCrossingGenome(runner.shape, createRng(5), { targetPeriod: 0.8 });
    const a = assessGait(runner, genome, defaultCriteria('biped', 'forward'));
    expect(a.perturbed).toHaveLength(5);
    expect(a.passes.distance).toBe(false);
    expect(a.success).toBe(false);
    expect(a.passes.straight).toBe(true); // not asked of the biped
  });
});

describe('reaches', () => {
  it('asks a disturbed start walking forward for the distance alone, and a turn to stay on its arc as well', () => {
    const terms = { ...emptyTerms(), distance: 3.2, headingError: 40 };
    expect(reaches(terms, defaultCriteria('quadruped', 'forward'))).toBe(true);
    expect(reaches({ ...terms, distance: 2.9, headingError: 0 }, defaultCriteria('quadruped', 'forward'))).toBe(false);
    expect(reaches(terms, defaultCriteria('quadruped', 'left'))).toBe(false);
    expect(reaches({ ...terms, headingError: 15 }, defaultCriteria('biped', 'right'))).toBe(true);
  });

  it('refuses a disturbed turn that circles tighter than the arc: 9 m "along" it in 10 s, 18° off its chord', async () => {
    // The quadruped's right turn of session 22, seed 3: from the fifth disturbed start it turns
    // so tightly that it sweeps 260° about the arc's centre, which read as 9.1 m along the arc.
    const file = keptRun('experiments/robust/q-preset-right-s3.json', 'quadruped');
    const spec = getCharacter('quadruped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const runner = new EpisodeRunner(sim, spec, file.settings);
    const criteria = defaultCriteria('quadruped', 'right');
    const a = assessGait(runner, Float32Array.from(file.best.genome), criteria);
    const circling = a.perturbed[4].terms;
    expect(circling.distance).toBeGreaterThan(9);
    expect(circling.headingError).toBeGreaterThan(15);
    expect(reaches(circling, criteria)).toBe(false);
    expect(a.perturbed.filter((c) => reaches(c.terms, criteria))).toHaveLength(4);
    expect(a.success).toBe(true); // 4 of 5 is still enough
  });
});

describe('EpisodeRunner.evaluate with several trials', () => {
  it('is the nominal episode alone by default, and the mean over fixed disturbed starts otherwise', async () => {
    const spec = getCharacter('biped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const settings = testSettings('biped', { seconds: 2 });
    const genome = centerCrossingGenome(new EpisodeRunner(sim, spec, settings).shape, createRng(9), { targetPeriod: 0.8 });
    const single = new EpisodeRunner(sim, spec, settings);
    expect(single.trialStarts).toHaveLength(0);
    expect(single.evaluate(genome)).toEqual(single.run(genome));

    settings.evolution.trials = 3;
    const triple = new EpisodeRunner(sim, spec, settings);
    expect(triple.trialStarts).toHaveLength(2);
    const runs = [triple.run(genome), ...triple.trialStarts.map((s) => triple.run(genome, undefined, s))];
    const result = triple.evaluate(genome);
    expect(result.terms).toEqual(runs[0].terms);
    expect(result.fitness).toBe((runs[0].fitness + runs[1].fitness + runs[2].fitness) / 3);
    expect(new Set(runs.map((r) => r.terms.sumZ)).size).toBe(3);
    // Another runner (another worker) meets the same disturbances.
    expect(new EpisodeRunner(sim, spec, settings).evaluate(genome)).toEqual(result);
  });
});

describe('robustness', () => {
  it('is the share of further disturbed starts a gait still travels from: high for the shipped hopper, none for a standing controller', async () => {
    const file = shippedRun('monoped');
    const spec = getCharacter('monoped');
    const sim = createCharacterSim(await loadMujoco(), spec);
    sims.push(sim);
    const runner = new EpisodeRunner(sim, spec, file.settings);
    const hopper = Float32Array.from(file.best.genome);
    const criteria = defaultCriteria('monoped', 'forward');
    const share = robustness(runner, hopper, criteria, 10);
    expect(share).toBeGreaterThanOrEqual(0.5);
    expect(share).toBeLessThanOrEqual(1);
    expect(robustness(runner, hopper, criteria, 10)).toBe(share);
    expect(robustness(runner, new Float32Array(hopper.length), criteria, 10)).toBe(0);
  });
});
