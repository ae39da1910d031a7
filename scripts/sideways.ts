/**
 * A biped's sideways balance, two ways (session 28):
 * - the sway: the centre of mass's peak and RMS sideways speed in the nominal episode, and the
 *   peak over its first 2 s (finite differences of MuJoCo's subtree_com at the physics step);
 * - the side of weakness against the gait's phase: the robustness series' sideways pushes
 *   alone (as in scripts/disturbances.ts), successes to the left and to the right, with the CPG
 *   started ahead by 0, 0.1, …, 0.7 s (a gait's phase at the push):
 *   npx tsx scripts/sideways.ts runs/*.json [--starts 40]
 */
import { defaultCriteria } from '../src/sim/assess.ts';
import { eachRun, robustnessSeries, succeeds, takeStarts } from './each-run.ts';

const args = process.argv.slice(2);
const starts = takeStarts(args);
const LEADS = [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7];

await eachRun(args, (file, runner, genome) => {
  const criteria = defaultCriteria(runner.spec.id, runner.settings.fitness.command);
  const dt = runner.sim.timestep;
  const early = Math.round(2 / dt);
  let previous = NaN;
  let peak = 0;
  let peakEarly = 0;
  let sumSq = 0;
  let n = 0;
  runner.run(genome, (sim) => {
    const y = sim.data.subtree_com[1];
    if (!Number.isNaN(previous)) {
      const speed = Math.abs(y - previous) / dt;
      peak = Math.max(peak, speed);
      if (n < early) peakEarly = peak;
      sumSq += speed * speed;
      n++;
    }
    previous = y;
  });
  const series = robustnessSeries(runner, starts);
  const byLead = LEADS.map((cpgLead) => {
    const sides = { left: 0, right: 0 };
    for (const start of series) {
      const push = [0, start.push![1], 0] as const;
      const { terms } = runner.run(genome, undefined, { push, cpgLead });
      if (succeeds(terms, criteria)) sides[push[1] > 0 ? 'left' : 'right']++;
    }
    return `${cpgLead.toFixed(1)} s ${sides.left}|${sides.right}`;
  });
  const lefts = series.filter((s) => s.push![1] > 0).length;
  const sway = `peak ${peak.toFixed(2)} m/s (first 2 s ${peakEarly.toFixed(2)}), RMS ${Math.sqrt(sumSq / n).toFixed(2)} m/s`;
  console.log(`${file}: sideways sway ${sway}; the sideways push alone stood left|right (of ${lefts}|${starts - lefts}) with the CPG ahead by ${byLead.join(', ')}`);
});
