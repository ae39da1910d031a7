/**
 * The shipped gaits: the bare address plays the evolved monoped at once, and the menu plays the
 * others, each at the fitness its run file records (evaluated again in the page).
 */
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { collectErrors, openApp } from './helpers.ts';

test.use({ viewport: { width: 800, height: 500 } });

const shipped = (character: string) => JSON.parse(readFileSync(`public/genomes/${character}-forward.json`, 'utf8')) as { best: { fitness: number } };

test('the bare address plays an evolved gait, and the menu plays the others', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  const terms = page.locator('#terms');
  await expect(terms).toHaveAttribute('data-best-fitness', String(shipped('monoped').best.fitness));
  await expect(page.locator('#status')).toContainText('the evolved monoped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');

  for (const character of ['biped', 'quadruped']) {
    await page.locator('#demo').selectOption(character);
    await expect(page.locator('body')).toHaveAttribute('data-character', character);
    await expect(terms).toHaveAttribute('data-best-fitness', String(shipped(character).best.fitness));
  }
  await expect(page.locator('#error')).toBeEmpty();
  expect(errors).toEqual([]);
});

test('a link or settings in the address are not replaced by the shipped gait', async ({ page }) => {
  await openApp(page, './?population=4');
  await expect(page.locator('#status')).not.toContainText('the evolved');
  await expect(page.locator('#terms')).not.toHaveAttribute('data-best-fitness', /./);
});

test('a missing shipped gait is reported, and the app stays usable', async ({ page }) => {
  await page.route('**/genomes/monoped-forward.json', (route) => route.fulfill({ status: 404, body: 'gone' }));
  await openApp(page);
  await expect(page.getByRole('alert')).toContainText('Could not fetch the evolved monoped (HTTP 404)');
  await expect(page.getByRole('button', { name: 'Start', exact: true })).toBeEnabled();
});
