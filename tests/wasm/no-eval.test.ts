/**
 * The build step that lets the page's MuJoCo run under a strict Content-Security-Policy
 * (wasm/vite-no-eval.ts): the patched glue has no `new Function`, runs where code generation
 * from strings is forbidden (Node's --disallow-code-generation-from-strings, as a CSP without
 * 'unsafe-eval' forbids it), and steps a model bit for bit as the original glue does.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { mujocoWithoutEval } from '../../wasm/vite-no-eval.ts';

const require = createRequire(import.meta.url);
const glue = join(dirname(require.resolve('@mujoco/mujoco/mujoco.wasm')), 'mujoco.js');
const child = fileURLToPath(new URL('../fixtures/no-eval-child.mjs', import.meta.url));
const model = fileURLToPath(new URL('../../public/models/monoped.xml', import.meta.url));
const NO_EVAL = '--disallow-code-generation-from-strings';

function patch(code: string, id = glue): string {
  const plugin = mujocoWithoutEval();
  const transform = plugin.transform as (this: unknown, code: string, id: string) => { code: string } | null;
  const result = transform.call({ error: (message: string) => { throw new Error(message); } }, code, id);
  if (!result) throw new Error('the plugin left the glue alone');
  return result.code;
}

const dir = mkdtempSync(join(tmpdir(), 'evogait-no-eval-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('MuJoCo without eval', () => {
  const original = readFileSync(glue, 'utf8');
  const patched = patch(original);
  const patchedGlue = join(dir, 'mujoco.js');
  writeFileSync(patchedGlue, patched);
  symlinkSync(glue.replace(/mujoco\.js$/, 'mujoco.wasm'), join(dir, 'mujoco.wasm'));

  it('replaces both new Function sites of the pinned glue, and only the glue', () => {
    expect(original.match(/new Function\(/g)).toHaveLength(2);
    expect(patched).not.toMatch(/new Function\(/);
    const other = (mujocoWithoutEval().transform as (this: unknown, c: string, id: string) => unknown).call({}, 'new Function("x")', '/x/other.js');
    expect(other).toBeNull();
  });

  it('refuses a glue whose embind lines changed, so a new version cannot slip through', () => {
    expect(() => patch(original.replace('var invokerFn = new Function', 'var invokerFn = newFunction'))).toThrow(/no longer has the expected embind line/);
  });

  it('runs where code generation from strings is forbidden, bit for bit as the original', () => {
    const reference = execFileSync(process.execPath, [child, glue, model], { encoding: 'utf8' });
    expect(reference).toMatch(/^[0-9a-f]+$/);
    // The original glue cannot even load there: the check is real.
    const refused = spawnSync(process.execPath, [NO_EVAL, child, glue, model], { encoding: 'utf8' });
    expect(refused.status).not.toBe(0);
    expect(refused.stderr).toMatch(/EvalError|Code generation from strings disallowed/);
    const safe = execFileSync(process.execPath, [NO_EVAL, child, patchedGlue, model], { encoding: 'utf8' });
    expect(safe).toBe(reference);
  });
});
