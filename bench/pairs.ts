/**
 * Explicit contact pairs against MuJoCo's broad phase (session 33): bare stepping of the fixed
 * control sequence on the model as it is, whose contacts are all listed as pairs, and on the
 * earlier version that left them to the contype/conaffinity filter (tests/fixtures/models/, the
 * same physics bit for bit: tests/characters/model-equivalence.test.ts), one repetition of
 * each in turn so that a busy machine hits them alike.
 */
import { readFileSync } from 'node:fs';
import { readModelXml } from '../src/characters/model-xml-node.ts';
import { getCharacter } from '../src/characters/registry.ts';
import { Sim } from '../src/sim/sim.ts';
import type { Mujoco } from '../wasm/mujoco.ts';
import { stepSequence, type MeasureOptions, type Workload } from './measure.ts';
import { summarise, type Summary } from './stats.ts';

export interface PairsMeasure {
  /** The earlier version's fingerprint. */
  earlier: string;
  /** Steps/s with the broad phase (the earlier version) and with the pairs (the model now). */
  broadPhase: Summary;
  pairs: Summary;
  /** pairs ÷ broad phase, the median of the repetitions' ratios. */
  speedup: number;
  /** Both end on the same state, bit for bit. */
  bitExact: boolean;
}

/** Undefined for a character without an equivalent earlier version. */
export function measurePairs(mj: Mujoco, w: Workload, o: MeasureOptions): PairsMeasure | undefined {
  const spec = getCharacter(w.character);
  const earlier = spec.equivalentFingerprints?.[0];
  if (!earlier) return undefined;
  const before = Sim.fromXml(mj, readFileSync(new URL(`../tests/fixtures/models/${spec.id}-${earlier}.xml`, import.meta.url), 'utf8'), `${spec.id} ${earlier}`);
  const now = Sim.fromXml(mj, readModelXml(spec), spec.id);
  try {
    const pass = (sim: Sim) => {
      const t = performance.now();
      let steps = 0;
      for (let i = 0; i < o.bareRunsPerRep; i++) steps += stepSequence(sim, w.ctrl, w.steps, w.nu);
      return steps / ((performance.now() - t) / 1000);
    };
    const warmEnd = performance.now() + o.warmupSeconds * 1000;
    do {
      pass(before);
      pass(now);
    } while (performance.now() < warmEnd);
    const bitExact = before.views.qpos.every((q, i) => Object.is(q, now.views.qpos[i]));
    const broad: number[] = [];
    const paired: number[] = [];
    for (let r = 0; r < o.reps; r++) {
      broad.push(pass(before));
      paired.push(pass(now));
    }
    return { earlier, broadPhase: summarise(broad), pairs: summarise(paired), speedup: summarise(paired.map((p, i) => p / broad[i])).median, bitExact };
  } finally {
    before.dispose();
    now.dispose();
  }
}
