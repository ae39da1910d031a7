/**
 * Which part of a disturbed start fells a gait: its share of successes (the criteria's
 * distance, on course when turning, never a penalty) over the robustness series' starts with
 * the whole disturbance, the push alone, the joint offsets alone, and the push's forward (x)
 * and sideways (y) parts alone; and, for the falls under the whole disturbance, which way the
 * head went (the larger of its sideways and forward or backward way over the episode's last
 * second); and the sideways push's share split by its side (+y: toward the character's left):
 * a gait that stands it one way and falls to it the other has a lopsided balance; and, with
 * nothing else disturbed, how often it succeeds when its CPG starts ahead by 0, 0.05, …, 0.95 s
 * (what `--trial-cpg-lead 1` trains on): a gait that can begin only one way fails most of them:
 *   npx tsx scripts/disturbances.ts runs/*.json [--starts 40]
 */
import { defaultCriteria, penaltyFree } from '../src/sim/assess.ts';
import type { StartPerturbation } from '../src/sim/episode.ts';
import { eachRun, robustnessSeries, succeeds, takeStarts } from './each-run.ts';

const args = process.argv.slice(2);
const starts = takeStarts(args);

type Part = (p: StartPerturbation) => StartPerturbation;
const parts: [string, Part][] = [
  ['whole', (p) => p],
  ['push', (p) => ({ push: p.push })],
  ['joints', (p) => ({ jointOffsets: p.jointOffsets })],
  ['push x', (p) => ({ push: [p.push![0], 0, 0] })],
  ['push y', (p) => ({ push: [0, p.push![1], 0] })],
];

await eachRun(args, (file, runner, genome) => {
  const criteria = defaultCriteria(runner.spec.id, runner.settings.fitness.command);
  // The robustness measure's own series, so the 'whole' column is its figure (penalties aside).
  const series = robustnessSeries(runner, starts);
  const head = 3 * runner.map.headBody;
  const shares: string[] = [];
  let sideways = 0;
  let backward = 0;
  let forward = 0;
  const sides = { left: { ok: 0, of: 0 }, right: { ok: 0, of: 0 } };
  for (const [name, part] of parts) {
    let ok = 0;
    for (const start of series) {
      const xs: number[] = [];
      const ys: number[] = [];
      const { terms } = runner.run(genome, (sim) => {
        xs.push(sim.views.xpos[head]);
        ys.push(sim.views.xpos[head + 1]);
      }, part(start));
      const penalty = !penaltyFree(terms);
      const success = succeeds(terms, criteria);
      if (name === 'push y') {
        const side = start.push![1] > 0 ? sides.left : sides.right;
        side.of++;
        if (success) side.ok++;
      }
      if (success) ok++;
      else if (name === 'whole' && penalty) {
        // The fall: the head's way over the episode's last second (it ends 0.5 s after a fall).
        const from = Math.max(0, xs.length - 1 - Math.round(1 / runner.sim.timestep));
        const dx = xs[xs.length - 1] - xs[from];
        const dy = ys[ys.length - 1] - ys[from];
        if (Math.abs(dy) > Math.abs(dx)) sideways++;
        else if (dx < 0) backward++;
        else forward++;
      }
    }
    shares.push(`${name} ${((100 * ok) / starts).toFixed(0)} %`);
  }
  const leads = Array.from({ length: 20 }, (_, k) => k * 0.05);
  const led = leads.filter((cpgLead) => succeeds(runner.run(genome, undefined, { cpgLead }).terms, criteria)).length;
  const count = ({ ok, of }: { ok: number; of: number }) => `${ok} of ${of}`;
  const bySide = `the sideways push alone to the left ${count(sides.left)}, to the right ${count(sides.right)}`;
  console.log(`${file}: succeeds from ${shares.join(', ')} of ${starts} starts (${bySide}); falls ${sideways} sideways, ${backward} backward, ${forward} forward; from a CPG lead ${led} of ${leads.length}`);
});
