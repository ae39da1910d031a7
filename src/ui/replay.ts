/**
 * The main thread's replay of a genome in real time, on its own MuJoCo instance. It steps the
 * very `Episode` that evaluation runs (src/sim/episode.ts), one physics step at a time as
 * wall-clock time passes, so when an episode ends its terms equal, bit for bit, those computed
 * in the workers. It restarts when the episode ends, with the latest genome offered meanwhile.
 *
 * It owns one Sim per character it has shown and frees them in `dispose()`.
 */
import type { CharacterSpec } from '../core/character.ts';
import type { Settings } from '../core/settings.ts';
import { describeModel, recordMotion, type Motion } from '../export/motion.ts';
import { FootfallRecorder } from '../sim/assess.ts';
import { EpisodeRunner, type Episode, type EpisodeResult } from '../sim/episode.ts';
import { Sim } from '../sim/sim.ts';
import type { Mujoco } from '../../wasm/mujoco.ts';

/** How long the last pose of an episode stays on screen before it restarts (ms). */
const HOLD_MS = 800;
/**
 * Most simulated time caught up in one frame. When the page falls further behind (a slow
 * machine, a background tab), the backlog is dropped and playback slows instead of stalling.
 */
const MAX_CATCH_UP_SECONDS = 0.25;

export interface ReplayItem {
  genome: Float32Array;
  /** The settings the genome was evaluated with. */
  settings: Settings;
  /** The fitness its evaluation gave, to check the replay against; NaN if unknown. */
  expected: number;
}

export type CharacterSource = (id: string) => Promise<{ spec: CharacterSpec; xml: string }>;

export class Replay {
  /** The Sim shown, and its character. */
  sim: Sim | undefined;
  spec: CharacterSpec | undefined;
  item: ReplayItem | undefined;
  episode: Episode | undefined;
  /** The feet of the episode playing, for the gait's name (src/sim/assess.ts). */
  footfall: FootfallRecorder | undefined;
  /** The result of the latest episode that ran to its end, with the item it replayed (and whether a push disturbed it). */
  finished: { item: ReplayItem; result: EpisodeResult; perturbed: boolean } | undefined;
  /**
   * Called before every physics step of the replay (not of `evaluate` or `record`); it returns
   * true when it disturbed the episode (a push writing `xfrc_applied`, src/ui/push.ts).
   */
  disturb: ((sim: Sim) => boolean) | undefined;
  /** The episode playing was disturbed, so it is not its genome's evaluation; a new episode clears it. */
  perturbed = false;
  /** Counts episode starts, so a view can tell a new episode from the one it drew. */
  episodeNumber = 0;
  /** While set, the episode does not advance; the character holds its pose. */
  paused = false;
  /** Wall-clock milliseconds spent paused, taken off the clock the episode sees. */
  protected pausedMs = 0;
  protected pausedSince: number | undefined;

  private readonly sims = new Map<string, { sim: Sim; spec: CharacterSpec }>();
  private runner: { key: string; runner: EpisodeRunner } | undefined;
  private queued: ReplayItem | undefined;
  private startMs: number | undefined;
  private holdUntil = 0;
  private latestLoad = 0;
  private disposed = false;

  constructor(
    private readonly mj: Mujoco,
    private readonly characters: CharacterSource,
  ) {}

  /**
   * Shows `id` at its initial pose and drops what was playing (nothing changes if `id` is
   * shown already). A later call supersedes an earlier one still loading (which then resolves false).
   */
  async showCharacter(id: string): Promise<boolean> {
    const request = ++this.latestLoad;
    if (this.spec?.id === id) return true;
    const loaded = this.sims.get(id) ?? (await this.load(id));
    if (!loaded || request !== this.latestLoad || this.disposed) return false;
    this.sim = loaded.sim;
    this.spec = loaded.spec;
    this.stop();
    return true;
  }

  /** Plays `item` from the next episode start, or at once when nothing plays or `now` is set. */
  play(item: ReplayItem, now = false): void {
    if (!this.sim || item.settings.character !== this.spec?.id) return;
    if (now || !this.item) {
      this.queued = undefined;
      this.item = item;
      this.begin();
    } else {
      this.queued = item;
    }
  }

  /** Stops playing; the character stands at its initial pose. */
  stop(): void {
    this.item = this.queued = this.episode = this.finished = this.footfall = undefined;
    this.sim?.reset();
  }

  /**
   * Runs `genome`'s whole episode now, on this thread (a shared link's own evaluation). The
   * replay restarts afterwards, since the episode ran on its Sim.
   */
  evaluate(genome: Float32Array, settings: Settings): EpisodeResult {
    const result = this.runnerFor(settings).run(genome);
    if (this.item) this.begin();
    return result;
  }

  /** Plays the current item again from its start: the exact replay, whatever disturbed the last. */
  replayFromStart(): void {
    if (this.item) this.begin();
  }

  /**
   * Records the current item's episode for export (src/export/), on this thread's Sim, every
   * physics step nearest 1/`fps` s. The replay restarts afterwards, since the episode ran on its Sim.
   */
  record(fps?: number): Motion | undefined {
    const item = this.item;
    if (!item || !this.sim || !this.spec) return undefined;
    const model = describeModel(this.sim, this.spec.id);
    const frames = recordMotion(this.runnerFor(item.settings), item.genome, fps);
    this.begin();
    return { model, frames };
  }

  /** Advances the episode to wall-clock time `nowMs` (rAF clock), less the time spent paused. */
  advance(nowMs: number): void {
    if (this.paused) {
      this.pausedSince ??= nowMs;
      return;
    }
    if (this.pausedSince !== undefined) {
      this.pausedMs += nowMs - this.pausedSince;
      this.pausedSince = undefined;
    }
    this.advanceClock(nowMs - this.pausedMs);
  }

  private advanceClock(nowMs: number): void {
    const episode = this.episode;
    if (!episode || !this.sim) return;
    if (episode.done) {
      if (!this.holdUntil) {
        this.finished = { item: this.item!, result: episode.result(), perturbed: this.perturbed };
        this.holdUntil = nowMs + HOLD_MS;
      } else if (nowMs >= this.holdUntil) {
        if (this.queued) this.item = this.queued;
        this.queued = undefined;
        this.begin();
      }
      return;
    }
    this.startMs ??= nowMs;
    const target = (nowMs - this.startMs) / 1000;
    const maxSteps = Math.ceil(MAX_CATCH_UP_SECONDS / this.sim.timestep);
    for (let n = 0; episode.time < target && !episode.done && n < maxSteps; n++) {
      if (this.disturb?.(this.sim)) this.perturbed = true;
      episode.step();
      this.footfall?.add(episode.footForces);
    }
    if (!episode.done && episode.time < target) this.startMs = nowMs - episode.time * 1000;
  }

  /** Frees every Sim. A second call does nothing. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    for (const { sim } of this.sims.values()) sim.dispose();
    this.sims.clear();
    this.sim = this.spec = this.runner = this.item = this.queued = this.episode = this.footfall = undefined;
  }

  private begin(): void {
    const item = this.item!;
    const runner = this.runnerFor(item.settings);
    this.episode = runner.start(item.genome);
    this.footfall = FootfallRecorder.of(runner);
    // An ineligible genome is never simulated: show the initial pose, not the previous episode's last.
    if (this.episode.done) this.sim!.reset();
    this.episodeNumber++;
    this.perturbed = false;
    this.startMs = undefined;
    this.holdUntil = 0;
  }

  private runnerFor(settings: Settings): EpisodeRunner {
    const key = JSON.stringify(settings);
    if (this.runner?.key !== key || this.runner.runner.sim !== this.sim) {
      if (!this.sim || !this.spec || settings.character !== this.spec.id) throw new Error(`the replay shows ${this.spec?.id ?? 'nothing'}, not ${settings.character}`);
      this.runner = { key, runner: new EpisodeRunner(this.sim, this.spec, settings) };
    }
    return this.runner.runner;
  }

  /** The character's Sim, compiled once; undefined when the replay was disposed while its model was fetched. */
  private async load(id: string): Promise<{ sim: Sim; spec: CharacterSpec } | undefined> {
    const { spec, xml } = await this.characters(id);
    if (this.disposed) return undefined; // a Sim compiled now would never be freed
    const existing = this.sims.get(id);
    if (existing) return existing;
    const loaded = { sim: Sim.fromXml(this.mj, xml, spec.id), spec };
    // Allocating a model may grow the heap and detach the views of the other Sims; `Sim.views` reads them anew.
    this.sims.set(id, loaded);
    return loaded;
  }
}
