/**
 * The page by keyboard: space presses the focused button (the shortcuts apply only where no
 * control has the focus), arrow keys move through a dropdown without loading each option, the
 * gallery takes the focus and gives it back, and the error message can be dismissed.
 */
import { expect, test } from './test.ts';
import { collectErrors, openApp, waitForGeneration, expectKeyboardOrbit } from './helpers.ts';

test.use({ viewport: { width: 800, height: 500 } });

test('space presses the focused button and backspace on it resets nothing; the shortcuts work off the controls', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, './?population=4&seconds=1');
  const status = page.locator('#status');
  await page.locator('#step').focus();
  await page.keyboard.press(' ');
  await expect(status).toHaveAttribute('data-generation', '0');
  await expect(status).toHaveAttribute('data-phase', 'paused'); // one step, not a start
  await page.keyboard.press('Backspace');
  await page.waitForTimeout(300);
  await expect(status).toHaveAttribute('data-generation', '0');

  await page.locator('#view').click(); // the view: no control has the focus
  await page.keyboard.press(' ');
  await expect(status).toHaveAttribute('data-phase', 'running');
  await page.keyboard.press(' ');
  await expect(status).not.toHaveAttribute('data-phase', 'running');
  expect(errors).toEqual([]);
});

test('arrow keys move through a dropdown without loading what they pass; Enter takes the option reached', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  const body = page.locator('body');
  await expect(body).toHaveAttribute('data-character', 'monoped');
  const demo = page.locator('#demo');
  await demo.focus();
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await page.waitForTimeout(500);
  await expect(body).toHaveAttribute('data-character', 'monoped'); // the monoped's gait and the biped's were passed, not played
  await page.keyboard.press('Enter');
  await expect(body).toHaveAttribute('data-character', 'biped');
  await expect(page.locator('#status')).toContainText('the evolved biped');

  const character = page.locator('[data-setting="character"]');
  await character.locator('select').focus();
  await page.keyboard.press('ArrowDown');
  await expect(character.locator('.lil-display')).toHaveText('Quadruped'); // the option reached is shown
  await page.waitForTimeout(500);
  await expect(body).toHaveAttribute('data-character', 'biped');
  await page.keyboard.press('Enter');
  await expect(body).toHaveAttribute('data-character', 'quadruped');
  expect(errors).toEqual([]);
});

test('the gallery takes the focus as it opens and gives it back as it closes; Escape closes it', async ({ page }) => {
  await openApp(page);
  const open = page.locator('#gallery-open');
  await open.focus();
  await page.keyboard.press('Enter');
  await expect(page.locator('#gallery')).toBeVisible();
  await expect(open).toHaveAttribute('aria-expanded', 'true');
  await expect(page.locator('#gallery-title')).toBeFocused();
  await page.keyboard.press('Escape');
  await expect(page.locator('#gallery')).toBeHidden();
  await expect(open).toHaveAttribute('aria-expanded', 'false');
  await expect(open).toBeFocused();
});

test('an error message can be dismissed', async ({ page }) => {
  await openApp(page, './?population=abc');
  await expect(page.getByRole('alert')).toContainText('population must be an integer');
  await page.getByRole('button', { name: 'dismiss the message' }).click();
  await expect(page.locator('#error')).toBeEmpty();
  await expect(page.locator('#error-box')).toBeHidden();
});

test("focus stays on a saved run's button while the gallery's list is rebuilt at each generation's save", async ({ page }) => {
  await openApp(page, './?population=4&seconds=1');
  await page.locator('#start').click();
  await waitForGeneration(page, 1);
  await page.locator('#gallery-open').click();
  const replayButton = () => page.locator('#gallery-list li').first().getByRole('button', { name: 'Replay' });
  await replayButton().focus();
  const saved = Number(await page.locator('#saved').getAttribute('data-generation'));
  await expect.poll(async () => Number(await page.locator('#saved').getAttribute('data-generation')), { timeout: 60_000 }).toBeGreaterThan(saved + 1);
  await expect(replayButton()).toBeFocused();
  await page.locator('#start').click(); // pause
});

test('a screen reader is told the status as its phase changes, not at every generation', async ({ page }) => {
  await openApp(page, './?population=4&seconds=1');
  const announce = page.locator('#announce');
  await expect(announce).toHaveAttribute('role', 'status');
  await expect(announce).toHaveText(/^Ready: press Start/);
  await page.locator('#start').click();
  await expect(announce).toHaveText(/^Evaluating the first population/);
  await waitForGeneration(page, 3);
  await expect(page.locator('#status')).toHaveText(/^Running · generation \d+/);
  await expect(announce).toHaveText(/^Evaluating the first population/); // the generations were not read out
  await page.locator('#start').click();
  await expect(announce).toHaveText(/^(Pausing|Paused)/);
});

test('the view orbits by keyboard once it has the focus: shift and the arrow keys', async ({ page }) => {
  await openApp(page, './?population=4&seconds=1');
  const view = page.locator('#view');
  await view.focus();
  await expectKeyboardOrbit(page, view);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'idle'); // and the keys started nothing
});

test('the replay pauses and plays on; with reduced motion asked for, it starts paused', async ({ page }) => {
  const replayTime = () => page.locator('#terms tr', { hasText: 'time (s)' }).locator('td').last().textContent();
  await openApp(page); // the bare address plays the shipped monoped
  const pause = page.getByRole('button', { name: 'Pause replay' });
  await expect.poll(replayTime).not.toBe('–');
  await pause.click();
  await expect(page.getByRole('button', { name: 'Play replay' })).toBeVisible();
  const held = await replayTime();
  await page.waitForTimeout(600);
  expect(await replayTime()).toBe(held);
  await page.getByRole('button', { name: 'Play replay' }).click();
  await expect.poll(replayTime).not.toBe(held);

  await page.emulateMedia({ reducedMotion: 'reduce' });
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 60_000 });
  await expect(page.getByRole('button', { name: 'Play replay' })).toBeVisible();
  await page.waitForTimeout(600);
  expect(await replayTime()).toMatch(/^(–|0\.0\d)$/);
});
