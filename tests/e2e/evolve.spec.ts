/**
 * Evolution in the page: generations in Web Workers, the chart and counter, share links that
 * replay bit for bit in a new page, bad links, refused values, keys, and a worker without MuJoCo.
 * Small populations and short episodes keep it quick on two slow cores.
 */
import { readFileSync } from 'node:fs';
import type { Page } from '@playwright/test';
import { expect, test } from './test.ts';
import { DEFAULT_SETTINGS, cloneSettings } from '../../src/core/settings.ts';
import { characterIds, getCharacter, modelFingerprintOf } from '../../src/characters/registry.ts';
import { decodeGenomeFragment, encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { mirrorGenome } from '../../src/core/mirror.ts';
import { mirrorFor } from '../../src/evaluate/evolution.ts';
import { controllerShape } from '../../src/sim/sensors.ts';
import { collectErrors, generation, openApp, pickSetting, typeSetting, waitForGeneration } from './helpers.ts';

const terms = (page: Page) => page.locator('#terms');

// Software rendering shares the cores with the workers: fewer pixels, faster generations.
test.use({ viewport: { width: 800, height: 500 } });

test('evolves the monoped; the share link replays the same terms, bit for bit, in a new page', async ({ page, context }) => {
  const errors = collectErrors(page);
  await openApp(page);
  // Through the panel, as a person would: a small population and short episodes.
  await typeSetting(page, 'population', '8');
  await typeSetting(page, 'seconds', '2');
  await expect(page.locator('#error')).toBeEmpty();

  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await waitForGeneration(page, 3);
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  const g = await generation(page);
  expect(g).toBeGreaterThanOrEqual(3);
  await expect(page.locator('#status')).toContainText(`generation ${g}`);
  await expect(page.locator('#status')).not.toContainText('evaluations/s'); // paused, nothing is evaluated
  await expect(page.locator('#chart')).toHaveAttribute('data-points', String(g + 1)); // generation 0 … g
  await expect(page.locator('#chart')).toHaveAttribute('data-generations', `0–${g}`);
  await expect(page.locator('#chart canvas')).toBeVisible();

  const fitness = (await terms(page).getAttribute('data-best-fitness'))!;
  const bestTerms = (await terms(page).getAttribute('data-best-terms'))!;
  expect(Number(fitness)).toBeGreaterThan(0);
  test.info().annotations.push({ type: 'evaluations/s (1 worker, 8 × 2 s)', description: (await page.locator('#status').textContent()) ?? '' });
  test.info().annotations.push({ type: 'replay frames/s while evolving', description: (await page.locator('body').getAttribute('data-fps')) ?? '' });

  await page.getByRole('button', { name: 'Share' }).click();
  const link = await page.locator('#share-url').inputValue();
  expect(link).toMatch(/#genome=[A-Za-z0-9_-]+$/);

  const shared = await context.newPage();
  const sharedErrors = collectErrors(shared);
  await shared.goto(link);
  await expect(terms(shared)).toHaveAttribute('data-best-fitness', fitness);
  await expect(terms(shared)).toHaveAttribute('data-best-terms', bestTerms);
  // The real-time replay ends with the same terms too.
  await expect(terms(shared)).toHaveAttribute('data-replay-fitness', fitness, { timeout: 30_000 });
  await expect(terms(shared)).toHaveAttribute('data-replay-terms', bestTerms);
  await expect(shared.locator('#check')).toHaveAttribute('data-matches', 'true');

  // "Evolve from here" goes on from the shared genome: the first individual is that genome.
  await typeSetting(shared, 'population', '6');
  await shared.getByRole('button', { name: 'Evolve from here' }).click();
  await waitForGeneration(shared, 1);
  expect(Number(await terms(shared).getAttribute('data-best-fitness'))).toBeGreaterThanOrEqual(Number(fitness));
  expect(errors).toEqual([]);
  expect(sharedErrors).toEqual([]);
});

test('evolves the quadruped mirror-symmetric, as the query string asks: the shared best is tied left to right', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, './?character=quadruped&mirror=antiphase&population=6&seconds=1');
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await waitForGeneration(page, 2);
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await page.getByRole('button', { name: 'Share' }).click();
  const link = await page.locator('#share-url').inputValue();
  const shared = decodeGenomeFragment(link.slice(link.indexOf('#')), characterIds);
  if (!shared.ok) throw new Error(shared.error);
  const { settings, genome } = shared.value;
  expect([settings.character, settings.controller.mirror]).toEqual(['quadruped', 'antiphase']);
  const mirror = mirrorFor(settings, getCharacter('quadruped'), controllerShape(getCharacter('quadruped'), settings.controller))!;
  expect(mirrorGenome(mirror, Float32Array.from(genome))).toEqual(genome);
  expect(errors).toEqual([]);
});

test('a malformed, truncated, tampered or oversized link says why, and the app still evolves', async ({ page }) => {
  const errors = collectErrors(page);
  const settings = cloneSettings(DEFAULT_SETTINGS);
  const good = encodeGenomeFragment(settings, new Float32Array(40).fill(0.25), modelFingerprintOf(settings.character)).slice('genome='.length);
  const tampered = good.slice(0, 20) + (good[20] === 'A' ? 'B' : 'A') + good.slice(21);
  const cases: [string, RegExp][] = [
    ['genome=not*base64', /characters that base64url does not use/],
    [`genome=${good.slice(0, 30)}`, /truncated|damaged/],
    [`genome=${tampered}`, /checksum does not match/],
    [`genome=${'A'.repeat(40_000)}`, /too long/],
    [`genome=${good}`, /does not fit its character/], // well-formed, but 40 genes is no monoped network
  ];
  // The first as the page opens, the others as the fragment changes under it.
  await openApp(page, `./?population=6&seconds=1#${cases[0][0]}`);
  for (const [fragment, why] of cases) {
    await page.evaluate((f) => (location.hash = f), fragment);
    await expect(page.getByRole('alert')).toContainText("This link's genome cannot be replayed");
    await expect(page.getByRole('alert')).toContainText(why);
    await page.evaluate(() => (document.getElementById('error')!.textContent = '')); // so the next message is new
  }
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await waitForGeneration(page, 1);
  // A good link replaces the run, and says where the run is kept.
  await expect(page.locator('#saved')).toContainText('Saved in this browser after generation');
  const shipped = (JSON.parse(readFileSync('public/genomes/monoped-forward.json', 'utf8')) as { best: { url: string } }).best.url;
  await page.evaluate((f) => (location.hash = f), shipped);
  await expect(page.locator('#notice')).toContainText(/The run was stopped at generation \d+ to replay this link; Saved runs keeps it as of generation \d+\./);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'idle');
  // So do another character and a shipped gait.
  await typeSetting(page, 'seconds', '1');
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await waitForGeneration(page, 1);
  await expect(page.locator('#saved')).toContainText('Saved in this browser after generation');
  await pickSetting(page, 'character', 'Biped');
  await expect(page.locator('#notice')).toContainText(/The run was stopped at generation \d+ to switch to the biped; Saved runs keeps it as of generation \d+\./);
  // The biped's preset overwrites the population the address gave, and says so.
  await expect(page.locator('#notice')).toContainText(/Preset biped × forward applied: .*population μ 0 \(was 6\)/);
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await waitForGeneration(page, 1);
  await expect(page.locator('#saved')).toContainText('Saved in this browser after generation');
  await page.locator('#demo').selectOption('monoped');
  await expect(page.locator('#notice')).toContainText(/The run was stopped at generation \d+ to replay the evolved monoped; Saved runs keeps it as of generation \d+\./);
  expect(errors).toEqual([]);
});

test("a link's character is shown over the address's, and the page says so", async ({ page }) => {
  const shipped = (JSON.parse(readFileSync('public/genomes/monoped-forward.json', 'utf8')) as { best: { url: string } }).best.url;
  await openApp(page, `./?character=biped${shipped}`);
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');
  await expect(page.locator('#notice')).toContainText("The link is for the monoped, so the monoped is shown, not the address's biped.");
});

test('an out-of-range value is refused with its range; space pauses and resumes, backspace resets', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, './?population=6&seconds=1');
  // Each is refused with its range, and the box shows the value kept; among them what lil-gui
  // alone would take as 12 (`12abc`), put back silently (`abc`), or clamp to the slider's end (3).
  const refused: [name: string, typed: string, says: string[], kept?: string][] = [
    // Named as the panel names them, not by the address's names.
    ['population', '20000', ['population μ must be an integer from 0 to 10000; got 20000'], '6'],
    ['max-steps', '0', ['s_max (step cap) must be an integer from 1 to 1000; got 0']],
    ['population', '12abc', ['population μ must be an integer from 0 to 10000; got "12abc"'], '6'],
    ['seconds', 'abc', ['episode length (s) must be a number from', 'got "abc"'], '1'],
    ['fall-factor', '3', ['fall cost (× score) must be a number from 0 to 1; got 3'], '0.5'],
    ['workers', '0x2', ['workers (Web Workers) must be an integer from 1 to 64; got "0x2"']],
    ['workers', '99', ['workers (Web Workers) must be an integer from 1 to 64; got 99']],
  ];
  for (const [name, typed, says, kept] of refused) {
    await typeSetting(page, name, typed);
    for (const text of says) await expect(page.getByRole('alert')).toContainText(text);
    if (kept !== undefined) await expect(page.locator(`[data-setting="${name}"] input`)).toHaveValue(kept);
  }
  await typeSetting(page, 'population', '7');
  await expect(page.locator('#error')).toBeEmpty();
  await expect(page.locator('[data-setting="population"] input')).toHaveValue('7');

  await page.locator('#view').click(); // focus leaves the panel
  await page.keyboard.press(' ');
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'running');
  await waitForGeneration(page, 1);
  await page.keyboard.press(' ');
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  await page.keyboard.press('Backspace');
  await expect(page.locator('#status')).toHaveAttribute('data-generation', '-1');
  await expect(page.locator('#chart')).toHaveAttribute('data-points', '0');
  await expect(page.locator('#chart')).toHaveAttribute('data-generations', '0–1'); // not the run reset's axis
  expect(errors).toEqual([]);
});

test('s_max re-scores the population at once; η applies from the next generation', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, './?population=6&seconds=1');
  await page.getByRole('button', { name: 'Step' }).click();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  await typeSetting(page, 'max-steps', '1');
  await expect(page.locator('#notice')).toContainText('re-scored');
  const after = JSON.parse((await terms(page).getAttribute('data-best-terms'))!) as { sumZ: number; steps: number; fell: boolean };
  const fitness = Number(await terms(page).getAttribute('data-best-fitness'));
  expect(fitness).toBe(Math.min(after.steps, 1) * after.sumZ * (after.fell ? 0.5 : 1)); // equation (5) with s_max = 1, fall cost 0.5
  await expect(terms(page).locator('tr', { hasText: 'fitness Z' }).locator('td').nth(1)).toHaveAttribute('title', String(fitness));
  await expect(terms(page).locator('tr', { hasText: 'of the trials' })).toBeHidden(); // one trial: the nominal episode is the evaluation

  await typeSetting(page, 'eta', '0.5');
  await expect(page.locator('#notice')).toContainText('takes effect from the next generation');
  await page.getByRole('button', { name: 'Step' }).click();
  await expect(page.locator('#status')).toHaveAttribute('data-generation', '1');
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  await expect(page.locator('#notice')).toContainText('Re-evaluated the population under the new η (energy weight)');
  expect(errors).toEqual([]);
});

test("with disturbed trials the best's Z is its nominal episode's, as the replay's, and the trials' mean has a row of its own", async ({ page }) => {
  await openApp(page, './?population=4&seconds=1&trials=3&trials-from=0');
  await page.getByRole('button', { name: 'Step' }).click();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  const best = JSON.parse((await terms(page).getAttribute('data-best-terms'))!) as { sumZ: number; steps: number; fell: boolean };
  const nominal = Math.min(best.steps, 20) * best.sumZ * (best.fell ? 0.5 : 1); // equation (5), s_max 20
  const mean = Number(await terms(page).getAttribute('data-best-fitness'));
  expect(mean, 'the disturbed starts score otherwise than the nominal one').not.toBe(nominal);
  const row = (label: string) => terms(page).locator('tr', { hasText: label }).locator('td');
  await expect(row('fitness Z').nth(1)).toHaveAttribute('title', String(nominal));
  await expect(row('Z, mean of the trials').nth(1)).toHaveAttribute('title', String(mean));
  await expect(row('Z, mean of the trials').nth(2)).toHaveText('–'); // the replay plays the nominal episode only
  await expect(page.locator('#check')).toHaveText(/ended: Z = .*its evaluation's, bit for bit$/, { timeout: 30_000 });
});

test('a worker that cannot load MuJoCo: the run stops and says why', async ({ page }) => {
  let requests = 0;
  // The page's own MuJoCo loads; every worker's fails.
  await page.route('**/*.wasm', (route) => (++requests === 1 ? route.continue() : route.fulfill({ status: 404, body: 'not here' })));
  await openApp(page, './?population=4&seconds=1&workers=1');
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await expect(page.getByRole('alert')).toContainText('Every evaluation of generation 0 failed, so the run stopped', { timeout: 30_000 });
  await expect(page.getByRole('alert')).toContainText('A worker could not load MuJoCo');
  await expect(page.locator('#status')).not.toHaveAttribute('data-phase', 'running');
});

test('a worker whose script does not start: the run stops and says so', async ({ page }) => {
  // A browser tells the page nothing of a worker's error event; the message says what is left.
  await page.route('**/web-worker*.js', (route) => route.fulfill({ status: 200, contentType: 'text/javascript', body: 'this is not a script (' }));
  await openApp(page, './?population=4&seconds=1&workers=1');
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await expect(page.getByRole('alert')).toContainText('Every evaluation of generation 0 failed, so the run stopped', { timeout: 30_000 });
  await expect(page.getByRole('alert')).toContainText('a worker stopped without a message: its script failed to load or to start');
  await expect(page.locator('#status')).not.toHaveAttribute('data-phase', 'running');
});

test('a worker that cannot load MuJoCo beside ones that can: the run goes on', async ({ page }) => {
  let requests = 0;
  // The page's own MuJoCo loads; after it, every other worker's load fails, replacements included.
  await page.route('**/*.wasm', (route) => (++requests === 1 || requests % 2 === 0 ? route.continue() : route.fulfill({ status: 404, body: 'not here' })));
  await openApp(page, './?population=4&seconds=1&workers=2');
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await expect.poll(async () => Number(await page.locator('#status').getAttribute('data-generation')), { timeout: 90_000 }).toBeGreaterThanOrEqual(2);
  await expect(page.locator('#error')).not.toContainText('so the run stopped');
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'running');
  expect(requests).toBeGreaterThan(2); // a worker did fail to load
});
