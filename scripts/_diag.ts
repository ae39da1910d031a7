import { eachRun } from './each-run.ts';
import { assessmentStart } from '../src/sim/assess.ts';
await eachRun(process.argv.slice(2), (file, runner, genome) => {
  const show = (label: string, p?: any) => { const { terms } = runner.run(genome, undefined, p); console.log(label.padEnd(14), 'd', terms.distance.toFixed(2), 'dur', terms.duration.toFixed(2), 'fell', terms.fell, 'pen', terms.penaltyTime.toFixed(2), 'steps', terms.steps); };
  show('nominal');
  runner.trialStarts.forEach((s, i) => show('train ' + i, s));
  for (let i = 0; i < 5; i++) { const s = assessmentStart(runner, 1, i); show('assess ' + i, s); show('  push only', { push: s.push }); show('  joints only', { jointOffsets: s.jointOffsets }); }
});
