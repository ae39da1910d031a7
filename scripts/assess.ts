/**
 * Checks the best genome of run files against the gait criteria of issue 4, and measures its
 * robustness on 40 further disturbed starts:
 *   npx tsx scripts/assess.ts [--command right] runs/*.json
 * With `--command`, under that command and its criteria instead of the run's own.
 * Each disturbed start prints its distance, with ! after a penalty and its heading error where
 * that was beyond the criteria's (a turn off its arc).
 */
import { footLabel } from '../src/core/character.ts';
import { assessGait, defaultCriteria, gaitName, robustness, type EpisodeCheck, type GaitCriteria } from '../src/sim/assess.ts';
import { eachRun, takeCommand } from './each-run.ts';

const args = process.argv.slice(2);
const command = takeCommand(args);
await eachRun(args, (file, runner, genome) => {
  const criteria = defaultCriteria(runner.spec.id, runner.settings.fitness.command);
  const a = assessGait(runner, genome, criteria);
  const n = a.nominal;
  const fails = Object.entries(a.passes).filter(([, ok]) => !ok).map(([k]) => k);
  console.log(
    `${file}: ${a.success ? 'SUCCESS' : 'fail (' + fails.join(', ') + ')'}  d=${n.terms.distance.toFixed(2)} m  heading ${n.terms.headingError.toFixed(1)}°  ` +
      `touchdowns ${n.rhythm.touchdowns} period ${n.rhythm.period.toFixed(2)} s maxGap ${n.rhythm.maxGap.toFixed(2)} s  ${footfall(n, runner.spec.feet.map(footLabel))}  penalty ${n.noPenalty ? 'none' : n.terms.penaltyTime.toFixed(2) + ' s'}  ` +
      `perturbed [${a.perturbed.map((p) => disturbed(p, criteria)).join(' ')}]  fitness ${n.fitness.toFixed(1)}  robustness ${(100 * robustness(runner, genome, criteria)).toFixed(0)} % of 40 starts`,
  );
}, command);

/** The gait the feet make, their duty factors, every pair's phase (the later foot's lag behind the earlier) and flight. */
function footfall({ footfall: f }: EpisodeCheck, feet: string[]): string {
  const pairs = f.pairPhases.flatMap((row, i) => row.slice(i + 1).map((p, k) => `${feet[i]}→${feet[i + 1 + k]} ${p.toFixed(2)}`));
  return `${gaitName(f)}: duty ${f.dutyFactors.map((d) => d.toFixed(2)).join('/')}${pairs.length ? ' pairs ' + pairs.join(' ') : ''} flight ${f.flight.toFixed(2)}`;
}

function disturbed(p: EpisodeCheck, criteria: GaitCriteria): string {
  const off = p.terms.headingError > criteria.maxPerturbedHeadingError ? ` (${p.terms.headingError.toFixed(0)}° off)` : '';
  return p.terms.distance.toFixed(1) + (p.noPenalty ? '' : '!') + off;
}
