/**
 * The app's views beyond its canvas: the network view, a second window that follows the run
 * over a BroadcastChannel, the embed snippet played in a plain page of another origin, a view
 * page watching a headless `evogait evolve --serve`, and the "Enter VR" button only where
 * WebXR offers immersive VR. Small populations and short episodes keep it quick.
 */
import { spawn } from 'node:child_process';
import { readFileSync } from 'node:fs';
import type { Page } from '@playwright/test';
import { expect, test } from './test.ts';
import { collectErrors, MUJOCO_LOAD_MS, openApp, waitForGeneration, expectKeyboardOrbit } from './helpers.ts';

const APP_PORT = Number(process.env.E2E_PORT ?? 4173);
const EMBED = `http://localhost:${APP_PORT + 1}/`;
const SERVE_PORT = APP_PORT + 2;
const QUICK = './?population=6&seconds=1&workers=1';

test.use({ viewport: { width: 800, height: 500 } });

async function evolve(page: Page, generations: number): Promise<void> {
  await page.locator('#start').click();
  await waitForGeneration(page, generations);
  await expect(page.locator('#start')).toHaveText('Pause');
  await page.locator('#start').click();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
}

const networkState = (page: Page, root = '#network-panel') =>
  page.locator(`${root} .network-view`).evaluate((v: HTMLElement) => ({ frames: Number(v.dataset.frames ?? 0), neurons: v.dataset.neurons ?? '', terms: v.dataset.terms ?? '' }));

test("a view page whose address it cannot follow says why, and stops saying it is loading", async ({ page }) => {
  for (const [query, why] of [
    ['serve=ws://[::1]:8765', 'serve must be an address on this machine (127.0.0.1 or localhost)'],
    ['serve=garbage', 'serve must be a WebSocket address'],
    ['app=<b>', 'app must name an app page'],
  ]) {
    await page.goto(`./view.html?${query}`);
    await expect(page.getByRole('alert')).toContainText(why);
    await expect(page.getByRole('status')).toHaveText('Following no run: see the message.');
  }
});

test('the Network button shows the controller, which updates while the replay runs', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, QUICK);
  await expect(page.locator('#network-panel')).toBeHidden();
  await evolve(page, 1);
  await page.locator('#network-toggle').click();
  await expect(page.locator('#network-panel')).toBeVisible();
  await expect(page.locator('#network-toggle')).toHaveAttribute('aria-pressed', 'true');
  await expect.poll(async () => (await networkState(page)).neurons).not.toBe('');
  const a = await networkState(page);
  await expect.poll(async () => (await networkState(page)).neurons).not.toBe(a.neurons);
  const b = await networkState(page);
  expect(b.frames).toBeGreaterThan(a.frames);
  expect(Object.keys(JSON.parse(b.terms))).toEqual(['d', 'e', 'p', 'steps']);
  await page.locator('#network-toggle').click();
  await expect(page.locator('#network-panel')).toBeHidden();
  expect(errors).toEqual([]);
});

test('a view of a page that replays a genome outside a run says where the genome came from', async ({ page, context }) => {
  const errors = collectErrors(page);
  await openApp(page); // the bare address plays the default character's evolved gait
  await expect(page.locator('#status')).toHaveText(/^Replaying the genome of the evolved monoped\./);
  const fitness = (await page.locator('#terms').getAttribute('data-best-fitness'))!;
  const [view] = await Promise.all([context.waitForEvent('page'), page.locator('#view-window').click()]);
  const viewErrors = collectErrors(view);
  await expect(view.locator('body')).toHaveAttribute('data-best-fitness', fitness);
  await expect(view.locator('#status')).toHaveText('Replaying the genome of the evolved monoped');
  await expect(view.locator('#status')).toHaveAttribute('data-generation', '-1');
  // Another genome opened while the view is open is named too (it was "the link").
  await page.locator('#demo').selectOption('biped');
  await expect(view.locator('#status')).toHaveText('Replaying the genome of the evolved biped');
  // Its scene takes the focus from Tab and orbits by keyboard, as the app's does.
  const scene = view.getByRole('img', { name: /the character, simulated/ });
  await view.keyboard.press('Tab');
  await expect(scene).toBeFocused();
  await expectKeyboardOrbit(view, scene);
  expect(errors).toEqual([]);
  expect(viewErrors).toEqual([]);
});

test('View opens a second window that receives the best genome and replays it', async ({ page, context }) => {
  const errors = collectErrors(page);
  await openApp(page, QUICK);
  const [view] = await Promise.all([context.waitForEvent('page'), page.locator('#view-window').click()]);
  const viewErrors = collectErrors(view);
  await expect(view.locator('body')).toHaveAttribute('data-source', 'app');
  await evolve(page, 2);
  const fitness = (await page.locator('#terms').getAttribute('data-best-fitness'))!;
  const generation = (await page.locator('#status').getAttribute('data-generation'))!;
  await expect(view.locator('body')).toHaveAttribute('data-best-fitness', fitness);
  await expect(view.locator('#status')).toHaveAttribute('data-generation', generation);
  await expect(view.locator('body')).toHaveAttribute('data-ready', 'true');
  await expect.poll(async () => (await networkState(view, '#network')).neurons).not.toBe('');

  // A view opened later asks for the best and gets it at once.
  const late = await context.newPage();
  await late.goto('./view.html');
  await expect(late.locator('body')).toHaveAttribute('data-best-fitness', fitness);
  await late.close();

  // A reset, and the page going away, end what the view shows.
  await page.locator('#reset').click();
  await expect(view.locator('#status')).toHaveText(`The run ended after generation ${generation}: the run was reset in the app`);
  await evolve(page, 1);
  await expect(view.locator('#status')).not.toContainText('reset');
  await page.close();
  await expect(view.locator('#status')).toContainText('the app page was closed or reloaded');
  expect(errors).toEqual([]);
  expect(viewErrors).toEqual([]);
});

test('where two app pages run, a view follows the page whose View opened it, then the next once that page is gone', async ({ page, context }) => {
  const biped = await context.newPage();
  const errors = [...collectErrors(page), ...collectErrors(biped)];
  await openApp(page, `${QUICK}&character=monoped`);
  await openApp(biped, `${QUICK}&character=biped`);
  const best = async (p: Page) => ({
    generation: (await p.locator('#status').getAttribute('data-generation'))!,
    fitness: (await p.locator('#terms').getAttribute('data-best-fitness'))!,
  });
  const shows = async (view: Page, b: { generation: string; fitness: string }) => {
    await expect(view.locator('#status')).toHaveAttribute('data-generation', b.generation);
    await expect(view.locator('body')).toHaveAttribute('data-best-fitness', b.fitness);
  };
  const [fromBiped] = await Promise.all([context.waitForEvent('page'), biped.locator('#view-window').click()]);
  const [fromMonoped] = await Promise.all([context.waitForEvent('page'), page.locator('#view-window').click()]);
  const viewErrors = [...collectErrors(fromBiped), ...collectErrors(fromMonoped)];
  await evolve(biped, 1);
  const bipedBest = await best(biped);
  await shows(fromBiped, bipedBest);
  // The monoped's page posts every generation; the biped's view passes them over.
  await evolve(page, 3);
  const monopedBest = await best(page);
  await shows(fromMonoped, monopedBest);
  await fromBiped.waitForTimeout(300);
  await shows(fromBiped, bipedBest);
  expect(Number(await fromBiped.locator('body').getAttribute('data-messages'))).toBe(Number(bipedBest.generation) + 1);

  // The biped's page gone, its view takes the next page that posts.
  await biped.close();
  await expect(fromBiped.locator('#status')).toContainText('the app page was closed or reloaded');
  await page.locator('#step').click();
  await waitForGeneration(page, Number(monopedBest.generation) + 1);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  const next = await best(page);
  await shows(fromBiped, next);
  await shows(fromMonoped, next);
  expect(errors).toEqual([]);
  expect(viewErrors).toEqual([]);
});

test("a view whose page is gone plays the next page's best at once, not after the episode it was playing", async ({ page, context }) => {
  const shipped = (JSON.parse(readFileSync('public/genomes/monoped-forward.json', 'utf8')) as { best: { url: string } }).best.url;
  const other = await context.newPage();
  const errors = [...collectErrors(page), ...collectErrors(other)];
  // A 10 s episode of the same character, so that only the change of page can cut it short.
  await openApp(page, `./${shipped}`);
  await openApp(other, `${QUICK}&character=monoped`);
  const [view] = await Promise.all([context.waitForEvent('page'), page.locator('#view-window').click()]);
  const viewErrors = collectErrors(view);
  const linkFitness = (await page.locator('#terms').getAttribute('data-best-fitness'))!;
  await expect(view.locator('body')).toHaveAttribute('data-playing-fitness', linkFitness, { timeout: MUJOCO_LOAD_MS });

  await page.close();
  await expect(view.locator('#status')).toContainText(/the app page was closed or reloaded/i);
  // Generation 0 only: a later best of the same run waits for the episode's end, as it should.
  await other.locator('#step').click();
  await expect(other.locator('#status')).toHaveAttribute('data-generation', '0');
  const fitness = (await other.locator('#terms').getAttribute('data-best-fitness'))!;
  await expect(view.locator('body')).toHaveAttribute('data-best-fitness', fitness);
  await expect.poll(async () => (await view.locator('body').getAttribute('data-handled')) === (await view.locator('body').getAttribute('data-messages'))).toBe(true);
  // Read once, as the message was handled: the new best plays already.
  expect(await view.locator('body').getAttribute('data-playing-fitness')).toBe(fitness);
  expect(errors).toEqual([]);
  expect(viewErrors).toEqual([]);
});

test('Embed copies a snippet that plays the genome in a plain page of another origin', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, QUICK);
  await expect(page.locator('#embed')).toBeDisabled();
  await evolve(page, 1);
  await page.locator('#embed').click();
  const snippet = await page.locator('#share-url').inputValue();
  expect(snippet).toMatch(new RegExp(`^<script type="module" src="http://localhost:${APP_PORT}/evogait-player\\.js"></script> <evogait-player genome="genome=[A-Za-z0-9_-]+" autoplay controls="minimal">Loading the evolved gait… [^<]+</evogait-player>$`));
  const fitness = Number(await page.locator('#terms').getAttribute('data-best-fitness'));
  // The snippet goes elsewhere, as a teacher's would; the app's live replay stops rendering.
  const context = page.context();
  await page.close();

  const embedded = await context.newPage();
  // The page's own script tag loads the same module (the snippet's address): the element goes in as given.
  await embedded.goto(`${EMBED}?paste=${encodeURIComponent(snippet.slice(snippet.indexOf('<evogait-player')))}`);
  await expect(embedded.locator('evogait-player')).toHaveAttribute('data-state', 'ready', { timeout: MUJOCO_LOAD_MS });
  // Upgraded, it draws its shadow root: the fallback text inside it is no longer rendered.
  expect(await embedded.locator('evogait-player').evaluate((el) => [el.textContent?.startsWith('Loading the evolved gait…'), (el as HTMLElement).innerText])).toEqual([true, '']);
  await expect(embedded.locator('#log')).toHaveText('ready #0\n');
  // The player's episode is the app's evaluation, bit for bit.
  await expect
    .poll(() => embedded.locator('evogait-player').evaluate((el) => (el as HTMLElement & { lastEpisode?: { fitness: number } }).lastEpisode?.fitness), { timeout: 30_000 })
    .toBe(fitness);
  expect(errors).toEqual([]);
});

test('a view page connected to evolve --serve receives the generations of a headless run', async ({ page }) => {
  test.setTimeout(120_000);
  const out = test.info().outputPath('run.json');
  const generations = 3;
  // The view first: it waits for the run and connects as soon as the command serves it.
  await page.goto(`./view.html?serve=ws://127.0.0.1:${SERVE_PORT}`);
  await expect(page.locator('body')).toHaveAttribute('data-source', 'serve');
  await expect(page.locator('body')).toHaveAttribute('data-connected', 'false');
  const cli = spawn(
    process.execPath,
    ['--import', 'tsx', 'src/cli/main.ts', 'evolve', '--serve', String(SERVE_PORT), '--population', '6', '--seconds', '1', '--generations', String(generations), '--workers', '1', '--seed', '5', '--out', out, '--quiet'],
    { stdio: ['ignore', 'pipe', 'pipe'] },
  );
  let output = '';
  cli.stdout.on('data', (d: Buffer) => (output += d));
  cli.stderr.on('data', (d: Buffer) => (output += d));
  try {
    await expect(page.locator('body')).toHaveAttribute('data-connected', 'true', { timeout: 30_000 });
    await expect(page.locator('#status')).toHaveAttribute('data-generation', String(generations), { timeout: 90_000 });
    await expect(page.locator('#status')).toContainText(`The run ended after generation ${generations}`);
    await expect.poll(() => output).toContain('still serving it');
    const run = JSON.parse(readFileSync(out, 'utf8')) as { best: { fitness: number; url: string }; history: unknown[] };
    expect(run.history).toHaveLength(generations + 1);
    expect(Number(await page.locator('body').getAttribute('data-best-fitness'))).toBe(run.best.fitness);
    // One message per generation, 0 … generations, live or from the backlog.
    expect(Number(await page.locator('body').getAttribute('data-messages'))).toBe(generations + 1);
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
    await expect(page.locator('#error')).toBeEmpty();

  } finally {
    cli.kill('SIGTERM');
  }
  test.info().annotations.push({ type: 'evolve --serve output', description: output.trim() });
});

test('a view of evolve --serve says so when the command stops without a word, and waits for the next run', async ({ page }) => {
  test.setTimeout(120_000);
  await page.goto(`./view.html?serve=ws://127.0.0.1:${SERVE_PORT}`);
  const cli = spawn(
    process.execPath,
    ['--import', 'tsx', 'src/cli/main.ts', 'evolve', '--serve', String(SERVE_PORT), '--population', '6', '--seconds', '1', '--generations', '400', '--workers', '1', '--seed', '6', '--out', test.info().outputPath('killed.json'), '--quiet'],
    { stdio: ['ignore', 'ignore', 'ignore'] },
  );
  try {
    await expect.poll(async () => Number(await page.locator('#status').getAttribute('data-generation')), { timeout: 90_000 }).toBeGreaterThanOrEqual(1);
  } finally {
    cli.kill('SIGKILL'); // no end message
  }
  await expect(page.locator('body')).toHaveAttribute('data-connected', 'false', { timeout: 30_000 });
  await expect(page.locator('#status')).toContainText(/^Generation \d+, the last one seen\. Waiting for a run at ws:\/\/127\.0\.0\.1:\d+/);
});

test('Enter VR shows only where WebXR offers immersive VR', async ({ page, context }) => {
  await openApp(page);
  await expect(page.locator('body')).toHaveAttribute('data-vr', 'unsupported'); // the support check is asynchronous
  await expect(page.locator('#VRButton')).toHaveCount(0);

  // A browser with a headset: WebXR says immersive VR is supported (no session is started).
  const vr = await context.newPage();
  await vr.addInitScript(() => {
    const xr = new EventTarget() as EventTarget & { isSessionSupported(mode: string): Promise<boolean> };
    xr.isSessionSupported = async (mode: string) => mode === 'immersive-vr';
    Object.defineProperty(navigator, 'xr', { value: xr, configurable: true });
  });
  await openApp(vr);
  await expect(vr.locator('body')).toHaveAttribute('data-vr', 'supported');
  await expect(vr.locator('#VRButton')).toHaveText('ENTER VR');
});
