/**
 * The page against the built app: it draws each character, keeps the console free of errors,
 * and shows load failures as text.
 */
import { expect, test } from './test.ts';
import { canvasStats, collectErrors, MUJOCO_LOAD_MS, openApp, pickSetting, withoutWebGL } from './helpers.ts';

// Software rendering is slow, screenshots of its canvas more so: fewer pixels, quicker tests.
test.use({ viewport: { width: 800, height: 500 } });

test('loads, draws the monoped and reports the time to the first frame', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  await expect(page.locator('#error')).toBeEmpty();
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');

  const stats = await canvasStats(page);
  expect(stats.colours).toBeGreaterThan(20);
  expect(stats.warmShare).toBeGreaterThan(0.002);

  const firstFrameMs = await page.evaluate(() => performance.getEntriesByName('evogait:first-frame')[0]?.startTime);
  expect(firstFrameMs).toBeGreaterThan(0);
  test.info().annotations.push({ type: 'first frame', description: `${Math.round(firstFrameMs!)} ms after navigation` });
  expect(errors).toEqual([]);
});

test('switches between every character in the panel', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  const labels = await page.locator('[data-setting="character"] option').allTextContents();
  expect(labels).toEqual(['Monoped', 'Biped', 'Quadruped']);

  for (const [label, id] of [['Biped', 'biped'], ['Quadruped', 'quadruped']]) {
    await pickSetting(page, 'character', label);
    await expect(page.locator('body')).toHaveAttribute('data-character', id);
    const stats = await canvasStats(page);
    expect(stats.colours, id).toBeGreaterThan(20);
    expect(stats.warmShare, id).toBeGreaterThan(0.002);
  }
  await pickSetting(page, 'character', 'Monoped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');
  await expect(page.locator('#error')).toBeEmpty();
  expect(errors).toEqual([]);
});

test('shows why a model failed to load, and recovers on the next pick', async ({ page }) => {
  await page.route('**/models/biped.xml', (route) =>
    route.fulfill({ status: 200, contentType: 'application/xml', body: '<mujoco><worldbody><geom type="nonsense"/>' }),
  );
  await page.route('**/models/quadruped.xml', (route) => route.fulfill({ status: 404, body: 'not here' }));
  await openApp(page);
  const error = page.getByRole('alert');

  await pickSetting(page, 'character', 'Biped');
  await expect(error).toContainText("Model 'biped' failed to compile");

  await pickSetting(page, 'character', 'Quadruped');
  await expect(error).toContainText('Could not fetch the quadruped model');
  await expect(error).toContainText('HTTP 404');

  await pickSetting(page, 'character', 'Monoped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');
  await expect(page.locator('#error')).toBeEmpty(); // an empty alert is hidden, so not found by role
});

test('a browser without WebGL is told why nothing is drawn, and what to do', async ({ page }) => {
  await withoutWebGL(page);
  await page.goto('./');
  await expect(page.getByRole('alert')).toContainText('This browser cannot draw the 3-D view: WebGL is turned off or unavailable here', { timeout: MUJOCO_LOAD_MS });
  await expect(page.getByRole('alert')).toContainText("Turn on hardware acceleration in the browser's settings, or try another browser.");
  await expect(page.locator('#status')).toHaveText('evogait cannot start in this browser: the reason is in the message box.');
});

test('shows an error when the MuJoCo WebAssembly cannot be loaded', async ({ page }) => {
  await page.route('**/*.wasm', (route) => route.fulfill({ status: 404, body: 'not here' }));
  await page.goto('./');
  await expect(page.getByRole('alert')).toContainText('Could not load MuJoCo');
  await expect(page.locator('#status')).toHaveText('evogait cannot start in this browser: the reason is in the message box.');
  await expect(page.locator('body')).not.toHaveAttribute('data-ready', 'true');
});

test('on a phone the character is framed in the view below the HUD, not behind it', async ({ page }) => {
  await page.setViewportSize({ width: 390, height: 844 });
  await openApp(page); // the shipped monoped, replayed
  await page.getByRole('button', { name: 'Pause replay' }).click();
  const hudBottom = await page.locator('#hud').evaluate((el) => el.getBoundingClientRect().bottom);
  expect(hudBottom, 'the HUD spans the top').toBeGreaterThan(200);
  // Warm (character-coloured) pixels above and below the HUD's foot, the HUD made see-through (its size kept).
  await page.locator('#left').evaluate((el) => (el.style.visibility = 'hidden'));
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  const { warmAbove: above, warmBelow: below } = await canvasStats(page, hudBottom);
  expect(below, 'the character is drawn in sight').toBeGreaterThan(500);
  expect(above / (above + below), 'and not behind the HUD').toBeLessThan(0.05);
});

test('the settings panel closes as the window becomes narrow, so it does not cover the HUD’s buttons', async ({ page }) => {
  await openApp(page);
  const panel = page.locator('.lil-gui.lil-root');
  await expect(panel).not.toHaveClass(/lil-closed/);
  await page.setViewportSize({ width: 390, height: 844 });
  await expect(panel).toHaveClass(/lil-closed/);
  await expect(page.getByRole('button', { name: 'Start', exact: true })).toBeVisible();
  await page.getByRole('button', { name: 'Start', exact: true }).click({ trial: true }); // nothing over it
});
