/**
 * Disturbed starts: the same small shove for every genome, so that a gait's robustness can be
 * trained (several trials per evaluation) and tested (the gait assessment) without noise.
 */
import type { Rng } from '../core/random.ts';
import { cos, sin } from '../core/detmath.ts';
import type { StartPerturbation } from './episode.ts';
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
