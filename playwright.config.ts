/**
 * Playwright against the built app (`vite build` + `vite preview`), in Debian's Chromium:
 * Playwright cannot download its own browsers here. Headless Chromium has no GPU, so WebGL
 * runs on SwiftShader, which recent Chromium only allows when asked explicitly.
 */
import { defineConfig } from '@playwright/test';

// Overridable so that two checkouts (or two sessions) can run their e2e tests side by side.
const PORT = Number(process.env.E2E_PORT ?? 4173);
const OUT_DIR = process.env.E2E_OUT_DIR ?? 'dist';
// The embed tests' plain page, on another origin (tests/e2e/embed/); `evolve --serve` uses PORT + 2.
const EMBED_PORT = PORT + 1;

export default defineConfig({
  testDir: 'tests/e2e',
  // Software WebGL on 2 shared cores: a page that evolves, replays and renders two views can take a minute.
  timeout: 120_000,
  expect: { timeout: 20_000 },
  fullyParallel: true,
  forbidOnly: !!process.env.CI,
  reporter: process.env.CI ? 'line' : 'list',
  use: {
    baseURL: `http://localhost:${PORT}/`,
    headless: true,
    viewport: { width: 960, height: 600 },
    launchOptions: {
      executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
      args: [
        '--no-sandbox',
        '--disable-gpu',
        '--disable-background-networking',
        '--disable-component-update',
        '--enable-unsafe-swiftshader',
      ],
    },
  },
  webServer: [
    {
      command: `npx vite build --outDir ${OUT_DIR} && npx vite preview --outDir ${OUT_DIR} --port ${PORT} --strictPort --bypass-lock`,
      url: `http://localhost:${PORT}/`,
      reuseExistingServer: !process.env.CI,
      timeout: 120_000,
    },
    {
      command: `node tests/e2e/embed/server.mjs ${EMBED_PORT} http://localhost:${PORT}`,
      url: `http://localhost:${EMBED_PORT}/`,
      reuseExistingServer: !process.env.CI,
      timeout: 20_000,
    },
  ],
});
