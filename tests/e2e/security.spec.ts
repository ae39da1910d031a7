/**
 * The app against hostile input, under the Content-Security-Policy it ships: markup in the
 * fragment, the query string or a run file is shown as text and never runs; the policy is in
 * force (no inline script, no eval) and nothing the app does while it loads, evolves, replays
 * and imports is refused by it.
 */
import { readFileSync } from 'node:fs';
import type { Page } from '@playwright/test';
import { expect, test } from './test.ts';
import { collectErrors, openApp } from './helpers.ts';

const fixtureText = readFileSync(new URL('../fixtures/run-monoped.json', import.meta.url), 'utf8');

test.use({ viewport: { width: 800, height: 500 } });
test.describe.configure({ timeout: 180_000 });

/** Records every CSP violation the page reports, from before its first script runs. */
async function watchViolations(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const w = window as unknown as { __violations: string[] };
    w.__violations = [];
    document.addEventListener('securitypolicyviolation', (e) => w.__violations.push(`${e.effectiveDirective} refused ${e.blockedURI || '(inline)'} at ${e.sourceFile}:${e.lineNumber}`), true);
  });
}

const violations = (page: Page) => page.evaluate(() => (window as unknown as { __violations: string[] }).__violations);
const pwned = (page: Page) => page.evaluate(() => (window as unknown as { __pwned?: unknown }).__pwned);
/** Elements that only injected markup would have made. */
const injected = (page: Page) => page.evaluate(() => document.querySelectorAll('img, svg, iframe, object, embed, body script:not([src])').length);

const PAYLOADS = [
  'genome=<img src=x onerror=window.__pwned=1>',
  'genome=%3Cimg%20src%3Dx%20onerror%3Dwindow.__pwned%3D1%3E',
  'genome="><script>window.__pwned=1</script>',
  '<svg onload="window.__pwned=1">',
  'genome=javascript:window.__pwned=1',
  'genome=AQdtb25vcGVk<iframe src="javascript:window.parent.__pwned=1">',
];

test('markup in the fragment is shown as text and never runs', async ({ page }) => {
  await watchViolations(page);
  const errors = collectErrors(page);
  for (const [i, payload] of PAYLOADS.entries()) {
    if (i === 0) await openApp(page, `./#${payload}`);
    else await page.evaluate((p) => (location.hash = p), payload);
    const alert = page.getByRole('alert');
    await expect(alert).toContainText("This link's genome cannot be replayed", { timeout: 30_000 });
    await expect(alert).toContainText('You can still evolve your own.');
    expect(await page.locator('#error *').count()).toBe(0); // text, no elements
    expect(await pwned(page)).toBeUndefined();
    expect(await injected(page)).toBe(0);
    await page.evaluate(() => (document.getElementById('error')!.textContent = '')); // so the next message is new
  }
  expect(await violations(page)).toEqual([]);
  expect(errors).toEqual([]);
});

test('markup in the query string is named as text in the error and never runs', async ({ page }) => {
  await watchViolations(page);
  const errors = collectErrors(page);
  const query = new URLSearchParams([
    ['character', '<img src=x onerror=window.__pwned=1>'],
    ['<script>window.__pwned=1</script>', '1'],
    ['seconds', '"><svg onload=window.__pwned=1>'],
  ]);
  await openApp(page, `./?${query}`);
  const alert = page.getByRole('alert');
  await expect(alert).toContainText('Some settings in the address were left out');
  await expect(alert).toContainText('character must be one of monoped, biped, quadruped; got "<img src=x onerror=window.__pwned=1>"');
  await expect(alert).toContainText("unknown setting '<script>window.__pwned=1</script>' in the address");
  await expect(alert).toContainText('seconds must be');
  expect(await page.locator('#error *').count()).toBe(0);
  expect(await pwned(page)).toBeUndefined();
  expect(await injected(page)).toBe(0);
  await expect(page.locator('body')).toHaveAttribute('data-character', 'monoped'); // the defaults stand
  expect(await violations(page)).toEqual([]);
  expect(errors).toEqual([]);
});

test('markup in a run file, its name or its settings is text, never markup', async ({ page }) => {
  await watchViolations(page);
  await openApp(page, './?population=4&seconds=0.5&workers=1');
  await page.getByRole('button', { name: 'Saved runs', exact: true }).click();
  const name = '<img src=x onerror=window.__pwned=1>';
  await page.locator('#gallery-import').setInputFiles({ name: `${name}.json`, mimeType: 'application/json', buffer: Buffer.from(fixtureText) });
  await expect(page.locator('#status')).toContainText(`Replaying the genome of the run file “${name}”`);
  await page.getByRole('button', { name: 'Saved runs', exact: true }).click();
  await expect(page.locator('#gallery-list .name')).toHaveText(name);

  const hostile = fixtureText.replace('"command": "forward"', '"command": "<script>window.__pwned=1</script>"');
  await page.locator('#gallery-import').setInputFiles({ name: 'hostile.json', mimeType: 'application/json', buffer: Buffer.from(hostile) });
  await expect(page.getByRole('alert')).toContainText('“hostile.json” was not imported: bad settings in the run file');
  await expect(page.getByRole('alert')).toContainText('<script>window.__pwned=1</script>');
  expect(await page.locator('#error *, #gallery-list .name *, #status *').count()).toBe(0);
  expect(await pwned(page)).toBeUndefined();
  expect(await injected(page)).toBe(0);
  expect(await violations(page)).toEqual([]);
});

test('the built page ships a strict policy, and it holds', async ({ page, request }) => {
  const html = await (await request.get('./')).text();
  const policy = /<meta http-equiv="Content-Security-Policy" content="([^"]+)"/.exec(html)?.[1].replaceAll('&#39;', "'");
  expect(policy).toBeDefined();
  expect(policy).toContain("script-src 'self' 'wasm-unsafe-eval'");
  expect(policy).toContain("object-src 'none'");
  expect(policy).not.toMatch(/'unsafe-eval'|'unsafe-inline'|'trusted-types-eval'|\*/);
  expect(html).not.toMatch(/<style|<script(?![^>]*\bsrc=)/); // no inline style or script to allow

  await openApp(page);
  // From a task of the page's own: code that DevTools evaluates directly is exempt from the policy.
  const held = await page.evaluate(
    () =>
      new Promise<{ inline: unknown; evalRan: boolean }>((resolve) =>
        setTimeout(() => {
          const w = window as unknown as { __inline?: number };
          const script = document.createElement('script');
          script.textContent = 'window.__inline = 1';
          document.body.append(script);
          let evalRan: boolean;
          try {
            evalRan = (0, eval)('true') === true;
          } catch {
            evalRan = false;
          }
          resolve({ inline: w.__inline, evalRan });
        }, 0),
      ),
  );
  expect(held).toEqual({ inline: undefined, evalRan: false });
});

test('nothing is refused by the policy while the app loads, evolves, replays and imports', async ({ page }) => {
  await watchViolations(page);
  const errors = collectErrors(page);
  await openApp(page, './?population=4&seconds=0.5&workers=1');
  await page.getByRole('button', { name: 'Start', exact: true }).click();
  await expect.poll(async () => Number(await page.locator('#status').getAttribute('data-generation')), { timeout: 60_000 }).toBeGreaterThanOrEqual(2);
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  // The replay runs an episode to its end on the page's own MuJoCo (the patched glue, no eval).
  await expect(page.locator('#terms')).toHaveAttribute('data-replay-fitness', /./, { timeout: 30_000 });
  await page.getByRole('button', { name: 'Saved runs', exact: true }).click();
  await page.locator('#gallery-import').setInputFiles({ name: 'run-monoped.json', mimeType: 'application/json', buffer: Buffer.from(fixtureText) });
  // Kept beside the run under way, which goes on; replayed from the list.
  await expect(page.locator('#notice')).toContainText('Imported “run-monoped” into Saved runs');
  await expect(page.locator('#gallery-list > li')).toHaveCount(2);
  await page.locator('#gallery-list > li[data-origin="import"]').getByRole('button', { name: 'Replay', exact: true }).click();
  await expect(page.locator('#status')).toContainText('Replaying the genome of “run-monoped”');
  expect(await violations(page)).toEqual([]);
  expect(errors).toEqual([]);
});

test('the genome travels only in the fragment, which no request carries', async ({ page, context }) => {
  await openApp(page, './?population=4&seconds=0.5&workers=1');
  await page.getByRole('button', { name: 'Step', exact: true }).click();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'paused');
  await page.getByRole('button', { name: 'Share', exact: true }).click();
  const link = new URL(await page.locator('#share-url').inputValue());
  expect(link.search).toBe(''); // the page's query (its settings) is not carried either
  expect(link.hash).toMatch(/^#genome=[A-Za-z0-9_-]+$/);

  const shared = await context.newPage();
  await watchViolations(shared);
  const requested: string[] = [];
  shared.on('request', (r) => requested.push(r.url()));
  await shared.goto(link.href);
  await expect(shared.locator('#terms')).toHaveAttribute('data-best-fitness', (await page.locator('#terms').getAttribute('data-best-fitness'))!);
  expect(requested.length).toBeGreaterThan(3);
  expect(requested.filter((url) => url.includes(link.hash.slice(8, 24)) || url.includes('genome='))).toEqual([]);
  expect(await violations(shared)).toEqual([]);
});
