/**
 * Runs and genomes kept in this browser (IndexedDB, through `idb`). Each entry is the text of a
 * run file (src/evaluate/run-file.ts), exactly what the CLI writes and reads, plus a summary
 * for the gallery's list. The text is stored, not a structured clone, so that whatever comes
 * back out of storage goes through the same parser as a file from elsewhere.
 *
 * Summaries and texts sit in two object stores, so listing the gallery never reads every file.
 */
import { openDB, type DBSchema, type IDBPDatabase } from 'idb';
import { formatBytes } from './bytes.ts';

export const DATABASE_NAME = 'evogait';
const DATABASE_VERSION = 1;

/** Where an entry came from: the page's own run, a file imported, or a genome saved alone. */
export type EntryOrigin = 'autosave' | 'import' | 'genome';

export interface EntrySummary {
  character: string;
  command: string;
  seed: number;
  /** Last generation the file holds; -1 for a genome without history. */
  generation: number;
  /** The best's fitness (NaN when unknown). */
  fitness: number;
  /** Whether the file holds the strategy's state, so the run can go on. */
  resumable: boolean;
}

export interface SavedEntry extends EntrySummary {
  id: string;
  /** What the gallery shows and exports the file as (without `.json`). */
  name: string;
  origin: EntryOrigin;
  /** Milliseconds since the epoch. */
  savedAt: number;
}

interface Schema extends DBSchema {
  entries: { key: string; value: SavedEntry };
  files: { key: string; value: string };
}

export class SavedRuns {
  private constructor(private readonly db: IDBPDatabase<Schema>) {}

  /** Opens (creating on first use) this browser's store; rejects where IndexedDB is unavailable. */
  static async open(): Promise<SavedRuns> {
    const db = await openDB<Schema>(DATABASE_NAME, DATABASE_VERSION, {
      upgrade(db) {
        db.createObjectStore('entries', { keyPath: 'id' });
        db.createObjectStore('files');
      },
    });
    return new SavedRuns(db);
  }

  /** Every entry, newest first. */
  async list(): Promise<SavedEntry[]> {
    const all = await this.db.getAll('entries');
    return all.sort((a, b) => b.savedAt - a.savedAt || (a.id < b.id ? -1 : 1));
  }

  /** The run file's text of entry `id`, or undefined if it is gone. */
  read(id: string): Promise<string | undefined> {
    return this.db.get('files', id);
  }

  /** Writes entry and text together: a reader never sees one without the other. */
  async put(entry: SavedEntry, text: string): Promise<void> {
    const tx = this.db.transaction(['entries', 'files'], 'readwrite');
    await Promise.all([tx.objectStore('entries').put(entry), tx.objectStore('files').put(text, entry.id), tx.done]);
  }

  async delete(id: string): Promise<void> {
    const tx = this.db.transaction(['entries', 'files'], 'readwrite');
    await Promise.all([tx.objectStore('entries').delete(id), tx.objectStore('files').delete(id), tx.done]);
  }

  close(): void {
    this.db.close();
  }
}

/** How much storage this page's origin uses, of how much it may, and whether the browser keeps it under storage pressure. */
export interface StorageUse {
  usage: number;
  quota: number;
  /** False: best-effort storage, which the browser may clear when the disk runs short. */
  persisted: boolean;
}

/** The origin's storage use (the saved runs, mostly), or undefined where the browser does not tell it. */
export async function storageUse(storage: StorageManager | undefined = globalThis.navigator?.storage): Promise<StorageUse | undefined> {
  if (!storage?.estimate) return undefined;
  try {
    const { usage = 0, quota = 0 } = await storage.estimate();
    return { usage, quota, persisted: storage.persisted ? await storage.persisted() : false };
  } catch {
    return undefined;
  }
}

/**
 * Asks the browser to keep the saved runs when the disk runs short (by default it may clear a
 * site's storage then). Called on a person's explicit save or import: a browser that asks its
 * user (Firefox) asks then, not on opening the page. Resolves to whether it will keep them.
 */
export async function requestPersistence(storage: StorageManager | undefined = globalThis.navigator?.storage): Promise<boolean> {
  try {
    if (!storage?.persist) return false;
    return (await storage.persisted?.()) || (await storage.persist());
  } catch {
    return false;
  }
}

/** The gallery's line on storage: what is used, what may be, and whether the browser may clear it. */
export function describeStorageUse(use: StorageUse): string {
  const kept = use.persisted
    ? 'the browser keeps them until you delete them'
    : 'the browser may clear them when the disk runs short, so export the runs you want to keep';
  const quota = use.quota > 0 ? ` of at most ${formatBytes(use.quota)}` : '';
  return `Saved in this browser: ${formatBytes(use.usage)}${quota}; ${kept}.`;
}
