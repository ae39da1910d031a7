import { describe, expect, it } from 'vitest';
import { describeStorageUse, requestPersistence, storageUse } from '../../src/ui/saved-runs.ts';

/** A StorageManager as a browser gives it, with the answers a test sets. */
function manager(o: { usage?: number; quota?: number; persisted?: boolean; grants?: boolean; fails?: boolean }) {
  let persisted = o.persisted ?? false;
  let asked = 0;
  const m = {
    estimate: async () => {
      if (o.fails) throw new Error('denied');
      return { usage: o.usage, quota: o.quota };
    },
    persisted: async () => persisted,
    persist: async () => {
      asked++;
      persisted = o.grants ?? false;
      return persisted;
    },
    getDirectory: async () => {
      throw new Error('not used');
    },
  };
  return { storage: m as unknown as StorageManager, asked: () => asked };
}

describe('the gallery storage line', () => {
  it('says what is used, of how much, and whether the browser may clear it', async () => {
    const best = await storageUse(manager({ usage: 2_500_000, quota: 6e10 }).storage);
    expect(best).toEqual({ usage: 2_500_000, quota: 6e10, persisted: false });
    expect(describeStorageUse(best!)).toBe('Saved in this browser: 2.5 MB of at most 60 GB; the browser may clear them when the disk runs short, so export the runs you want to keep.');
    const kept = await storageUse(manager({ usage: 0, quota: 0, persisted: true }).storage);
    expect(describeStorageUse(kept!)).toBe('Saved in this browser: 0 B; the browser keeps them until you delete them.');
  });

  it('is left out where the browser does not tell', async () => {
    expect(await storageUse(undefined)).toBeUndefined();
    expect(await storageUse(manager({ fails: true }).storage)).toBeUndefined();
  });
});

describe('requestPersistence', () => {
  it('asks once, and not again once granted', async () => {
    const m = manager({ grants: true });
    expect(await requestPersistence(m.storage)).toBe(true);
    expect(await requestPersistence(m.storage)).toBe(true);
    expect(m.asked()).toBe(1);
  });

  it('answers false where the browser declines or cannot', async () => {
    expect(await requestPersistence(manager({ grants: false }).storage)).toBe(false);
    expect(await requestPersistence(undefined)).toBe(false);
  });
});
