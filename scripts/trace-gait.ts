/**
 * What a gait does with its feet, from a run's nominal episode (session 35: is the distance-only
 * biped's 15 m a cheat?), beside the footfall that scripts/assess.ts prints. One line per run:
 * the peak foot force (body weights) and the head's lowest and highest point. With `--every S`,
 * also a row every S seconds: the head's position and, per foot, the touch force (body weights),
 * horizontal speed and height.
 *   npx tsx scripts/trace-gait.ts [--every 0.1] experiments/results/runs/biped-distance-only-seed*.run.json
 */
import { eachRun } from './each-run.ts';

const args = process.argv.slice(2);
const at = args.indexOf('--every');
const every = at >= 0 ? Number(args.splice(at, 2)[1]) : 0;

await eachRun(args, (file, runner, genome) => {
  const { spec, sim } = runner;
  const dt = sim.timestep;
  const rowEvery = every > 0 ? Math.round(every / dt) : 0;
  const feet = spec.feet.map((f) => sim.id('body', f.name));
  const touch = spec.feet.map((f) => (sim.model.sensor_adr as Int32Array)[sim.id('sensor', f.touchSensor)]);
  const head = sim.id('body', spec.headBody);
  const weight = (sim.model.body_subtreemass as Float64Array)[0] * 9.81;
  const last = feet.map(() => [0, 0]);
  let peak = 0;
  let low = Infinity;
  let high = -Infinity;
  let n = 0;
  if (rowEvery) console.log(`${file}\n    t      x      y head_z | ${spec.feet.map((f) => `${f.name}: BW     v     z`).join(' | ')}`);
  runner.run(genome, (s) => {
    const x = s.data.xpos as Float64Array;
    const sd = s.data.sensordata as Float64Array;
    const forces = touch.map((a) => sd[a] / weight);
    peak = Math.max(peak, ...forces);
    low = Math.min(low, x[3 * head + 2]);
    high = Math.max(high, x[3 * head + 2]);
    if (rowEvery && n % rowEvery === 0) {
      const cols = feet.map((b, i) => {
        const v = n === 0 ? 0 : Math.hypot(x[3 * b] - last[i][0], x[3 * b + 1] - last[i][1]) / dt;
        return `${forces[i].toFixed(2).padStart(5)} ${v.toFixed(2).padStart(5)} ${x[3 * b + 2].toFixed(3)}`;
      });
      console.log(`${(n * dt).toFixed(2).padStart(5)} ${x[3 * head].toFixed(2).padStart(6)} ${x[3 * head + 1].toFixed(2).padStart(5)} ${x[3 * head + 2].toFixed(3)}  | ${cols.join(' | ')}`);
    }
    feet.forEach((b, i) => (last[i] = [x[3 * b], x[3 * b + 1]]));
    n++;
  });
  console.log(`${file}: peak foot ${peak.toFixed(1)} BW, head ${low.toFixed(2)}–${high.toFixed(2)} m`);
});
