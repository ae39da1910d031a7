/**
 * The gallery: runs and genomes kept in this browser, imported from run files (those the CLI
 * writes, `evogait evolve --out run.json`) and exported as such. An entry replays its best
 * genome; one that holds the strategy's state can be resumed.
 *
 * Everything from a file or from storage goes through `readRunFile` before the page uses it,
 * and is shown as text, never markup. A file that is refused changes nothing. Under the list, a
 * line says how much storage the runs take and whether the browser may clear them; an explicit
 * save or import asks it to keep them.
 *
 * For tests: `#gallery-list > li[data-id]` with `data-name`, `data-origin`, `data-resumable`;
 * `#gallery-usage`.
 */
import type { Result } from '../core/settings.ts';
import { MAX_RUN_FILE_BYTES, fileNameOf, readRunFile, type LoadedRun } from './run-files.ts';
import { describeStorageUse, requestPersistence, storageUse, type SavedEntry, type SavedRuns } from './saved-runs.ts';
import { byId, messageOf } from './dom.ts';

export interface GalleryActions {
  /** Replays a run's best genome; `label` names where it came from. */
  replay(run: LoadedRun, label: string): Promise<void>;
  /** Goes on with a saved run from its last generation. */
  resume(run: LoadedRun, entry: SavedEntry): void;
  /** The genome the page shows now, as a run file's text, with a name for it; or why there is none. */
  currentGenome(): Result<{ text: string; name: string }>;
  /** Shows an error ('' clears it) or, when it is fine, a notice. */
  report(result: Result<string>): void;
  /** Whether the page has a run under way (running or paused), which an import must not replace. */
  hasRun(): boolean;
}



function button(label: string, action: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = label;
  b.addEventListener('click', action);
  return b;
}

const ORIGIN_LABEL: Record<SavedEntry['origin'], string> = { autosave: 'run in this browser', import: 'imported file', genome: 'genome' };

export class Gallery {
  private readonly panel = byId('gallery', HTMLElement);
  private readonly list = byId('gallery-list', HTMLUListElement);
  private readonly empty = byId('gallery-empty', HTMLElement);
  private readonly usage = byId('gallery-usage', HTMLElement);
  private readonly input = byId('gallery-import', HTMLInputElement);
  private readonly openButton = byId('gallery-open', HTMLButtonElement);
  private readonly title = byId('gallery-title', HTMLElement);
  private refreshing: Promise<void> = Promise.resolve();

  constructor(
    private readonly storage: SavedRuns | undefined,
    /** Why there is no storage, when there is none. */
    private readonly unavailable: string,
    private readonly actions: GalleryActions,
  ) {
    this.openButton.addEventListener('click', () => this.toggle());
    byId('gallery-close', HTMLButtonElement).addEventListener('click', () => this.close());
    this.panel.addEventListener('keydown', (e) => {
      if (e.key === 'Escape') this.close();
    });
    byId('gallery-import-button', HTMLButtonElement).addEventListener('click', () => this.input.click());
    byId('gallery-save-genome', HTMLButtonElement).addEventListener('click', () => void this.saveGenome());
    this.input.addEventListener('change', () => {
      const files = [...(this.input.files ?? [])];
      this.input.value = ''; // the same file can be picked again
      void this.importFiles(files);
    });
  }

  get isOpen(): boolean {
    return !this.panel.hidden;
  }

  toggle(): void {
    if (this.isOpen) this.close();
    else this.open();
  }

  /** Shows the gallery and takes the focus to it: it comes after the settings panel in the page. */
  open(): void {
    this.panel.hidden = false;
    this.openButton.setAttribute('aria-expanded', 'true');
    this.title.focus();
    void this.refresh();
  }

  /** Hides the gallery; focus inside it goes back to the button that opened it, not to the page. */
  close(): void {
    const hadFocus = this.panel.contains(document.activeElement);
    this.panel.hidden = true;
    this.openButton.setAttribute('aria-expanded', 'false');
    if (hadFocus) this.openButton.focus();
  }

  /** Re-reads the list from storage (calls are queued, so the last one wins). */
  refresh(): Promise<void> {
    this.refreshing = this.refreshing.then(() => this.render()).catch((err: unknown) => console.warn(err));
    return this.refreshing;
  }

  /**
   * Imports run files: each is read and checked, and only one that passes is stored. The last
   * one imported is replayed, unless the page has a run under way (a pick in the list replaces a
   * run; an import only adds). A refused file is named with the reason.
   */
  async importFiles(files: readonly File[]): Promise<void> {
    const refused: string[] = [];
    let last: { run: LoadedRun; name: string; kept: boolean } | undefined;
    let stored = false;
    for (const file of files) {
      const read = await this.readFile(file);
      if (!read.ok) {
        refused.push(`“${file.name}” was not imported: ${read.error}`);
        continue;
      }
      const name = file.name.replace(/\.json$/i, '');
      let kept = false;
      if (this.storage) {
        try {
          await this.storage.put({ ...read.value.run.summary, id: crypto.randomUUID(), name, origin: 'import', savedAt: Date.now() }, read.value.text);
          stored = kept = true;
        } catch (err) {
          refused.push(`“${file.name}” could not be stored in this browser: ${messageOf(err)}`);
        }
      }
      last = { run: read.value.run, name, kept };
    }
    // Once per import, not per file: a browser that asks its user asks once.
    if (stored) void requestPersistence();
    await this.refresh();
    if (!last) {
      if (refused.length) this.actions.report({ ok: false, error: refused.join('\n') });
      return;
    }
    // A run under way is never replaced by an import, whether or not the file could be kept.
    const runGoesOn = this.actions.hasRun();
    if (!runGoesOn) await this.actions.replay(last.run, `the run file “${last.name}”`);
    const unkept = this.storage ? '' : `it was not kept: ${this.unavailable}`;
    if (refused.length) this.actions.report({ ok: false, error: refused.join('\n') });
    else if (runGoesOn && last.kept) this.actions.report({ ok: true, value: `Imported “${last.name}” into Saved runs: Replay it there (the run in the page goes on).` });
    else if (runGoesOn) this.actions.report({ ok: false, error: `“${last.name}” was not replayed, so that the run in the page goes on, and ${unkept}. Reset the run, then import it again to replay it.` });
    else if (unkept) this.actions.report({ ok: true, value: `Replaying “${last.name}”; ${unkept}` });
  }

  private async readFile(file: File): Promise<Result<{ run: LoadedRun; text: string }>> {
    if (file.size > MAX_RUN_FILE_BYTES) return { ok: false, error: `it is ${file.size} bytes; a run file has at most ${MAX_RUN_FILE_BYTES}` };
    let text: string;
    try {
      text = await file.text();
    } catch (err) {
      return { ok: false, error: `it could not be read (${messageOf(err)})` };
    }
    const read = readRunFile(text);
    return read.ok ? { ok: true, value: { run: read.value, text } } : read;
  }

  private async saveGenome(): Promise<void> {
    if (!this.storage) {
      this.actions.report({ ok: false, error: `Cannot save: ${this.unavailable}` });
      return;
    }
    const genome = this.actions.currentGenome();
    if (!genome.ok) {
      this.actions.report(genome);
      return;
    }
    const read = readRunFile(genome.value.text);
    if (!read.ok) {
      this.actions.report({ ok: false, error: `The genome could not be saved: ${read.error}` });
      return;
    }
    void requestPersistence();
    try {
      await this.storage.put({ ...read.value.summary, id: crypto.randomUUID(), name: genome.value.name, origin: 'genome', savedAt: Date.now() }, genome.value.text);
      this.actions.report({ ok: true, value: `Saved the genome as “${genome.value.name}”.` });
    } catch (err) {
      this.actions.report({ ok: false, error: `The genome could not be saved: ${messageOf(err)}` });
    }
    await this.refresh();
  }

  /** An entry's file, read and checked again: storage may hold what an older page wrote. */
  private async load(entry: SavedEntry): Promise<{ run: LoadedRun; text: string } | undefined> {
    const text = await this.storage?.read(entry.id);
    if (text === undefined) {
      this.actions.report({ ok: false, error: `“${entry.name}” is no longer in this browser's storage.` });
      await this.refresh();
      return undefined;
    }
    const read = readRunFile(text);
    if (!read.ok) {
      this.actions.report({ ok: false, error: `“${entry.name}” cannot be loaded: ${read.error}` });
      return undefined;
    }
    return { run: read.value, text };
  }

  private async render(): Promise<void> {
    if (!this.storage) {
      this.list.replaceChildren();
      this.empty.textContent = `Nothing can be saved: ${this.unavailable}`;
      this.empty.hidden = false;
      this.usage.textContent = '';
      return;
    }
    const [entries, use] = await Promise.all([this.storage.list(), storageUse()]);
    // The estimate is the site's whole storage (the database's own pages too): with nothing saved it would mislead.
    this.usage.textContent = use && entries.length > 0 ? describeStorageUse(use) : '';
    this.empty.textContent = 'Nothing saved yet. Runs are saved here as they evolve; import run files written by evogait evolve --out.';
    this.empty.hidden = entries.length > 0;
    // The list is rebuilt at every save (each generation of a run): focus on an entry's button stays on it.
    const focused = document.activeElement;
    const entry = focused instanceof HTMLElement && this.list.contains(focused) ? focused.closest('li') : null;
    const at = entry && { id: entry.dataset.id, label: focused!.textContent, index: [...this.list.children].indexOf(entry) };
    this.list.replaceChildren(...entries.map((e) => this.item(e)));
    if (at) {
      const items = [...this.list.children] as HTMLElement[];
      const same = items.find((li) => li.dataset.id === at.id) ?? items[Math.min(at.index, items.length - 1)]; // a deleted one: its neighbour
      const buttons = [...(same?.querySelectorAll('button') ?? [])];
      (buttons.find((b) => b.textContent === at.label) ?? buttons[0] ?? this.title).focus();
    }
  }

  private item(entry: SavedEntry): HTMLLIElement {
    const li = document.createElement('li');
    li.dataset.id = entry.id;
    li.dataset.name = entry.name;
    li.dataset.origin = entry.origin;
    li.dataset.resumable = String(entry.resumable);
    const name = document.createElement('span');
    name.className = 'name';
    name.textContent = entry.name;
    const meta = document.createElement('span');
    meta.className = 'meta';
    const fitness = Number.isFinite(entry.fitness) ? `Z ${Number(entry.fitness.toPrecision(4))}` : 'Z –';
    const generation = entry.generation >= 0 ? `generation ${entry.generation}` : 'no history';
    meta.textContent = [entry.character, entry.command, `seed ${entry.seed}`, generation, fitness, ORIGIN_LABEL[entry.origin], new Date(entry.savedAt).toLocaleString()].join(' · ');
    const actions = document.createElement('span');
    actions.className = 'actions';
    actions.append(
      button('Replay', () => void this.replayEntry(entry)),
      ...(entry.resumable ? [button('Resume', () => void this.resumeEntry(entry))] : []),
      button('Export', () => void this.exportEntry(entry)),
      button('Delete', () => void this.deleteEntry(entry)),
    );
    li.append(name, meta, actions);
    return li;
  }

  private async replayEntry(entry: SavedEntry): Promise<void> {
    const loaded = await this.load(entry);
    if (loaded) await this.actions.replay(loaded.run, `“${entry.name}”`);
  }

  private async resumeEntry(entry: SavedEntry): Promise<void> {
    const loaded = await this.load(entry);
    if (!loaded) return;
    if (!loaded.run.resume) {
      this.actions.report({ ok: false, error: `“${entry.name}” holds no strategy state to resume from.` });
      return;
    }
    this.actions.resume(loaded.run, entry);
    this.close();
  }

  private async exportEntry(entry: SavedEntry): Promise<void> {
    const text = await this.storage?.read(entry.id);
    if (text === undefined) {
      this.actions.report({ ok: false, error: `“${entry.name}” is no longer in this browser's storage.` });
      return;
    }
    const url = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = fileNameOf(entry.name);
    document.body.append(a);
    a.click();
    a.remove();
    // The download has taken the blob by the next task; the URL is not needed after.
    setTimeout(() => URL.revokeObjectURL(url), 0);
  }

  private async deleteEntry(entry: SavedEntry): Promise<void> {
    // No undo: storage keeps no copy, so a slip of the mouse would lose a run for good.
    const what = entry.origin === 'genome' ? 'genome' : 'run';
    if (!window.confirm(`Delete the ${what} “${entry.name}” from this browser? Unless you exported it, it is gone for good.`)) return;
    try {
      await this.storage?.delete(entry.id);
    } catch (err) {
      this.actions.report({ ok: false, error: `“${entry.name}” could not be deleted: ${messageOf(err)}` });
    }
    await this.refresh();
  }
}
