/**
 * The worker side of an evaluation, the same in every thread: it keeps one MuJoCo module, one
 * Sim per character (its MjData reused across episodes) and runs a batch.
 */
import type { CharacterSpec } from '../core/character.ts';
import type { Settings } from '../core/settings.ts';
import { EpisodeRunner } from '../sim/episode.ts';
import { Sim } from '../sim/sim.ts';
import { heapBytes, type Mujoco } from '../../wasm/mujoco.ts';
import type { BatchRequest, BatchResult } from './protocol.ts';

/** Where a thread finds a character's spec and MJCF (the registry and fs in Node, fetch in a page). */
export type CharacterSource = (id: string) => { spec: CharacterSpec; xml: string } | Promise<{ spec: CharacterSpec; xml: string }>;

export class BatchRunner {
  private readonly sims = new Map<string, Sim>();
  private runner: { key: string; runner: EpisodeRunner } | undefined;

  constructor(
    private readonly mj: Mujoco,
    private readonly characters: CharacterSource,
  ) {}

  async run(request: BatchRequest): Promise<BatchResult> {
    const started = performance.now();
    const runner = await this.runnerFor(request.settings);
    const n = request.ids.length;
    const len = n ? request.genes.length / n : 0;
    const fitness = new Float64Array(n);
    const steps = new Float64Array(n);
    const terms = [];
    for (let i = 0; i < n; i++) {
      const result = runner.evaluate(request.genes.subarray(i * len, (i + 1) * len), request.assist ?? 0, request.trialSeries ?? 0, request.nominal?.[i] ?? undefined);
      fitness[i] = result.fitness;
      steps[i] = result.steps;
      terms.push(result.terms);
    }
    return { ids: request.ids, fitness, terms, steps, seconds: (performance.now() - started) / 1000 };
  }

  /** Bytes of this thread's WebAssembly heap (0 before the first model is loaded). */
  heapBytes(): number {
    const sim = this.sims.values().next().value;
    return sim ? heapBytes(sim.data) : 0;
  }

  /** Frees every Sim. A second call does nothing. */
  dispose(): void {
    for (const sim of this.sims.values()) sim.dispose();
    this.sims.clear();
    this.runner = undefined;
  }

  private async runnerFor(settings: Settings): Promise<EpisodeRunner> {
    const key = JSON.stringify(settings);
    if (this.runner?.key === key) return this.runner.runner;
    const { spec, xml } = await this.characters(settings.character);
    let sim = this.sims.get(spec.id);
    if (!sim) {
      sim = Sim.fromXml(this.mj, xml, spec.id);
      this.sims.set(spec.id, sim);
    }
    const runner = new EpisodeRunner(sim, spec, settings);
    this.runner = { key, runner };
    return runner;
  }
}
