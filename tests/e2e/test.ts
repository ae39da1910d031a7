/**
 * The `test` every browser spec imports: Playwright's, with two fixtures.
 * - `isolatedPage()` opens a page in a context of its own (its own storage); each such context
 *   is closed when the test ends.
 * - An automatic check that no browser context outlives its test. A page left open goes on
 *   drawing in software (SwiftShader) beside every later test, on the same two cores: two app
 *   pages a storage test once left open made the suite's last dozen tests 5–10× slower, and
 *   their loads time out.
 */
import { test as base, type BrowserContext, type Page } from '@playwright/test';

export { expect } from '@playwright/test';

export const test = base.extend<{ isolatedPage: () => Promise<Page>; noContextLeftOpen: void }>({
  // Set up before any context a test asks for, so it is torn down after them all.
  noContextLeftOpen: [
    async ({ browser }, use) => {
      await use();
      const left = browser.contexts();
      if (left.length === 0) return;
      await Promise.all(left.map((c) => c.close()));
      throw new Error(`${left.length} browser context(s) outlived the test; close every context a test opens, or use isolatedPage()`);
    },
    { auto: true },
  ],
  isolatedPage: async ({ browser }, use) => {
    const contexts: BrowserContext[] = [];
    await use(async () => {
      const context = await browser.newContext();
      contexts.push(context);
      return context.newPage();
    });
    await Promise.all(contexts.map((c) => c.close()));
  },
});
