import { defineConfig } from 'vitest/config';

// Relative base so the built site works from any folder of a static host.
export default defineConfig({
  base: './',
  // The MuJoCo module locates its .wasm next to itself; pre-bundling would move it.
  optimizeDeps: { exclude: ['@mujoco/mujoco'] },
  worker: { format: 'es' },
  build: { target: 'es2022', sourcemap: true },
  test: {
    include: ['tests/**/*.test.ts'],
    exclude: ['tests/e2e/**', 'node_modules/**'],
    testTimeout: 60_000,
    hookTimeout: 60_000,
    pool: 'forks',
  },
});
