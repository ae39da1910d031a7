/**
 * Keeps the page's run in browser storage: after every generation (and every re-scoring) the
 * run is written as a run file, so a reload or a crash loses at most the generation in flight,
 * and those whose write is under way. Each run has one entry, rewritten in place; writes are
 * serialised and coalesced, so a slow disk holds back at most one pending text (and skips the
 * generations that came between).
 *
 * `unsaved` says whether leaving now would lose completed work: a write still pending, or the
 * latest one failed, or there is no storage at all. The page asks before unloading then.
 */
import type { EvolutionResult, EvolutionRun } from '../evaluate/evolution.ts';
import { stringifyRunFile, toRunFile } from '../evaluate/run-file.ts';
import { summaryOf } from './run-files.ts';
import type { SavedEntry, SavedRuns } from './saved-runs.ts';

export interface SaveStatus {
  /** Generation last written; -1 before the first write of the run. */
  generation: number;
  /** What the page shows about saving. */
  note: string;
  /** Whether the write failed. */
  failed: boolean;
}

export class Autosave {
  /** The entry each run is written to (a resumed run keeps the entry it came from). */
  private readonly ids = new WeakMap<EvolutionRun, { id: string; name: string }>();
  private current: EvolutionRun | undefined;
  private next: { id: string; name: string } | undefined;
  private requested = 0;
  private written = 0;
  private failed = false;
  private pending: { seq: number; entry: SavedEntry; text: string; generation: number } | undefined;
  private writing = false;

  constructor(
    private readonly storage: SavedRuns | undefined,
    /** Why there is no storage, for the page to show. */
    private readonly unavailable: string,
    /** The page's run as plain data, with the workers it runs on. */
    private readonly snapshot: () => { run: EvolutionRun; result: EvolutionResult; workers: number } | undefined,
    private readonly onStatus: (status: SaveStatus) => void,
    /** After each successful write, so the gallery can refresh. */
    private readonly onWritten: () => void = () => {},
  ) {}

  /** Whether leaving the page now would lose a completed generation. */
  get unsaved(): boolean {
    if (!this.current) return false;
    return !this.storage || this.failed || this.written < this.requested;
  }

  /** The run saved most recently by a page, to offer when the page opens. */
  async latest(): Promise<SavedEntry | undefined> {
    const entries = (await this.storage?.list()) ?? [];
    return entries.find((e) => e.origin === 'autosave' && e.resumable);
  }

  /** The entry the next new run is saved to: the one it is about to be resumed from. */
  adoptNext(id: string, name: string): void {
    this.next = { id, name };
  }

  /** The id of the entry `run` is saved to, if it has one yet. */
  idOf(run: EvolutionRun): string | undefined {
    return this.ids.get(run)?.id;
  }

  /** Forgets the run (after a reset): nothing is left to lose. A write under way still ends. */
  clear(): void {
    this.current = undefined;
    this.failed = false;
    this.onStatus({ generation: -1, note: '', failed: false });
  }

  /** Saves the run now (its text is taken at once; the write follows). */
  save(run: EvolutionRun): void {
    this.current = run;
    const snap = this.snapshot();
    if (!snap || snap.run !== run) return;
    const seq = ++this.requested;
    const generation = run.state.generation;
    if (!this.storage) {
      this.onStatus({ generation: -1, note: `Not saved: ${this.unavailable}`, failed: true });
      return;
    }
    const file = toRunFile(snap.result, snap.workers);
    let target = this.ids.get(run);
    if (!target) {
      const s = run.settings;
      target = this.next ?? { id: crypto.randomUUID(), name: `${s.character}-${s.fitness.command}-seed${s.seed}` };
      this.next = undefined;
      this.ids.set(run, target);
    }
    const entry: SavedEntry = { ...summaryOf(file), ...target, origin: 'autosave', savedAt: Date.now() };
    this.pending = { seq, entry, text: stringifyRunFile(file), generation };
    void this.flush();
  }

  private async flush(): Promise<void> {
    if (this.writing || !this.storage) return;
    this.writing = true;
    try {
      while (this.pending) {
        const job = this.pending;
        this.pending = undefined;
        try {
          await this.storage.put(job.entry, job.text);
          if (job.seq > this.written) this.written = job.seq;
          this.failed = false;
          if (this.current && this.idOf(this.current) === job.entry.id) {
            this.onStatus({ generation: job.generation, note: `Saved in this browser after generation ${job.generation}.`, failed: false });
          }
          this.onWritten();
        } catch (err) {
          this.failed = true;
          this.onStatus({ generation: -1, note: `Not saved: browser storage refused the run (${err instanceof Error ? err.message : String(err)}).`, failed: true });
        }
      }
    } finally {
      this.writing = false;
    }
  }
}

