/**
 * The animator's toolkit in the page: the replayed episode downloaded as glTF (valid, per the
 * Khronos validator) and BVH (the same file, byte for byte, as the CLI writes under Node), a
 * WebM video of the chosen size, and ctrl+drag pushes that make the replay diverge from the
 * genome's evaluation until "Replay from start" restores it.
 *
 * The genome is all zeros with no CPG: the monoped holds its initial pose and stands, so any
 * difference at the episode's end comes from the push.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from '@playwright/test';
import { expect, test } from './test.ts';
import validator from 'gltf-validator';
import { exportMotion } from '../../src/cli/export.ts';
import { replay } from '../../src/cli/replay.ts';
import { DEFAULT_MOTION_FPS } from '../../src/export/motion.ts';
import { getCharacter, modelFingerprintOf } from '../../src/characters/registry.ts';
import { encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { geneLayout } from '../../src/core/network.ts';
import { DEFAULT_SETTINGS, cloneSettings } from '../../src/core/settings.ts';
import { characterShape } from '../../src/sim/sensors.ts';
import { collectErrors, openApp } from './helpers.ts';

test.use({ viewport: { width: 800, height: 500 } });

function standing(seconds: number) {
  const settings = cloneSettings(DEFAULT_SETTINGS);
  settings.character = 'monoped';
  settings.controller.neurons = 0;
  settings.episode.seconds = seconds;
  const genome = new Float32Array(geneLayout(characterShape(getCharacter('monoped'), 0)).size);
  return { settings, genome, link: `./#${encodeGenomeFragment(settings, genome, modelFingerprintOf(settings.character))}` };
}

async function download(page: Page, click: () => Promise<void>): Promise<{ name: string; bytes: Buffer }> {
  const [file] = await Promise.all([page.waitForEvent('download'), click()]);
  const path = await file.path();
  return { name: file.suggestedFilename(), bytes: readFileSync(path) };
}

test('before anything is replayed the exports are off and say why; a gait picked turns them on', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, './?character=monoped'); // settings in the address: no gait plays by itself
  await page.locator('#export summary').click();
  await expect(page.locator('#export-nothing')).toBeVisible();
  for (const name of ['glTF (.glb)', 'BVH (.bvh)', 'Record WebM']) await expect(page.getByRole('button', { name })).toBeDisabled();
  await page.locator('#demo').selectOption({ index: 1 });
  await expect(page.locator('#export-nothing')).toBeHidden();
  for (const name of ['glTF (.glb)', 'BVH (.bvh)', 'Record WebM']) await expect(page.getByRole('button', { name })).toBeEnabled();
  await expect(page.locator('#error')).toBeEmpty();
  expect(errors).toEqual([]);
});

test('downloads the replayed motion as glTF and BVH, the same files the CLI writes', async ({ page }) => {
  const errors = collectErrors(page);
  const { settings, genome, link } = standing(2);
  await openApp(page, link);
  await expect(page.locator('#terms')).toHaveAttribute('data-best-fitness', /\d/);
  await page.locator('#export summary').click();

  const glb = await download(page, () => page.getByRole('button', { name: 'glTF (.glb)' }).click());
  expect(glb.name).toBe('evogait-monoped-forward.glb');
  expect(glb.bytes.subarray(0, 4).toString('latin1')).toBe('glTF');
  const report = await validator.validateBytes(new Uint8Array(glb.bytes));
  expect(report.issues.numErrors, JSON.stringify(report.issues.messages.slice(0, 5))).toBe(0);
  expect(report.info.animationCount).toBe(1);
  await expect(page.locator('#export-status')).toContainText('101 frames at 50 fps'); // 2 s at 100 steps/s, 2 steps a frame

  const bvh = await download(page, () => page.getByRole('button', { name: 'BVH (.bvh)' }).click());
  expect(bvh.name).toBe('evogait-monoped-forward.bvh');
  const dir = mkdtempSync(join(tmpdir(), 'evogait-e2e-export-'));
  const { motion } = await replay(settings, genome, { motionFps: DEFAULT_MOTION_FPS });
  await exportMotion(motion!, 'bvh', join(dir, 'node.bvh'));
  await exportMotion(motion!, 'glb', join(dir, 'node.glb'));
  // The browser's MuJoCo replays the episode bit for bit, so the files are the same.
  expect(bvh.bytes.toString('utf8')).toBe(readFileSync(join(dir, 'node.bvh'), 'utf8'));
  expect(glb.bytes.equals(readFileSync(join(dir, 'node.glb')))).toBe(true);
  await expect(page.locator('#error')).toBeEmpty();
  expect(errors).toEqual([]);
});

test('records a WebM video of the chosen length and size, with the HUD', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, standing(3).link);
  await page.locator('#export summary').click();
  // An emptied length box is refused, and says so; the recording that follows clears that.
  await page.locator('#video-seconds').fill('');
  await page.getByRole('button', { name: 'Record WebM' }).click();
  await expect(page.getByRole('alert')).toHaveText('No video recorded: the video length must be a number of seconds, more than 0 and at most 120; the box holds "".');
  await page.locator('#video-seconds').fill('1');
  await page.locator('#video-size').selectOption('640x360');
  await expect(page.locator('#video-hud')).toBeChecked();
  const video = await download(page, () => page.getByRole('button', { name: 'Record WebM' }).click());
  expect(video.name).toBe('evogait-monoped-640x360.webm');
  expect(video.bytes.length).toBeGreaterThan(1000);
  expect(video.bytes.subarray(0, 4).toString('hex')).toBe('1a45dfa3'); // the EBML header of Matroska/WebM
  await expect(page.locator('#export-status')).toHaveAttribute('data-state', 'done');
  await expect(page.locator('#error')).toBeEmpty();

  // The size the file declares for its frames (the page's Content-Security-Policy keeps blob: videos from playing there).
  expect(webmFrameSize(video.bytes)).toEqual({ width: 640, height: 360 });
  // The view draws at the window's size again.
  await expect.poll(() => page.locator('#view').evaluate((c: HTMLCanvasElement) => c.width)).toBe(800);
  expect(errors).toEqual([]);
});

/**
 * PixelWidth and PixelHeight of the first video track, found by walking the EBML tree:
 * Segment › Tracks › TrackEntry › Video. A live recording's Segment has an unknown size, so
 * the walk goes on into it until the Tracks appear (they come before the first Cluster).
 */
function webmFrameSize(bytes: Buffer): { width: number; height: number } | undefined {
  const vint = (at: number, keepMarker: boolean) => {
    const first = bytes[at];
    let length = 1;
    while (length <= 8 && !(first & (0x80 >> (length - 1)))) length++;
    let value = keepMarker ? first : first & (0xff >> length);
    for (let i = 1; i < length; i++) value = value * 256 + bytes[at + i];
    const unknown = !keepMarker && value === 2 ** (7 * length) - 1;
    return { value, length, unknown };
  };
  const CONTAINERS = new Set([0x18538067, 0x1654ae6b, 0xae, 0xe0]); // Segment, Tracks, TrackEntry, Video
  const size: { width?: number; height?: number } = {};
  const walk = (start: number, end: number): void => {
    for (let at = start; at < end && at < bytes.length; ) {
      const id = vint(at, true);
      const len = vint(at + id.length, false);
      const body = at + id.length + len.length;
      const stop = len.unknown ? bytes.length : body + len.value;
      if (CONTAINERS.has(id.value)) walk(body, stop);
      else if (id.value === 0xb0 || id.value === 0xba) {
        let v = 0;
        for (let i = 0; i < len.value; i++) v = v * 256 + bytes[body + i];
        size[id.value === 0xb0 ? 'width' : 'height'] ??= v;
      }
      if (size.width !== undefined && size.height !== undefined) return;
      at = stop;
    }
  };
  const header = vint(4, false);
  walk(4 + header.length + header.value, bytes.length);
  return size.width !== undefined && size.height !== undefined ? { width: size.width, height: size.height } : undefined;
}

/**
 * Ctrl+drags from the middle of the view (trying a few points on the character) by `dx`
 * pixels, checks the HUD marks the episode perturbed while it holds, and lets go.
 */
async function push(page: Page, dx: number, holdMs: number): Promise<void> {
  const box = (await page.locator('#view').boundingBox())!;
  const x = box.x + box.width / 2;
  await page.keyboard.down('Control');
  let grabbed = false;
  for (const dy of [0, 30, -30, 60, -60, 90]) {
    const y = box.y + box.height / 2 + dy;
    await page.mouse.move(x, y);
    await page.mouse.down();
    if (await page.locator('#view[data-pushing]').count()) {
      await page.mouse.move(x + dx, y - dx / 4, { steps: 4 });
      await expect(page.locator('#view')).toHaveAttribute('data-perturbed', 'true');
      await expect(page.locator('#perturbed')).toBeVisible();
      await page.waitForTimeout(holdMs);
      grabbed = true;
    }
    await page.mouse.up();
    if (grabbed) break;
  }
  await page.keyboard.up('Control');
  expect(grabbed, 'a ctrl+click near the middle of the view grabs the character').toBe(true);
  await expect(page.locator('#view')).not.toHaveAttribute('data-pushing');
}

test('a ctrl+drag pushes the character off its replay; "Replay from start" restores it', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, standing(3).link);
  const terms = page.locator('#terms');
  const best = JSON.parse((await terms.getAttribute('data-best-terms'))!) as { finalError: number; fell: boolean };
  expect(best.fell).toBe(false);

  await push(page, 160, 300);
  // The pushed episode ends elsewhere than its evaluation, and says why.
  const check = page.locator('#check');
  await expect(check).toHaveAttribute('data-perturbed', 'true', { timeout: 30_000 });
  await expect(check).toHaveAttribute('data-matches', 'false');
  await expect(check).toContainText('perturbed by a push');
  const pushed = JSON.parse((await terms.getAttribute('data-replay-terms'))!) as { finalError: number };
  expect(Math.abs(pushed.finalError - best.finalError)).toBeGreaterThan(0.01);

  // Nudged in the next episode, then restarted: the episode is the evaluation again, bit for bit.
  // The 3 s episode can end, and clear the mark itself, before the push returns on a loaded
  // machine: push again in the new episode until the mark outlives the push.
  const view = page.locator('#view');
  await expect(view).toHaveAttribute('data-perturbed', 'false', { timeout: 10_000 });
  let marked = false;
  for (let attempt = 0; attempt < 3 && !marked; attempt++) {
    await push(page, 20, 0);
    marked = (await view.getAttribute('data-perturbed')) === 'true';
  }
  expect(marked, 'a push whose mark outlives it, so that the restart is what clears it').toBe(true);
  await page.getByRole('button', { name: 'Replay from start' }).click();
  await expect(view).toHaveAttribute('data-perturbed', 'false');
  await expect(page.locator('#perturbed')).toBeHidden();
  await expect(check).toHaveAttribute('data-perturbed', 'false', { timeout: 30_000 });
  await expect(check).toHaveAttribute('data-matches', 'true');
  await expect(terms).toHaveAttribute('data-replay-terms', (await terms.getAttribute('data-best-terms'))!);
  expect(errors).toEqual([]);
});
