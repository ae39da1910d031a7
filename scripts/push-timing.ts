/**
 * When in its stride a biped can take a sideways push (session 29). The nominal episode is run
 * once to learn which feet bear weight at each step; then the gait is pushed sideways, 0.2 m/s
 * (the robustness series' push speed) to the left and to the right, at every 50 ms from 1 s to
 * 6 s, one push per episode. Each push counts as stood (penalty-free and the criteria's
 * distance) or not, by the support at that step: both feet, one foot with the push toward its
 * outer side ("outward": no pitch joint can place a foot beyond it) or toward the lifted foot
 * ("inward"), or neither; and by the side pushed to:
 *   npx tsx scripts/push-timing.ts runs/*.json [--threshold 0.05]
 */
import { defaultCriteria } from '../src/sim/assess.ts';
import { PERTURBATION } from '../src/sim/perturb.ts';
import { inputOffsets } from '../src/sim/sensors.ts';
import { eachRun, succeeds } from './each-run.ts';

const args = process.argv.slice(2);
const at = args.indexOf('--threshold');
/** A foot bears weight above this fraction of the body weight. */
const threshold = at >= 0 ? Number(args.splice(at, 2)[1]) : 0.05;
type Support = 'both' | 'outward' | 'inward' | 'none';
const SUPPORTS: readonly Support[] = ['both', 'outward', 'inward', 'none'];

await eachRun(args, (file, runner, genome) => {
  if (runner.spec.feet.length !== 2) {
    console.log(`${file}: not a biped`);
    return;
  }
  const criteria = defaultCriteria(runner.spec.id, runner.settings.fitness.command);
  const dt = runner.sim.timestep;
  const contact = inputOffsets(runner.spec).contacts;
  const feet: Array<[boolean, boolean]> = [];
  runner.run(genome, (_sim, _network, inputs) => feet.push([inputs[contact] > threshold, inputs[contact + 1] > threshold]));
  const sides = { left: { stood: 0, of: 0 }, right: { stood: 0, of: 0 } };
  const tally = Object.fromEntries(SUPPORTS.map((s) => [s, { stood: 0, of: 0 }])) as Record<Support, { stood: number; of: number }>;
  for (let t = 1; t <= 6 + 1e-9; t += 0.05) {
    const step = Math.round(t / dt);
    // The inputs observed after step k are those the push before step k + 1 meets.
    const [left, right] = feet[step - 1];
    for (const side of [1, -1]) {
      const support: Support = left && right ? 'both' : !left && !right ? 'none' : (left ? side > 0 : side < 0) ? 'outward' : 'inward';
      const { terms } = runner.run(genome, undefined, { gaitPushes: [{ step, velocity: [0, side * PERTURBATION.pushSpeed, 0] }] });
      const stood = succeeds(terms, criteria) ? 1 : 0;
      for (const count of [tally[support], sides[side > 0 ? 'left' : 'right']]) {
        count.of++;
        count.stood += stood;
      }
    }
  }
  const parts = SUPPORTS.filter((s) => tally[s].of > 0).map((s) => `${s} ${tally[s].stood}/${tally[s].of}`);
  const bySide = `left ${sides.left.stood}/${sides.left.of}, right ${sides.right.stood}/${sides.right.of}`;
  console.log(`${file}: a sideways push of ${PERTURBATION.pushSpeed} m/s during the gait stood ${bySide}; by the support at the push: ${parts.join(', ')}`);
});
