import type { Plugin } from 'vite';
import { defineConfig } from 'vitest/config';
import { CONTENT_SECURITY_POLICY } from './src/ui/csp.ts';
import { mujocoWithoutEval } from './wasm/vite-no-eval.ts';
import { widgetBuild, widgetDevServer } from './vite.widget.ts';

/**
 * Ships the app's Content-Security-Policy in the built index.html, first in <head> (build only:
 * see src/ui/csp.ts). Only the app page: view.html connects to a WebSocket address its user
 * gives, which a fixed `connect-src` cannot name.
 */
function contentSecurityPolicy(): Plugin {
  return {
    name: 'evogait:csp',
    apply: 'build',
    transformIndexHtml: (_html, ctx) =>
      ctx.filename.endsWith('index.html') ? [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' }] : [],
  };
}

// Relative base so the built site works from any folder of a static host.
export default defineConfig({
  base: './',
  // The MuJoCo module locates its .wasm next to itself; pre-bundling would move it.
  optimizeDeps: { exclude: ['@mujoco/mujoco'] },
  worker: { format: 'es' },
  // The page's MuJoCo runs under a strict CSP (no 'unsafe-eval'); `vite build` also writes the widget, evogait-player.js (the dev server serves its source there).
  plugins: [mujocoWithoutEval(), widgetBuild(), widgetDevServer(), contentSecurityPolicy()],
  build: {
    target: 'es2022',
    sourcemap: true,
    // The app, and the render view that follows it from a second window or from `evogait evolve --serve`.
    rolldownOptions: { input: { main: 'index.html', view: 'view.html' } },
  },
  test: {
    include: ['tests/**/*.test.ts'],
    exclude: ['tests/e2e/**', 'node_modules/**'],
    testTimeout: 60_000,
    hookTimeout: 60_000,
    pool: 'forks',
  },
});
