/**
 * Disturbed starts: the same small shove for every genome, so that a gait's robustness can be
 * trained (several trials per evaluation) and tested (the gait assessment) without noise.
 */
import type { Rng } from '../core/random.ts';
import { cos, sin } from '../core/detmath.ts';
import type { GaitPush, StartPerturbation } from './episode.ts';
import type { SensorMap } from './sensors.ts';

/** Joint offsets within ±5 % of each actuator's range and a push of 0.2 m/s, horizontal. */
export const PERTURBATION = { jointFraction: 0.05, pushSpeed: 0.2 } as const;

/** One disturbed start drawn from `rng`; `scale` multiplies both disturbances (training may ask for harder ones). */
export function perturbedStart(map: SensorMap, rng: Rng, scale = 1): StartPerturbation {
  const { ctrlLo, ctrlHi, outputs } = map;
  const jointOffsets = new Float64Array(outputs);
  for (let k = 0; k < outputs; k++) jointOffsets[k] = scale * ((rng.next() * 2 - 1) * PERTURBATION.jointFraction * (ctrlHi[k] - ctrlLo[k]));
  const angle = rng.next() * 2 * Math.PI;
  const push = scale * PERTURBATION.pushSpeed;
  return { jointOffsets, push: [push * cos(angle), push * sin(angle), 0] };
}

/**
 * `count` pushes during an episode of `steps` physics steps, each of the start's size times
 * `scale` in a random horizontal direction. Push k falls at a random step in [(k + ½) w,
 * (k + 3⁄2) w), w = steps / (count + 1): spread over the episode, clear of its start and end,
 * at random phases of the gait, never two in one step.
 */
export function gaitPushes(rng: Rng, count: number, steps: number, scale = 1): GaitPush[] {
  const window = steps / (count + 1);
  const speed = scale * PERTURBATION.pushSpeed;
  return Array.from({ length: count }, (_, k) => {
    const step = Math.floor(window * (k + 0.5 + rng.next()));
    const angle = rng.next() * 2 * Math.PI;
    return { step, velocity: [speed * cos(angle), speed * sin(angle), 0] as const };
  });
}
