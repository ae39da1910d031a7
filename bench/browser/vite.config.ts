/**
 * Builds the browser bench page (bench/browser/index.html and its Web Worker), with the app's
 * models from public/ beside it. bench/browser/run.ts builds into a temporary folder (its
 * `build.outDir`); the dist/ here is only for a build by hand.
 */
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

export default defineConfig({
  root: here('.'),
  base: './',
  publicDir: here('../../public'),
  // The MuJoCo module locates its .wasm next to itself; pre-bundling would move it.
  optimizeDeps: { exclude: ['@mujoco/mujoco'] },
  worker: { format: 'es' },
  logLevel: 'warn',
  build: { target: 'es2022', outDir: here('dist'), emptyOutDir: true, sourcemap: false },
});
