/**
 * Evaluates in the calling thread: for tests, replays and machines without workers. Each batch
 * first lets the event loop turn: a run evaluated here is otherwise one unbroken task, in
 * which no signal is handled (Ctrl-C did not stop `evolve --workers 0` before its end), no view
 * of `--serve` connects, and no timer fires.
 */
import type { Settings } from '../core/settings.ts';
import type { Mujoco } from '../../wasm/mujoco.ts';
import { BatchRunner, type CharacterSource } from './batch.ts';
import { NominalCache } from './nominal-cache.ts';
import { packBatch } from './protocol.ts';
import { collect } from './results.ts';
import type { Conditions, Evaluation, Evaluator, Individual } from './types.ts';

export class InlineEvaluator implements Evaluator {
  readonly workers = 0;
  private readonly runner: BatchRunner;
  private readonly nominals: NominalCache;

  /** `nominalCapacity`: nominal episodes remembered (nominal-cache.ts); 0 runs every one. */
  constructor(mj: Mujoco, characters: CharacterSource, { nominalCapacity }: { nominalCapacity?: number } = {}) {
    this.runner = new BatchRunner(mj, characters);
    this.nominals = new NominalCache(nominalCapacity);
  }

  async evaluate(settings: Settings, individuals: readonly Individual[], conditions: Conditions = {}): Promise<Evaluation[]> {
    if (individuals.length === 0) return [];
    await nextTask();
    return this.nominals.evaluate(settings, individuals, conditions, async (hinted) => collect(hinted, [await this.runner.run(packBatch(settings, hinted, conditions))], new Map()));
  }

  async close(): Promise<void> {
    this.runner.dispose();
  }
}

/** Resolves in a later task of the event loop (after pending I/O and signals), not in a microtask. */
function nextTask(): Promise<void> {
  return new Promise((resolve) => (typeof setImmediate === 'function' ? setImmediate(resolve) : setTimeout(resolve, 0)));
}
