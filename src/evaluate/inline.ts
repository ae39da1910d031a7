/** Evaluates in the calling thread: for tests, replays and machines without workers. */
import type { Settings } from '../core/settings.ts';
import type { Mujoco } from '../../wasm/mujoco.ts';
import { BatchRunner, type CharacterSource } from './batch.ts';
import { packBatch } from './protocol.ts';
import { collect } from './results.ts';
import type { Conditions, Evaluation, Evaluator, Individual } from './types.ts';

export class InlineEvaluator implements Evaluator {
  readonly workers = 0;
  private readonly runner: BatchRunner;

  constructor(mj: Mujoco, characters: CharacterSource) {
    this.runner = new BatchRunner(mj, characters);
  }

  async evaluate(settings: Settings, individuals: readonly Individual[], conditions: Conditions = {}): Promise<Evaluation[]> {
    if (individuals.length === 0) return [];
    const result = await this.runner.run(packBatch(settings, individuals, conditions));
    return collect(individuals, [result], new Map());
  }

  async close(): Promise<void> {
    this.runner.dispose();
  }
}
