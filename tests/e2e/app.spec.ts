/**
 * The page against the built app: it draws each character, switches between them, keeps the
 * console free of errors, and shows load failures as text.
 */
import { expect, test, type Page } from '@playwright/test';

/** Collects console errors and uncaught exceptions from the moment it is called. */
function collectErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`console: ${msg.text()}`);
  });
  page.on('pageerror', (err) => errors.push(`pageerror: ${err.message}`));
  return errors;
}

interface CanvasStats {
  /** Distinct RGB colours in the canvas's screenshot. */
  colours: number;
  /** Share of pixels with a warm (character-coloured) hue: the floor and sky are grey-blue. */
  warmShare: number;
}

/** Screenshots the canvas as composited and decodes the PNG in the page (no Node image library). */
async function canvasStats(page: Page): Promise<CanvasStats> {
  const png = await page.locator('#view').screenshot();
  return page.evaluate(async (base64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${base64}`;
    await img.decode();
    const ctx = new OffscreenCanvas(img.width, img.height).getContext('2d')!;
    ctx.drawImage(img, 0, 0);
    const px = ctx.getImageData(0, 0, img.width, img.height).data;
    const colours = new Set<number>();
    let warm = 0;
    for (let i = 0; i < px.length; i += 4) {
      colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      if (px[i] - px[i + 2] > 50) warm++;
    }
    return { colours: colours.size, warmShare: warm / (px.length / 4) };
  }, png.toString('base64'));
}

async function openPage(page: Page): Promise<void> {
  await page.goto('./');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
}

test('loads, draws the first character and reports the time to the first frame', async ({ page }) => {
  const errors = collectErrors(page);
  await openPage(page);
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

test('switches between every character in the menu', async ({ page }) => {
  const errors = collectErrors(page);
  await openPage(page);
  const ids = await page.locator('#character option').evaluateAll((opts) => opts.map((o) => (o as HTMLOptionElement).value));
  expect(ids).toEqual(['monoped', 'biped', 'quadruped']);

  for (const id of [...ids.slice(1), ids[0]]) {
    await page.selectOption('#character', id);
    await expect(page.locator('body')).toHaveAttribute('data-character', id);
    const stats = await canvasStats(page);
    expect(stats.colours, id).toBeGreaterThan(20);
    expect(stats.warmShare, id).toBeGreaterThan(0.002);
  }
  await expect(page.locator('#error')).toBeEmpty();
  expect(errors).toEqual([]);
});

test('shows why a model failed to load, and recovers on the next pick', async ({ page }) => {
  await page.route('**/models/biped.xml', (route) =>
    route.fulfill({ status: 200, contentType: 'application/xml', body: '<mujoco><worldbody><geom type="nonsense"/>' }),
  );
  await page.route('**/models/quadruped.xml', (route) => route.fulfill({ status: 404, body: 'not here' }));
  await openPage(page);
  const error = page.getByRole('alert');

  await page.selectOption('#character', 'biped');
  await expect(error).toContainText("Model 'biped' failed to compile");
  await expect(page.locator('body')).not.toHaveAttribute('data-character', /./);

  await page.selectOption('#character', 'quadruped');
  await expect(error).toContainText('Could not fetch the quadruped model');
  await expect(error).toContainText('HTTP 404');

  await page.selectOption('#character', 'monoped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');
  await expect(page.locator('#error')).toBeEmpty(); // an empty alert is hidden, so not found by role
});

test('shows an error when the MuJoCo WebAssembly cannot be loaded', async ({ page }) => {
  await page.route('**/*.wasm', (route) => route.fulfill({ status: 404, body: 'not here' }));
  await page.goto('./');
  await expect(page.getByRole('alert')).toContainText('Could not load MuJoCo');
  await expect(page.locator('body')).not.toHaveAttribute('data-ready', 'true');
});
