import js from '@eslint/js';
import tseslint from 'typescript-eslint';
import globals from 'globals';

export default tseslint.config(
  { ignores: ['dist/', 'dist-*/', 'test-results-*/', 'node_modules/', 'coverage/', 'test-results/', 'playwright-report/', 'bench/.venv/', 'runs/'] },
  js.configs.recommended,
  ...tseslint.configs.recommended,
  {
    languageOptions: { globals: { ...globals.browser, ...globals.node } },
    rules: {
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_', varsIgnorePattern: '^_' }],
      'no-restricted-imports': ['error', {
        patterns: [{ group: ['@mujoco/mujoco', '@mujoco/mujoco/*'], message: 'Only wasm/ may import @mujoco/mujoco.' }],
      }],
    },
  },
  { files: ['wasm/**'], rules: { 'no-restricted-imports': 'off' } },
  {
    // The core stays pure: no DOM, no three.js, no MuJoCo, no unseeded randomness.
    files: ['src/core/**'],
    rules: {
      'no-restricted-imports': ['error', { patterns: ['three', 'three/*', '@mujoco/*', '../sim/*', '../evaluate/*', '../render/*', '../ui/*', '../../wasm/*'] }],
      'no-restricted-properties': ['error', { object: 'Math', property: 'random', message: 'Use the seeded generator in src/core/random.ts.' }],
      'no-restricted-globals': ['error', 'document', 'window'],
    },
  },
);
