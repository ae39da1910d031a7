/** What the browser tests share: error collection, canvas statistics, and handles on the page's controls. */
import { expect, type Locator, type Page } from '@playwright/test';

/** Collects console errors and uncaught exceptions from the moment it is called. */
export function collectErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`console: ${msg.text()}`);
  });
  page.on('pageerror', (err) => errors.push(`pageerror: ${err.message}`));
  return errors;
}

export interface CanvasStats {
  /** Distinct RGB colours in the canvas's screenshot. */
  colours: number;
  /** Share of pixels with a warm (character-coloured) hue: the floor and sky are grey-blue. */
  warmShare: number;
  /** Warm pixels above and below `splitY` (CSS pixels from the top), where it was given. */
  warmAbove: number;
  warmBelow: number;
}

/** Screenshots the canvas as composited and decodes the PNG in the page (no Node image library). */
export async function canvasStats(page: Page, splitY = Infinity): Promise<CanvasStats> {
  const view = page.locator('#view');
  const cssHeight = await view.evaluate((el) => el.getBoundingClientRect().height);
  const png = await view.screenshot();
  return page.evaluate(async ({ base64, splitY, cssHeight }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${base64}`;
    await img.decode();
    const ctx = new OffscreenCanvas(img.width, img.height).getContext('2d')!;
    ctx.drawImage(img, 0, 0);
    const px = ctx.getImageData(0, 0, img.width, img.height).data;
    const colours = new Set<number>();
    let warm = 0;
    let warmAbove = 0;
    const splitRow = (splitY * img.height) / cssHeight;
    for (let i = 0; i < px.length; i += 4) {
      colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      if (px[i] - px[i + 2] > 50) {
        warm++;
        if (Math.floor(i / 4 / img.width) < splitRow) warmAbove++;
      }
    }
    return { colours: colours.size, warmShare: warm / (px.length / 4), warmAbove, warmBelow: warm - warmAbove };
  }, { base64: png.toString('base64'), splitY, cssHeight });
}

/** How long a fresh page may take to compile MuJoCo's 9 MB of WebAssembly: 3–10 s on 2 cores that also draw in software, more when loaded. */
export const MUJOCO_LOAD_MS = 60_000;

/** Opens the app (a path relative to the base URL) and waits for its first frame. */
export async function openApp(page: Page, path = './'): Promise<void> {
  await page.goto(path);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: MUJOCO_LOAD_MS });
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'idle');
}

/** Types `value` into the number box of setting `name` and commits it, as a person would. */
export async function typeSetting(page: Page, name: string, value: string): Promise<void> {
  const input = page.locator(`[data-setting="${name}"] input`).last();
  await input.fill(value);
  await input.press('Enter');
  await input.blur();
}

/** Picks the option labelled `label` in the dropdown of setting `name`. */
export async function pickSetting(page: Page, name: string, label: string): Promise<void> {
  await page.locator(`[data-setting="${name}"] select`).selectOption({ label });
}

export async function generation(page: Page): Promise<number> {
  return Number(await page.locator('#status').getAttribute('data-generation'));
}

/** Waits until the counter shows at least generation `g`. */
export async function waitForGeneration(page: Page, g: number, timeout = 60_000): Promise<void> {
  await expect.poll(() => generation(page), { timeout }).toBeGreaterThanOrEqual(g);
}

/** Makes the page's canvases refuse every WebGL context, as a browser with WebGL turned off does. */
export async function withoutWebGL(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const getContext = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, type: string, ...rest: unknown[]) {
      return /webgl/i.test(type) ? null : (getContext as (...a: unknown[]) => unknown).call(this, type, ...rest);
    } as typeof getContext;
  });
}

/** Presses shift + ← on the focused `scene` until its camera has turned (the viewer's `data-azimuth`, in rad). */
export async function expectKeyboardOrbit(page: Page, scene: Locator, presses = 10): Promise<void> {
  await expect(scene).toHaveAttribute('data-azimuth', /\d/);
  const before = Number(await scene.getAttribute('data-azimuth'));
  for (let i = 0; i < presses; i++) await page.keyboard.press('Shift+ArrowLeft');
  await expect.poll(async () => Math.abs(Number(await scene.getAttribute('data-azimuth')) - before), { message: 'the camera orbits' }).toBeGreaterThan(0.05);
}
