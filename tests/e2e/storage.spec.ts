/**
 * Runs kept in browser storage: a run saved each generation resumes after a reload and ends as
 * an uninterrupted run of the same seed; the page asks before a reload would lose a run; the
 * gallery imports the CLI's run files, replays and resumes them, exports them, and refuses a
 * bad file with its reason, changing nothing. Each test has its own browser context, so its
 * own IndexedDB. Tiny populations and half-second episodes keep it to seconds.
 */
import { readFileSync } from 'node:fs';
import type { Page } from '@playwright/test';
import { parseRunFile, type RunFile } from '../../src/evaluate/run-file.ts';
import { collectErrors, openApp } from './helpers.ts';
import { expect, test } from './test.ts';

const APP = './?population=4&seconds=0.5&workers=1';
const FIXTURE = new URL('../fixtures/run-monoped.json', import.meta.url);
const fixtureText = readFileSync(FIXTURE, 'utf8');
const CHARACTERS = ['monoped', 'biped', 'quadruped'];

test.use({ viewport: { width: 960, height: 600 } });
// Several pages, each loading MuJoCo in its page and its worker, on two shared cores.
test.describe.configure({ timeout: 240_000 });

const status = (page: Page) => page.locator('#status');
const terms = (page: Page) => page.locator('#terms');

/** Runs one generation with Step and waits until it is done and saved. */
async function step(page: Page, generation: number): Promise<void> {
  await page.getByRole('button', { name: 'Step', exact: true }).click();
  await expect(status(page)).toHaveAttribute('data-generation', String(generation));
  await expect(status(page)).toHaveAttribute('data-phase', 'paused');
}

async function waitSaved(page: Page, generation: number): Promise<void> {
  await expect(page.locator('#saved')).toHaveAttribute('data-generation', String(generation));
  await expect(page.locator('#saved')).toContainText(`Saved in this browser after generation ${generation}`);
}

function parse(text: string): RunFile {
  const r = parseRunFile(text, CHARACTERS);
  if (!r.ok) throw new Error(r.error);
  return r.value;
}

/** Exports gallery entry `name` (exact) and reads the downloaded run file. */
async function exportEntry(page: Page, name: string): Promise<{ file: RunFile; fileName: string }> {
  await openGallery(page);
  const item = page.locator('#gallery-list > li', { has: page.locator('.name', { hasText: new RegExp(`^${name}$`) }) });
  const downloading = page.waitForEvent('download');
  await item.getByRole('button', { name: 'Export', exact: true }).click();
  const download = await downloading;
  const path = await download.path();
  return { file: parse(readFileSync(path, 'utf8')), fileName: download.suggestedFilename() };
}

async function openGallery(page: Page): Promise<void> {
  if (await page.locator('#gallery').isHidden()) await page.getByRole('button', { name: 'Saved runs', exact: true }).click();
  await expect(page.locator('#gallery')).toBeVisible();
}

/** What two runs must share to have ended the same: everything but the clock. */
function outcome(file: RunFile) {
  return { settings: file.settings, history: file.history, best: file.best, state: file.state, evaluations: file.stats.evaluations, steps: file.stats.steps };
}

test('a run saved in the browser resumes after a reload and ends as the uninterrupted run does', async ({ isolatedPage }) => {
  // The uninterrupted run, in a context of its own (its own storage).
  const straight = await isolatedPage();
  const straightErrors = collectErrors(straight);
  await openApp(straight, APP);
  for (let g = 0; g <= 3; g++) await step(straight, g);
  await waitSaved(straight, 3);
  const fitness = await terms(straight).getAttribute('data-best-fitness');
  const expected = await exportEntry(straight, 'monoped-forward-seed1');
  expect(straightErrors).toEqual([]);
  await straight.close(); // done with it: its drawing would only slow the interrupted run

  // The same run, interrupted by a reload after generation 1.
  const page = await isolatedPage();
  const errors = collectErrors(page);
  const dialogs: string[] = [];
  page.on('dialog', (d) => {
    dialogs.push(d.type());
    void d.dismiss();
  });
  await openApp(page, APP);
  await expect(page.getByRole('button', { name: 'Resume saved run', exact: true })).toBeHidden();
  await step(page, 0);
  await step(page, 1);
  await waitSaved(page, 1);
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  await expect(page.locator('#notice')).toContainText('A run saved in this browser (monoped · forward · generation 1');
  await page.getByRole('button', { name: 'Resume saved run', exact: true }).click();
  await expect(status(page)).toHaveAttribute('data-generation', '1');
  await expect(status(page)).toHaveAttribute('data-phase', 'paused');
  await expect(page.locator('#chart')).toHaveAttribute('data-points', '2');
  await step(page, 2);
  await step(page, 3);
  await waitSaved(page, 3);
  await expect(terms(page)).toHaveAttribute('data-best-fitness', fitness!);
  const resumed = await exportEntry(page, 'monoped-forward-seed1');

  expect(outcome(resumed.file)).toEqual(outcome(expected.file));
  expect(resumed.fileName).toBe('monoped-forward-seed1.json');
  // One entry: the resumed run went on writing into the entry it came from.
  await expect(page.locator('#gallery-list > li')).toHaveCount(1);
  expect(dialogs).toEqual([]); // the reload lost nothing, so nothing was asked
  expect(errors).toEqual([]);
});

test('asks before a reload would lose a run that could not be saved', async ({ page }) => {
  // Storage refused, as in a private window that allows none: the run exists only in the page.
  await page.addInitScript(() => {
    IDBFactory.prototype.open = () => {
      throw new DOMException('The user denied permission to store data.', 'SecurityError');
    };
  });
  await openApp(page, APP);
  await expect(page.locator('#notice')).toContainText('Runs are not saved: browser storage is unavailable here');
  await step(page, 0);
  await expect(page.locator('#saved')).toContainText('Not saved');
  await expect(page.locator('#saved')).toHaveAttribute('data-failed', 'true');
  // A run file imported now cannot be kept, and is not replayed over the run, which exists nowhere else.
  await page.getByRole('button', { name: 'Saved runs', exact: true }).click();
  await page.locator('#gallery-import').setInputFiles({ name: 'run-monoped.json', mimeType: 'application/json', buffer: Buffer.from(fixtureText) });
  await expect(page.getByRole('alert')).toContainText('“run-monoped” was not replayed, so that the run in the page goes on, and it was not kept: browser storage is unavailable here');
  await expect(status(page)).toHaveAttribute('data-generation', '0');
  await page.getByRole('button', { name: 'Close', exact: true }).click();

  const dialogs: string[] = [];
  page.once('dialog', (d) => {
    dialogs.push(d.type());
    void d.dismiss(); // stay
  });
  await page.reload({ timeout: 3_000 }).catch(() => {}); // a dismissed reload never finishes
  await expect.poll(() => dialogs).toEqual(['beforeunload']);
  await expect(status(page)).toHaveAttribute('data-generation', '0'); // still here, run and all

  // After a reset nothing is left to lose: the reload goes ahead without asking.
  page.on('dialog', (d) => {
    dialogs.push(d.type());
    void d.accept();
  });
  await page.getByRole('button', { name: 'Reset', exact: true }).click();
  await expect(status(page)).toHaveAttribute('data-generation', '-1');
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect(dialogs).toEqual(['beforeunload']);
});

test('the gallery imports a CLI run file, replays its best, resumes and exports it; a bad file changes nothing', async ({ page }) => {
  const errors = collectErrors(page);
  const fixture = parse(fixtureText);
  await openApp(page, APP);
  await openGallery(page);
  await expect(page.locator('#gallery-empty')).toContainText('Nothing saved yet');
  await expect(page.locator('#gallery-usage')).toBeEmpty(); // no figure for storage that holds none of ours

  await page.locator('#gallery-import').setInputFiles({ name: 'run-monoped.json', mimeType: 'application/json', buffer: Buffer.from(fixtureText) });
  // Replayed at once, evaluated in this page: the very fitness the CLI computed.
  await expect(terms(page)).toHaveAttribute('data-best-fitness', String(fixture.best.fitness));
  await expect(status(page)).toContainText('Replaying the genome of the run file “run-monoped”');
  await expect(page.locator('#notice')).toBeEmpty(); // no disagreement with the file to report
  await expect(terms(page)).toHaveAttribute('data-replay-fitness', String(fixture.best.fitness), { timeout: 30_000 });
  await expect(page.locator('#check')).toHaveAttribute('data-matches', 'true');
  await expect(page.locator('#check')).toHaveText(`replay ended: Z = ${Number(fixture.best.fitness.toPrecision(6))}, its evaluation's, bit for bit`);
  await expect(page.locator('#error')).toBeEmpty();

  await openGallery(page);
  const items = page.locator('#gallery-list > li');
  await expect(items).toHaveCount(1);
  await expect(items.first()).toHaveAttribute('data-origin', 'import');
  await expect(items.first()).toHaveAttribute('data-resumable', 'true');
  await expect(items.first().locator('.meta')).toContainText('monoped · forward · seed 1 · generation 1');
  // What the runs take of this browser's storage, and whether it may clear them.
  await expect(page.locator('#gallery-usage')).toHaveText(/^Saved in this browser: [\d.]+ (B|kB|MB)( of at most [\d.]+ [kMGT]?B)?; the browser (keeps them|may clear them)/);

  // Bad files: each refused with its reason; the gallery and the replay stay as they were.
  const bad = [
    { name: 'not-json.json', text: '{"format": "evogait-run", ', why: /“not-json\.json” was not imported: not a JSON file/ },
    { name: 'other.json', text: '{"format": "something-else"}', why: /“other\.json” was not imported: not an evogait run file/ },
    { name: 'dragon.json', text: fixtureText.replace('"character": "monoped"', '"character": "dragon"'), why: /“dragon\.json” was not imported: bad settings in the run file: .*dragon/ },
    { name: 'short.json', text: fixtureText.replace(/"genome": \[\s*[-0-9.e]+,/, '"genome": ['), why: /“short\.json” was not imported: its best genome does not fit the monoped: the genome has 56 genes/ },
  ];
  for (const file of bad) {
    await page.locator('#gallery-import').setInputFiles({ name: file.name, mimeType: 'application/json', buffer: Buffer.from(file.text) });
    await expect(page.getByRole('alert')).toContainText(file.why);
    await expect(items).toHaveCount(1);
    await expect(terms(page)).toHaveAttribute('data-best-fitness', String(fixture.best.fitness));
  }
  // The message covers none of the gallery's buttons: a click at each one's centre meets it.
  for (const b of await page.locator('#gallery button').all()) {
    const reached = await b.evaluate((el) => {
      const r = el.getBoundingClientRect();
      return el.contains(document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2));
    });
    expect(reached, `${await b.textContent()} is covered`).toBe(true);
  }

  // Export gives back the same run file.
  const exported = await exportEntry(page, 'run-monoped');
  expect(exported.fileName).toBe('run-monoped.json');
  expect(exported.file).toEqual(fixture);

  // Resume goes on from the file's last generation, writing a run of this browser.
  await items.first().getByRole('button', { name: 'Resume', exact: true }).click();
  await expect(page.locator('#gallery')).toBeHidden();
  await expect(status(page)).toHaveAttribute('data-generation', String(fixture.history.at(-1)!.generation));
  await expect(page.locator('#error')).toBeEmpty();
  await step(page, fixture.history.length);
  await waitSaved(page, fixture.history.length);
  const continued = await exportEntry(page, 'run-monoped');
  expect(continued.file.history.slice(0, fixture.history.length)).toEqual(fixture.history);
  expect(continued.file.history).toHaveLength(fixture.history.length + 1);
  expect(continued.file.best.fitness).toBeGreaterThanOrEqual(fixture.best.fitness);
  expect(errors).toEqual([]);
});

test('a genome saved in the gallery replays after a reload; a deleted entry is gone', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, APP);
  await step(page, 0);
  await waitSaved(page, 0);
  const fitness = (await terms(page).getAttribute('data-best-fitness'))!;
  await openGallery(page);
  await page.getByRole('button', { name: 'Save the genome shown', exact: true }).click();
  await expect(page.locator('#notice')).toContainText('Saved the genome as “monoped-forward-Z');
  const genome = page.locator('#gallery-list > li[data-origin="genome"]');
  await expect(genome).toHaveCount(1);
  await expect(genome).toHaveAttribute('data-resumable', 'false');
  await expect(genome.getByRole('button', { name: 'Resume', exact: true })).toHaveCount(0);

  await page.reload();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'idle');
  await openGallery(page);
  await genome.getByRole('button', { name: 'Replay', exact: true }).click();
  await expect(terms(page)).toHaveAttribute('data-best-fitness', fitness);
  await expect(page.locator('#gallery')).toBeHidden();

  await openGallery(page);
  // Delete asks first: dismissed, the entry stays; accepted, it goes.
  const asked: string[] = [];
  page.once('dialog', (d) => void (asked.push(d.message()), d.dismiss()));
  await genome.getByRole('button', { name: 'Delete', exact: true }).click();
  await expect.poll(() => asked).toEqual([expect.stringMatching(/^Delete the genome “monoped-forward-Z.*” from this browser\? Unless you exported it, it is gone for good\.$/)]);
  await expect(genome).toHaveCount(1);
  page.once('dialog', (d) => void d.accept());
  await genome.getByRole('button', { name: 'Delete', exact: true }).click();
  await expect(genome).toHaveCount(0);
  await expect(page.locator('#gallery-list > li')).toHaveCount(1); // the run itself stays
  expect(errors).toEqual([]);
});

test('“Resume saved run” offers the run saved last, also one this page left, not the one found at load', async ({ page }) => {
  await openApp(page, APP);
  const resume = page.getByRole('button', { name: 'Resume saved run', exact: true });
  await expect(resume).toBeHidden(); // nothing saved yet
  await step(page, 0);
  await step(page, 1);
  await waitSaved(page, 1);
  // A shipped gait replaces the run (it is kept in the gallery): the run just left is the one to offer.
  await page.locator('#demo').selectOption('biped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'biped');
  await expect(resume).toBeVisible();
  await expect(resume).toHaveAttribute('title', /^monoped-forward-seed1: monoped · forward · generation 1, saved /);
  await resume.click();
  await expect(status(page)).toHaveAttribute('data-generation', '1');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');
});

test('a run file imported while a run is under way is added to the gallery; the run is not stopped for it', async ({ page }) => {
  await openApp(page, APP);
  await step(page, 0);
  await page.getByRole('button', { name: 'Saved runs', exact: true }).click();
  await page.locator('#gallery-import').setInputFiles({ name: 'run-monoped.json', mimeType: 'application/json', buffer: Buffer.from(fixtureText) });
  await expect(page.locator('#notice')).toHaveText('Imported “run-monoped” into Saved runs: Replay it there (the run in the page goes on).');
  await expect(status(page)).toHaveAttribute('data-generation', '0');
  await expect(status(page)).toHaveAttribute('data-phase', 'paused');
  await expect(page.locator('#gallery-list > li[data-origin="import"]')).toHaveCount(1);
});
