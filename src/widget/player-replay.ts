/**
 * The app's real-time replay (src/ui/replay.ts, which pauses) with a rest while the player is
 * out of view, for the widget. Several players
 * on a page share one MuJoCo module, so another player compiling its model may grow the
 * WebAssembly heap and detach this player's views; `Sim.views` then reads them anew, and the
 * episode in progress goes on undisturbed.
 */
import { Replay } from '../ui/replay.ts';

export class PlayerReplay extends Replay {
  private restingSince: number | undefined;

  /** The player is out of view from `nowMs`: its episode waits, as while paused, until `wake`. */
  rest(nowMs: number): void {
    this.restingSince ??= nowMs;
  }

  /** Back in view at `nowMs`: the episode goes on from where it waited. */
  wake(nowMs: number): void {
    if (this.restingSince === undefined) return;
    this.pausedMs += nowMs - this.restingSince;
    if (this.pausedSince !== undefined) this.pausedSince = nowMs; // paused while away: that time is counted above, once
    this.restingSince = undefined;
  }

  /** Starts the current genome's episode again from its first step. */
  restart(): void {
    if (this.item) this.play(this.item, true);
    else this.sim?.reset();
  }

  /** Simulated seconds into the current episode (0 with nothing playing). */
  get time(): number {
    return this.episode?.time ?? 0;
  }
}
