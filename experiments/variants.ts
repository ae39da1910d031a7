/**
 * The ablations of the results table (issue 4): each changes the character's preset in one
 * respect, and says what the paper saw when it tried the same (§4.3).
 */
import { withSetting, type Result, type Settings } from '../src/core/settings.ts';
import { swapRefusal } from '../src/core/mirror.ts';

export interface Variant {
  id: string;
  label: string;
  /** Setting names (schema) and values put over the preset; `eta×` scales the preset's η. */
  change: (s: Settings) => Result<Settings>;
  /** What the paper reports for this variant, per character ('' = not tried there). */
  paper: Readonly<Record<string, string>>;
}

const set =
  (pairs: Record<string, unknown>) =>
  (s: Settings): Result<Settings> => {
    let next = s;
    for (const [name, value] of Object.entries(pairs)) {
      const r = withSetting(next, name, value);
      if (!r.ok) return r;
      next = r.value;
    }
    return { ok: true, value: next };
  };

/**
 * A CPG of `n` neurons. Where the swap mirror of a mirrored preset (the biped's) cannot tie it
 * (`swapRefusal`: 2 and 3), the row is untied, as the paper's networks were.
 */
const cpg =
  (n: number) =>
  (s: Settings): Result<Settings> =>
    set({ neurons: n, ...(s.controller.mirror === 'swap' && swapRefusal(n) ? { mirror: 'none' } : {}) })(s);

export const VARIANTS: readonly Variant[] = [
  {
    id: 'default',
    label: 'the preset (default): center-crossing init, reflexes, CPG 3 (the biped: 4, swap-mirrored; the quadruped: antiphase-mirrored)',
    change: set({}),
    paper: {
      monoped: 'up to 6 jumps, then fell (run 9)',
      biped: '4-neuron CPG not reported for the biped',
      quadruped: 'walked, but in a circle (run 3); control runs walked',
    },
  },
  {
    id: 'random-init',
    label: 'random initialisation',
    // Eligibility off: most random CPGs do not oscillate, and the test would reject them all.
    change: set({ init: 'random', eligibility: false }),
    paper: { monoped: 'no locomotion', biped: '', quadruped: 'unable to move (run 4)' },
  },
  {
    id: 'cpg0',
    label: 'CPG 0 (reflexes only)',
    change: cpg(0),
    paper: { monoped: '', biped: 'walked stiffly, by reflexes (run 20); a control run walked by its ankles only', quadruped: '' },
  },
  {
    id: 'cpg2',
    label: 'CPG 2',
    change: cpg(2),
    paper: { monoped: 'no locomotion', biped: 'walked more naturally (run 24)', quadruped: '' },
  },
  {
    // The default of every preset but the biped's, whose row this is then (run.ts leaves out a
    // variant that equals its character's preset).
    id: 'cpg3',
    label: 'CPG 3',
    change: cpg(3),
    paper: { monoped: 'up to 6 jumps, then fell (run 9)', biped: '3-neuron CPG not reported for the biped', quadruped: 'walked, but in a circle (run 3); control runs walked' },
  },
  {
    id: 'cpg4',
    label: 'CPG 4',
    change: cpg(4),
    paper: { monoped: 'no locomotion', biped: '', quadruped: '' },
  },
  {
    // Every preset now has reflexes beside the CPG (beyond the paper), so "with reflexes" would
    // repeat the default row: this row is the paper's network, the CPG alone, to show what they add.
    id: 'no-reflexes',
    label: 'the preset’s CPG without reflexes (the paper’s network; the presets add direct sensor → motor weights)',
    change: set({ reflexes: false, 'reflex-gate': false }),
    paper: { monoped: 'the paper’s network: see the default row', biped: 'the paper’s network: see the default row', quadruped: 'the paper’s network: see the default row' },
  },
  {
    id: 'distance-only',
    label: 'distance-only fitness',
    change: set({ objective: 'distance' }),
    paper: { monoped: 'cheated (explosive contacts)', biped: 'cheated (explosive contacts)', quadruped: 'cheated through a collision flaw (run 1)' },
  },
  {
    id: 'assist',
    label: 'assist: head held up (½ body weight, fading over 20 generations)',
    change: set({ assist: 0.5, 'assist-generations': 20 }),
    paper: { monoped: 'proposed (§5), not tried', biped: 'proposed (§5), not tried', quadruped: 'proposed (§5), not tried' },
  },
  {
    id: 'eta-x10',
    label: 'η × 10',
    change: (s) => set({ eta: Math.min(10, s.fitness.eta * 10) })(s),
    paper: { monoped: '', biped: '', quadruped: 'too strong an energy term froze it (run 2)' },
  },
  {
    // The mirrored presets' (the biped's, the quadruped's) left and right evolved apart, as the
    // paper's were; the monoped has no sides, so its row would repeat the default and is left out.
    id: 'untied',
    label: 'untied: no mirror, left and right evolve apart (the paper’s networks; the biped and the quadruped presets are mirrored)',
    change: set({ mirror: 'none' }),
    paper: { monoped: '', biped: 'the paper’s networks: see the default row', quadruped: 'the paper’s networks: see the default row' },
  },
];

export function getVariant(id: string): Variant {
  const v = VARIANTS.find((x) => x.id === id);
  if (!v) throw new Error(`unknown variant '${id}' (known: ${VARIANTS.map((x) => x.id).join(', ')})`);
  return v;
}
