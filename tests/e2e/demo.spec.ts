/**
 * The shipped gaits: the bare address plays the evolved monoped at once, and the menu plays the
 * others, each at the fitness its run file records (evaluated again in the page).
 */
import { readFileSync } from 'node:fs';
import { expect, test } from './test.ts';
import { modelFingerprintOf } from '../../src/characters/registry.ts';
import { score, type FitnessTerms } from '../../src/core/fitness.ts';
import { encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { validateSettings, type Settings } from '../../src/core/settings.ts';
import { collectErrors, openApp, typeSetting } from './helpers.ts';

test.use({ viewport: { width: 800, height: 500 } });

/** The score of a shipped run's nominal episode, as its file records it (with several trials, its best.fitness is their mean). */
const shipped = (character: string, file = `${character}-forward.json`) => {
  const run = JSON.parse(readFileSync(`public/genomes/${file}`, 'utf8')) as { settings: Settings; best: { fitness: number; terms: FitnessTerms } };
  return { best: { fitness: run.settings.evolution.trials > 1 ? score(run.best.terms, run.settings.fitness) : run.best.fitness } };
};

test('the bare address plays an evolved gait, and the menu plays the others', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  const terms = page.locator('#terms');
  await expect(terms).toHaveAttribute('data-best-fitness', String(shipped('monoped').best.fitness));
  await expect(page.locator('#status')).toContainText('the evolved monoped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped');
  await expect(page.locator('#gait')).toHaveAttribute('data-gait', 'hop'); // by its footfall, once its foot has landed twice after the first second

  for (const character of ['biped', 'quadruped']) {
    await page.locator('#demo').selectOption(character);
    await expect(page.locator('body')).toHaveAttribute('data-character', character);
    await expect(terms).toHaveAttribute('data-best-fitness', String(shipped(character).best.fitness));
  }
  await page.locator('#demo').selectOption('quadruped-trot');
  await expect(page.locator('#status')).toContainText("the quadruped's trot");
  await expect(terms).toHaveAttribute('data-best-fitness', String(shipped('quadruped', 'quadruped-trot.json').best.fitness));
  // Its 10 s episode in real time: "so far" until it ends, then the whole episode's footfall, the assessment's: a trot.
  await expect(page.locator('#gait')).toContainText(/^gait so far: \w+/);
  await expect(page.locator('#gait')).toHaveAttribute('data-gait', 'trot', { timeout: 30_000 });
  await expect(page.locator('#gait')).toContainText(/^gait: trot · on the floor fl \d+ %, fr \d+ %, rl \d+ %, rr \d+ % of the time$/, { timeout: 30_000 });
  await page.locator('#demo').selectOption('quadruped-left');
  await expect(page.locator('#status')).toContainText("the quadruped's left turn");
  await expect(terms).toHaveAttribute('data-best-fitness', String(shipped('quadruped', 'quadruped-left.json').best.fitness));
  await expect(page.locator('#error')).toBeEmpty();
  await expect(page.locator('#notice')).not.toContainText("this page's evaluation");
  await expect(page.locator('#notice')).not.toContainText('another version');
  expect(errors).toEqual([]);
});

test('a link made on another version of the model still replays, and says so', async ({ page }) => {
  const run = JSON.parse(readFileSync('public/genomes/biped-forward.json', 'utf8')) as { settings: Settings; best: { genome: number[] } };
  const settings = validateSettings(run.settings);
  if (!settings.ok) throw new Error(settings.error);
  const link = encodeGenomeFragment(settings.value, Float32Array.from(run.best.genome), '40f515be'); // the biped before its hips were narrowed
  await openApp(page, `./#${link}`);
  await expect(page.locator('body')).toHaveAttribute('data-character', 'biped');
  await expect(page.locator('#terms')).toHaveAttribute('data-best-fitness', /./);
  await expect(page.locator('#notice')).toContainText(`it was evolved on another version of the biped model (fingerprint 40f515be; this evogait's is ${modelFingerprintOf('biped')})`);
  await expect(page.locator('#error')).toBeEmpty();
});

test('a link or settings in the address are not replaced by the shipped gait', async ({ page }) => {
  await openApp(page, './?population=4');
  // The page is idle only after the shipped gait would have opened; two frames later the HUD shows what is replayed.
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  await expect(page.locator('#status')).not.toContainText('the evolved');
  await expect(page.locator('#terms')).not.toHaveAttribute('data-best-fitness', /./);
});

test('a missing shipped gait is reported, and the app stays usable', async ({ page }) => {
  await page.route('**/genomes/monoped-forward.json', (route) => route.fulfill({ status: 404, body: 'gone' }));
  await openApp(page);
  await expect(page.getByRole('alert')).toContainText('Could not fetch the evolved monoped (HTTP 404)');
  await expect(page.getByRole('button', { name: 'Start', exact: true })).toBeEnabled();
});

test('the share box follows the genome shown: its link or embed code is never an earlier gait’s', async ({ page, context }) => {
  await context.grantPermissions(['clipboard-read', 'clipboard-write']);
  await openApp(page);
  const box = page.locator('#share-url');
  await page.getByRole('button', { name: 'Share' }).click();
  const monoped = await box.inputValue();
  expect(monoped).toMatch(/#genome=/);
  await page.locator('#demo').selectOption('biped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'biped');
  // The box now holds the biped's link, as Share would give it.
  await expect(box).not.toHaveValue(monoped);
  const followed = await box.inputValue();
  await page.getByRole('button', { name: 'Share' }).click();
  await expect(box).toHaveValue(followed);

  await page.getByRole('button', { name: 'Embed' }).click();
  await expect(box).toHaveValue(/^<script type="module"/);
  const bipedEmbed = await box.inputValue();
  await page.locator('#demo').selectOption('quadruped');
  await expect(page.locator('body')).toHaveAttribute('data-character', 'quadruped');
  await expect(box).toHaveValue(/^<script type="module"/); // still embed code, of the quadruped now
  await expect(box).not.toHaveValue(bipedEmbed);
  await expect(box).toHaveAttribute('aria-label', 'embed code');
});

test('a fitness weight changed while a genome is replayed outside a run says it applies to the run evolved next', async ({ page }) => {
  await openApp(page);
  await expect(page.locator('#status')).toContainText('the evolved monoped');
  await typeSetting(page, 'max-steps', '5');
  await expect(page.locator('#notice')).toHaveText('s_max (step cap) applies to the run you evolve (Start, or Evolve from here); the replay keeps the settings the evolved monoped was evaluated with.');
  await expect(page.locator('#error')).toBeEmpty();
});
