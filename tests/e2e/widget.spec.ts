/**
 * `<evogait-player>` in a plain page on another origin (tests/e2e/embed/, a second local port)
 * under a strict Content-Security-Policy (no 'unsafe-eval', no inline script or style): two
 * players render and play on one MuJoCo module, bad attributes show why inside the element
 * and dispatch `error`, markup in attributes stays text, and the network view follows the replay.
 */
import type { Locator, Page } from '@playwright/test';
import { expect, test } from './test.ts';
import { getCharacter, modelFingerprintOf } from '../../src/characters/registry.ts';
import { encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import { DEFAULT_SETTINGS, cloneSettings } from '../../src/core/settings.ts';
import { characterShape } from '../../src/sim/sensors.ts';
import { EMBED_FALLBACK } from '../../src/ui/embed.ts';
import { collectErrors, withoutWebGL, expectKeyboardOrbit } from './helpers.ts';

const APP_PORT = Number(process.env.E2E_PORT ?? 4173);
const EMBED = `http://localhost:${APP_PORT + 1}/`;

type Attrs = Record<string, string | true>;

/** A center-crossing (oscillating) genome for `character`, as a share link's fragment. */
function fragment(character: string, seed: number, model = modelFingerprintOf(character)): string {
  const settings = cloneSettings(DEFAULT_SETTINGS);
  settings.character = character;
  const shape = characterShape(getCharacter(character), settings.controller.neurons);
  const genome = centerCrossingGenome(shape, createRng(seed).fork('init'), { targetPeriod: settings.controller.cpgPeriod });
  return encodeGenomeFragment(settings, genome, model);
}

async function openEmbed(page: Page, players: Attrs[]): Promise<void> {
  await page.goto(`${EMBED}?players=${encodeURIComponent(JSON.stringify(players))}`);
}

const player = (page: Page, i: number): Locator => page.locator('evogait-player').nth(i);
const shadowText = (p: Locator) => p.evaluate((el) => el.shadowRoot!.querySelector('.message')!.textContent);
const currentTime = (p: Locator) => p.evaluate((el) => (el as HTMLElement & { currentTime: number }).currentTime);

interface SceneStats {
  /** Distinct RGB colours in the player's scene. */
  colours: number;
  /** Share of warm (character-coloured) pixels: the floor and sky are grey-blue. */
  warm: number;
  /** The scene's pixels, to tell frames apart. */
  pixels: string;
}

/** One screenshot of the page (slow under software WebGL: one for all players), cut into each player's scene. */
async function sceneStats(decoder: Page, page: Page, count: number): Promise<SceneStats[]> {
  const boxes = [];
  for (let i = 0; i < count; i++) boxes.push((await player(page, i).locator('canvas.scene').boundingBox())!);
  const png = (await page.screenshot()).toString('base64');
  return decoder.evaluate(
    async ({ base64, boxes }) => {
      const img = new Image();
      img.src = `data:image/png;base64,${base64}`;
      await img.decode();
      const ctx = new OffscreenCanvas(img.width, img.height).getContext('2d')!;
      ctx.drawImage(img, 0, 0);
      return boxes.map((b) => {
        const px = ctx.getImageData(Math.round(b.x), Math.round(b.y), Math.round(b.width), Math.round(b.height)).data;
        const colours = new Set<number>();
        let warm = 0;
        let hash = 0;
        for (let i = 0; i < px.length; i += 4) {
          const rgb = (px[i] << 16) | (px[i + 1] << 8) | px[i + 2];
          colours.add(rgb);
          hash = (Math.imul(hash, 31) + rgb) | 0;
          if (px[i] - px[i + 2] > 50) warm++;
        }
        return { colours: colours.size, warm: warm / (px.length / 4), pixels: `${px.length}:${hash}` };
      });
    },
    { base64: png, boxes },
  );
}

test.describe('the embeddable player', () => {
  test('two players on a plain page of another origin render and play on one MuJoCo module, under a strict CSP', async ({ page }) => {
    const errors = collectErrors(page);
    const wasm: string[] = [];
    page.on('request', (r) => {
      if (r.url().endsWith('.wasm')) wasm.push(r.url());
    });
    const started = Date.now();
    await openEmbed(page, [
      { genome: fragment('monoped', 1), autoplay: true, controls: 'minimal' },
      { genome: fragment('biped', 2), autoplay: true, controls: 'minimal', camera: 'fixed' },
    ]);
    for (const i of [0, 1]) await expect(player(page, i)).toHaveAttribute('data-state', 'ready');
    test.info().annotations.push({ type: 'both players ready', description: `${Date.now() - started} ms after navigation` });
    await expect(page.locator('#log')).toContainText('ready #0');
    await expect(page.locator('#log')).toContainText('ready #1');
    expect(wasm, 'one MuJoCo module for both players').toHaveLength(1);
    expect(new URL(wasm[0]).port).toBe(String(APP_PORT));
    expect(await page.evaluate(() => crossOriginIsolated), 'no COOP/COEP headers needed').toBe(false);

    // Both play: simulated time advances, and what they draw changes.
    const t0 = [await currentTime(player(page, 0)), await currentTime(player(page, 1))];
    // Screenshots are decoded in a blank page: the embed page's CSP refuses data: images, as it should.
    const decoder = await page.context().newPage();
    const before = await sceneStats(decoder, page, 2);
    // (An episode that ends early restarts, so the time is only ever said to change.)
    await expect.poll(() => currentTime(player(page, 0))).not.toBe(t0[0]);
    await expect.poll(() => currentTime(player(page, 1))).not.toBe(t0[1]);
    const after = await sceneStats(decoder, page, 2);
    for (const i of [0, 1]) {
      expect(before[i].colours, `player ${i} draws a scene`).toBeGreaterThan(20);
      expect(before[i].warm, `player ${i} draws its character`).toBeGreaterThan(0.002);
      expect(after[i].pixels, `player ${i} moves`).not.toBe(before[i].pixels);
    }

    // pause() holds the pose, play() goes on, reset() starts the episode again.
    const first = player(page, 0);
    await first.evaluate((el) => (el as HTMLElement & { pause(): void }).pause());
    const held = await currentTime(first);
    await page.waitForTimeout(400);
    expect(await currentTime(first)).toBe(held);
    await expect(first.locator('button.play')).toHaveText('Play');
    await first.locator('button.play').click();
    await expect(first.locator('button.play')).toHaveText('Pause');
    await expect.poll(() => currentTime(first)).not.toBe(held);
    await first.locator('button.play').click();
    await first.locator('button.reset').click();
    expect(await currentTime(first)).toBe(0);
    await first.evaluate((el) => (el as HTMLElement & { play(): void }).play());
    await expect.poll(() => currentTime(first)).toBeGreaterThan(0);
    await expect(page.locator('#log')).not.toContainText('csp:');
    await expect(page.locator('#log')).not.toContainText('error');
    expect(errors).toEqual([]);
  });

  test('a bad genome attribute shows why inside the element and dispatches error; a good one then plays', async ({ page }) => {
    const good = fragment('monoped', 3);
    const tampered = good.slice(0, 30) + (good[30] === 'A' ? 'B' : 'A') + good.slice(31);
    await openEmbed(page, [{ genome: tampered, autoplay: true }, { genome: good, character: 'biped' }, { controls: 'sideways', character: 'monoped' }]);
    await expect(player(page, 0)).toHaveAttribute('data-state', 'error');
    expect(await shadowText(player(page, 0))).toMatch(/^genome: .*checksum does not match/);
    await expect(page.locator('#log')).toContainText('error #0: genome:');
    await expect(player(page, 1)).toHaveAttribute('data-state', 'error');
    expect(await shadowText(player(page, 1))).toBe('the genome is for the monoped, but character says biped');
    await expect(player(page, 2)).toHaveAttribute('data-state', 'error');
    expect(await shadowText(player(page, 2))).toBe('controls must be none, minimal, full; got "sideways"');
    expect(await player(page, 0).evaluate((el) => el.shadowRoot!.querySelector('[role="alert"]') !== null)).toBe(true);

    // The element recovers when its attribute is fixed; nothing else on the page was lost.
    await player(page, 0).evaluate((el, g) => el.setAttribute('genome', g), good);
    await expect(player(page, 0)).toHaveAttribute('data-state', 'ready');
    await expect.poll(() => currentTime(player(page, 0))).toBeGreaterThan(0.2);
    await expect(page.locator('#log')).toContainText('ready #0');

    // A link made on another version of the model plays, with a note along the scene's foot.
    await player(page, 0).evaluate((el, g) => el.setAttribute('genome', g), fragment('monoped', 3, '0badf00d'));
    await expect.poll(() => shadowText(player(page, 0)), { timeout: 30_000 }).toContain('it was evolved on another version of the monoped model (fingerprint 0badf00d');
    await expect(player(page, 0)).toHaveAttribute('data-state', 'ready');
    expect(await player(page, 0).evaluate((el) => el.shadowRoot!.querySelector('.message')!.className)).toBe('message note');
  });

  test('markup in attributes never runs and is shown as text', async ({ page }) => {
    const dialogs: string[] = [];
    page.on('dialog', (d) => {
      dialogs.push(d.message());
      void d.dismiss();
    });
    const payload = '<img src=x onerror="window.pwned=1;alert(1)">';
    const script = '"><script>window.pwned=2</script>';
    await openEmbed(page, [{ genome: payload }, { character: payload }, { genome: `genome=${script}` }, { camera: script, character: 'monoped' }]);
    for (const i of [0, 1, 2, 3]) await expect(player(page, i)).toHaveAttribute('data-state', 'error');
    expect(await shadowText(player(page, 1))).toBe(`character must be one of monoped, biped, quadruped; got ${JSON.stringify(payload.slice(0, 40) + '…')}`);
    expect(await shadowText(player(page, 3))).toContain('<script>');
    for (const i of [0, 1, 2, 3]) {
      const markup = await player(page, i).evaluate((el) => el.shadowRoot!.querySelectorAll('img, script, [onerror]').length);
      expect(markup, `player ${i} made no element from its attributes`).toBe(0);
    }
    expect(await page.evaluate(() => (window as { pwned?: number }).pwned)).toBeUndefined();
    expect(dialogs).toEqual([]);
    await expect(page.locator('#log')).not.toContainText('csp:');
  });

  test('with controls=full the network view follows the replay: activations, traces and live terms', async ({ page }) => {
    const errors = collectErrors(page);
    await openEmbed(page, [{ genome: fragment('monoped', 4), autoplay: true, controls: 'full' }]);
    const p = player(page, 0);
    await expect(p).toHaveAttribute('data-state', 'ready');
    const view = () =>
      p.evaluate((el) => {
        const v = el.shadowRoot!.querySelector('.network-view') as HTMLElement;
        return { frames: Number(v.dataset.frames ?? 0), neurons: v.dataset.neurons ?? '', terms: v.dataset.terms ?? '', text: v.querySelector('.live-terms')!.textContent ?? '' };
      });
    await expect.poll(async () => (await view()).neurons).not.toBe('');
    const a = await view();
    await expect.poll(async () => (await view()).neurons).not.toBe(a.neurons);
    // The replay restarts after each episode, when d is 0 again: wait for a moment inside one.
    const liveD = async () => (JSON.parse((await view()).terms || '{}') as { d?: number }).d ?? 0;
    await expect.poll(liveD).toBeGreaterThan(0);
    const b = await view();
    expect(b.frames).toBeGreaterThan(a.frames);
    expect(JSON.parse(b.neurons)).toHaveLength(3);
    const terms = JSON.parse(b.terms) as { d: number; e: number; p: number; steps: number };
    expect(Object.keys(terms)).toEqual(['d', 'e', 'p', 'steps']);
    expect(b.text).toMatch(/^d \d+\.\d\d s · e \d+\.\d · p \d+\.\d\d s · steps \d+ · t \d+\.\d\d s$/);
    // The letters say what they are to a reader who has not read the paper.
    expect(await p.evaluate((el) => (el.shadowRoot!.querySelector('.live-terms') as HTMLElement).title)).toMatch(/^The episode's fitness terms so far: d, the time near the moving target .*; e, .*; p, .*; steps, .*; t, the simulated time\.$/);
    expect(errors).toEqual([]);
  });
  test('play() and pause() before ready are kept; camera and controls apply without a reload; a removed player is idle', async ({ page }) => {
    const errors = collectErrors(page);
    await openEmbed(page, [{ genome: fragment('monoped', 5) }, { genome: fragment('monoped', 6), autoplay: true }]);
    const calledWhile = await page.evaluate(() => {
      const [a, b] = Array.from(document.querySelectorAll('evogait-player')) as (HTMLElement & { state: string; play(): void; pause(): void })[];
      a.play();
      b.pause();
      return [a.state, b.state];
    });
    expect(calledWhile, 'called while the players load').toEqual(['loading', 'loading']);
    for (const i of [0, 1]) await expect(player(page, i)).toHaveAttribute('data-state', 'ready');
    await expect.poll(() => currentTime(player(page, 0))).toBeGreaterThan(0);
    await page.waitForTimeout(500);
    expect(await currentTime(player(page, 1)), 'paused before it was ready, over autoplay').toBe(0);
    await expect(player(page, 1).locator('button.play')).toHaveText('Play');

    // camera and controls change the running player: the same scene, no second `ready`.
    const p = player(page, 0);
    await p.evaluate((el) => ((window as { scene?: Element }).scene = el.shadowRoot!.querySelector('canvas.scene')!));
    await p.evaluate((el) => {
      el.setAttribute('camera', 'fixed');
      el.setAttribute('controls', 'full');
    });
    await expect.poll(() => p.evaluate((el) => (el.shadowRoot!.querySelector('.network') as HTMLElement).hidden)).toBe(false);
    expect(await p.evaluate((el) => el.shadowRoot!.querySelector('canvas.scene') === (window as { scene?: Element }).scene)).toBe(true);
    expect(await p.getAttribute('data-events')).toBe('ready ');
    await expect(p.locator('button.play')).toHaveAttribute('aria-label', 'Pause the monoped');

    // Out of the document it is idle, its scene freed; back in, it loads again.
    expect(await p.evaluate((el) => {
      (window as { kept?: Element }).kept = el;
      el.remove();
      return [(el as HTMLElement & { state: string }).state, el.shadowRoot!.querySelector('canvas')];
    })).toEqual(['idle', null]);
    await page.evaluate(() => document.body.prepend((window as { kept?: Element }).kept!));
    await expect(player(page, 0)).toHaveAttribute('data-state', 'ready');

    // Made but never put in a document, it is idle too; play() called then is kept for when it is.
    type Made = HTMLElement & { state: string; play(): void };
    expect(await page.evaluate(() => {
      const made = document.createElement('evogait-player') as Made;
      made.play();
      (window as { made?: Made }).made = made;
      return made.state;
    })).toBe('idle');
    await page.evaluate((genome) => {
      const made = (window as { made?: Made }).made!;
      made.setAttribute('genome', genome);
      document.body.prepend(made);
    }, fragment('monoped', 7));
    await expect(player(page, 0)).toHaveAttribute('data-state', 'ready');
    await expect.poll(() => currentTime(player(page, 0))).toBeGreaterThan(0);
    expect(errors).toEqual([]);
  });

  test("the page's aria-label names a player's scene and buttons, so two of one character are told apart", async ({ page }) => {
    const errors = collectErrors(page);
    await openEmbed(page, [{ genome: fragment('monoped', 5), autoplay: true, 'aria-label': "Ada's hopper" }, { genome: fragment('monoped', 6), autoplay: true }]);
    for (const i of [0, 1]) await expect(player(page, i)).toHaveAttribute('data-state', 'ready');
    await expect(page.getByRole('button', { name: "Pause Ada's hopper" })).toBeVisible();
    await expect(page.getByRole('img', { name: "Ada's hopper" })).toBeVisible();
    await expect(player(page, 1).locator('button.play')).toHaveAttribute('aria-label', 'Pause the monoped');
    await expect(player(page, 1).locator('canvas.scene')).toHaveAttribute('aria-label', "the monoped's evolved gait");
    expect(errors).toEqual([]);
  });

  test('the scene takes the keyboard focus, and the arrow keys move its camera as in the app', async ({ page }) => {
    const errors = collectErrors(page);
    await openEmbed(page, [{ genome: fragment('monoped', 5), camera: 'fixed' }]);
    const p = player(page, 0);
    await expect(p).toHaveAttribute('data-state', 'ready');
    const scene = p.locator('canvas.scene');
    // Tab from the page's start reaches the scene first, before the player's buttons.
    await page.keyboard.press('Tab');
    await expect(scene).toBeFocused();
    await expect(page.getByRole('img', { name: "the monoped's evolved gait" })).toHaveAccessibleDescription(/arrow keys/);
    await expectKeyboardOrbit(page, scene, 4);
    expect(await currentTime(p), 'the episode stays paused').toBe(0);
    expect(errors).toEqual([]);
  });

  test("a page that cannot load the module shows the snippet's fallback text, not an empty box", async ({ page }) => {
    await page.route('**/evogait-player.js', (route) => route.fulfill({ status: 404, body: 'not here' }));
    await page.goto(`${EMBED}?paste=${encodeURIComponent(`<evogait-player genome="${fragment('monoped', 5)}" autoplay>${EMBED_FALLBACK}</evogait-player>`)}`);
    await expect(page.getByText(EMBED_FALLBACK)).toBeVisible();
    expect(await player(page, 0).evaluate((el) => [el.shadowRoot, (el as HTMLElement).innerText])).toEqual([null, EMBED_FALLBACK]);
  });

  test('a browser without WebGL gets a message that says so inside the element', async ({ page }) => {
    await withoutWebGL(page);
    await openEmbed(page, [{ genome: fragment('monoped', 5), autoplay: true }]);
    await expect(player(page, 0)).toHaveAttribute('data-state', 'error');
    expect(await shadowText(player(page, 0))).toMatch(/^This browser cannot draw the 3-D view: WebGL is turned off or unavailable here/);
  });

  test('autoplay yields to a system that asks for reduced motion; play() does not', async ({ page }) => {
    await page.emulateMedia({ reducedMotion: 'reduce' });
    await openEmbed(page, [{ genome: fragment('monoped', 8), autoplay: true }]);
    const p = player(page, 0);
    await expect(p).toHaveAttribute('data-state', 'ready');
    await page.waitForTimeout(500);
    expect(await currentTime(p)).toBe(0);
    await p.evaluate((el) => (el as HTMLElement & { play(): void }).play());
    await expect.poll(() => currentTime(p)).toBeGreaterThan(0);
  });

  test('a long page of players: each has a scene only while in view, its episode waits out of it, and all are ready', async ({ page }) => {
    const errors = collectErrors(page);
    const warnings: string[] = [];
    page.on('console', (m) => {
      if (/WebGL/.test(m.text())) warnings.push(m.text());
    });
    const players: Attrs[] = [{ genome: fragment('monoped', 7), autoplay: true }, ...Array.from({ length: 23 }, () => ({ character: 'monoped' }))];
    await openEmbed(page, players);
    for (let i = 0; i < players.length; i++) await expect(player(page, i)).toHaveAttribute('data-state', 'ready');
    const scenes = () => page.evaluate(() => Array.from(document.querySelectorAll('evogait-player'), (el) => el.shadowRoot!.querySelector('canvas.scene') !== null));
    const inView = await scenes();
    expect(inView[0]).toBe(true);
    expect(inView.at(-1)).toBe(false);
    expect(inView.filter(Boolean).length).toBeLessThan(17);
    await expect.poll(() => currentTime(player(page, 0))).toBeGreaterThan(0);

    await player(page, players.length - 1).scrollIntoViewIfNeeded();
    await expect.poll(async () => (await scenes()).at(-1)).toBe(true);
    expect((await scenes())[0]).toBe(false);
    const waited = await currentTime(player(page, 0));
    await page.waitForTimeout(500);
    expect(await currentTime(player(page, 0)), 'out of view, the episode waits').toBe(waited);

    await player(page, 0).scrollIntoViewIfNeeded();
    await expect.poll(async () => (await scenes())[0]).toBe(true);
    await expect.poll(() => currentTime(player(page, 0))).not.toBe(waited);
    expect(warnings).toEqual([]);
    await expect(page.locator('#log')).not.toContainText('error');
    expect(errors).toEqual([]);
  });

  test('more players in view than the browser has WebGL contexts: those whose context is taken say so', async ({ page }) => {
    await page.setViewportSize({ width: 2100, height: 1000 });
    await openEmbed(page, Array.from({ length: 18 }, () => ({ character: 'monoped' })));
    await expect.poll(() => page.locator('evogait-player[data-state="error"]').count(), { timeout: 60_000 }).toBeGreaterThan(0);
    const failed = page.locator('evogait-player[data-state="error"]').first();
    expect(await shadowText(failed)).toMatch(/^The browser took this player's WebGL context: the page shows more 3-D views at once than it allows/);
    await expect(page.locator('#log')).toContainText("error #0: The browser took this player's WebGL context");
  });
});
