/**
 * Prints, for each character: model sizes, total mass, the sensor inputs, the time step, the
 * arena memory used under random control, and bare physics speed (steps per second over 10 s
 * of simulated random control, median of 3 runs after a warm-up). Timings vary with the load
 * of the machine: run it on an idle one.
 *
 *   npx tsx scripts/character-stats.ts
 */
import { createCharacterSim } from '../src/characters/model-xml-node.ts';
import { characterIds, characters } from '../src/characters/registry.ts';
import type { Sim } from '../src/sim/sim.ts';
import { loadMujoco } from '../wasm/mujoco.ts';
import { createRng } from '../src/core/random.ts';

/** The project's seeded generator, so every run sees the same control sequence. */
function prng(seed: number): () => number {
  const rng = createRng(seed);
  return () => rng.next();
}

/** Random targets in the control range, a new set every 0.1 s; returns steps per second. */
function randomControl(sim: Sim, seconds: number, seed: number): number {
  sim.reset();
  const m = sim.model;
  const cr = m.actuator_ctrlrange as Float64Array;
  const ctrl = sim.views.ctrl;
  const next = prng(seed);
  const steps = Math.round(seconds / sim.timestep);
  const every = Math.round(0.1 / sim.timestep);
  const t0 = performance.now();
  for (let i = 0; i < steps; i++) {
    if (i % every === 0) for (let a = 0; a < m.nu; a++) ctrl[a] = cr[2 * a] + next() * (cr[2 * a + 1] - cr[2 * a]);
    sim.step();
  }
  return steps / ((performance.now() - t0) / 1000);
}

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const mj = await loadMujoco();
// Warm-up: the WebAssembly tiers up over the first few hundred thousand steps.
for (const id of characterIds) {
  const sim = createCharacterSim(mj, characters[id]);
  try {
    for (let run = 0; run < 3; run++) randomControl(sim, 10, 100 + run);
  } finally {
    sim.dispose();
  }
}
for (const id of characterIds) {
  const spec = characters[id];
  const sim = createCharacterSim(mj, spec);
  try {
    const m = sim.model;
    const mass = (m.body_mass as Float64Array).reduce((sum, x) => sum + x, 0);
    const adr = m.sensor_adr as Int32Array;
    const dim = m.sensor_dim as Int32Array;
    const sensors: string[] = [];
    for (let s = 0; s < m.nsensor; s++) sensors.push(`${sim.nameOf('sensor', s)}[${dim[s]}]@${adr[s]}`);

    let maxuse = 0;
    const rates: number[] = [];
    for (let run = 0; run < 3; run++) {
      rates.push(randomControl(sim, 10, 2 + run));
      maxuse = Math.max(maxuse, sim.data.maxuse_arena);
    }
    console.log(`${spec.label} (${spec.modelFile})`);
    console.log(`  nq ${m.nq}  nv ${m.nv}  nu ${m.nu}  nbody ${m.nbody}  ngeom ${m.ngeom}  total mass ${mass.toFixed(2)} kg`);
    console.log(`  timestep ${sim.timestep} s  arena ${(sim.data.narena / 1024).toFixed(0)} KiB  maxuse_arena ${maxuse} B (${((100 * maxuse) / sim.data.narena).toFixed(1)} %)`);
    console.log(`  head ${spec.nominalHeadHeight} m standing, fallen below ${spec.fallHeight} m; max joint speed ${spec.maxJointSpeed}`);
    console.log(`  sensors (${m.nsensor}, ${m.nsensordata} values): ${sensors.join(' ')}`);
    console.log(`  steps/s, random control, 10 s simulated: median ${Math.round(median(rates))} (runs ${rates.map((r) => Math.round(r)).join(', ')}), ${(median(rates) * sim.timestep).toFixed(0)}× real time`);
  } finally {
    sim.dispose();
  }
}
