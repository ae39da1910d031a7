import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { crc32 } from '../../src/core/crc32.ts';
import { MAX_FRAGMENT_LENGTH, checkGenome, decodeGenomeFragment, encodeGenomeFragment } from '../../src/core/genome-url.ts';
import { DEFAULT_SETTINGS, cloneSettings, type Settings } from '../../src/core/settings.ts';

/** Any model fingerprint: the format only carries it. */
const MODEL = '0badf00d';

const known = ['monoped', 'biped', 'quadruped'];
const settings = { ...cloneSettings(DEFAULT_SETTINGS), character: 'biped' };
settings.fitness.eta = 0.037;
settings.controller.neurons = 2;
const genome = Float32Array.from({ length: 93 }, (_, i) => Math.fround(Math.sin(i) * 3));

describe('genome URL', () => {
  it('round-trips the genome bit for bit, and the episode settings', () => {
    const fragment = encodeGenomeFragment(settings, genome, MODEL);
    expect(fragment).toMatch(/^genome=[A-Za-z0-9_-]+$/);
    const r = decodeGenomeFragment('#' + fragment, known);
    if (!r.ok) throw new Error(r.error);
    expect(Array.from(r.value.genome)).toEqual(Array.from(genome));
    expect(r.value.settings.character).toBe('biped');
    expect(r.value.settings.fitness).toEqual(settings.fitness);
    expect(r.value.settings.controller.neurons).toBe(2);
    expect(r.value.settings.episode).toEqual(settings.episode);
  });

  it('carries the reflexes flag (format 2), and still reads a link of format 1', () => {
    const withReflexes = { ...cloneSettings(settings), controller: { ...settings.controller, reflexes: true } };
    const r = decodeGenomeFragment(encodeGenomeFragment(withReflexes, genome, MODEL), known);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.settings.controller.reflexes).toBe(true);
    // Written by the format-1 encoder (before the reflexes setting): monoped, η 0.037, genes 0.5, −1.25, 3.
    const v1 = 'genome=AQdtb25vcGVkAgEAAAAAAAAkQAAAAAAAAOA_AAAAAAAAAOA_MzMzMzMz0z-LbOf7qfGiPwAAAAAAADRAAAAAAAAAAEAAmpmZmZmZuT-amZmZmZmpPwAAAAAAAOA_AwAAAAA_AACgvwAAQECbcdhv';
    const old = decodeGenomeFragment(v1, known);
    if (!old.ok) throw new Error(old.error);
    expect(old.value.settings.character).toBe('monoped');
    expect(old.value.settings.fitness.eta).toBe(0.037);
    expect(old.value.settings.controller.reflexes).toBe(false);
    expect(Array.from(old.value.genome)).toEqual([0.5, -1.25, 3]);
  });

  it('reads a format-1 link written before eligibility was an episode setting, which has no byte for it', () => {
    const run = JSON.parse(readFileSync(new URL('../fixtures/run-monoped.json', import.meta.url), 'utf8')) as { settings: Settings; best: { genome: number[]; url: string } };
    expect(run.best.url).toMatch(/^#genome=AQ/); // format 1
    const r = decodeGenomeFragment(run.best.url, known);
    if (!r.ok) throw new Error(r.error);
    expect(Array.from(r.value.genome)).toEqual(run.best.genome);
    expect(r.value.settings.episode).toEqual(run.settings.episode);
    expect(r.value.settings.fitness).toMatchObject(run.settings.fitness);
    expect(r.value.settings.controller).toMatchObject({ neurons: run.settings.controller.neurons, eligibility: true });
  });

  it('refuses a flag that is neither on nor off', () => {
    const [on, off] = [true, false].map((eligibility) => Buffer.from(encodeGenomeFragment({ ...settings, controller: { ...settings.controller, eligibility } }, genome, MODEL).slice('genome='.length), 'base64url'));
    const at = on.findIndex((b, i) => b !== off[i]);
    on[at] = 2;
    on.writeUInt32LE(crc32(on.subarray(0, on.length - 4)), on.length - 4);
    expect(decodeGenomeFragment(`genome=${on.toString('base64url')}`, known)).toEqual({ ok: false, error: 'the genome link has a bad setting: eligibility is neither on (1) nor off (0) but 2' });
  });

  it('carries the tilt gain (format 3), and still reads a link of format 2', () => {
    const tilted = { ...cloneSettings(settings), controller: { ...settings.controller, tiltGain: 5 } };
    const r = decodeGenomeFragment(encodeGenomeFragment(tilted, genome, MODEL), known);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.settings.controller.tiltGain).toBe(5);
    // Written by the format-2 encoder (before the tilt gain): biped with reflexes, η 0.037, genes 0.5, −1.25, 3.
    const v2 = 'genome=AgViaXBlZAIBAQAAAAAAACRAAAAAAAAA4D8AAAAAAAAA4D8zMzMzMzPTP4ts5_up8aI_AAAAAAAANEAAAAAAAAAAQACamZmZmZm5P5qZmZmZmak_AAAAAAAA4D8DAAAAAD8AAKC_AABAQD6sI1c';
    const old = decodeGenomeFragment(v2, known);
    if (!old.ok) throw new Error(old.error);
    expect(old.value.settings.character).toBe('biped');
    expect(old.value.settings.controller.reflexes).toBe(true);
    expect(old.value.settings.controller.tiltGain).toBe(1);
    expect(old.value.settings.fitness.eta).toBe(0.037);
    expect(Array.from(old.value.genome)).toEqual([0.5, -1.25, 3]);
  });

  it('carries the reflex gate (format 4), and still reads a link of format 3', () => {
    const gated = { ...cloneSettings(settings), controller: { ...settings.controller, reflexes: true, reflexGate: true } };
    const r = decodeGenomeFragment(encodeGenomeFragment(gated, genome, MODEL), known);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.settings.controller.reflexGate).toBe(true);
    // Written by the format-3 encoder (before the gate): biped with reflexes, tilt gain 5, η 0.037, model 00c0ffee, genes 0.5, −1.25, 3.
    const v3 = 'genome=AwViaXBlZO7_wAACAQEAAAAAAAAUQAAAAAAAACRAAAAAAAAA4D8AAAAAAAAA4D8zMzMzMzPTP4ts5_up8aI_AAAAAAAANEAAAAAAAAAAQACamZmZmZm5P5qZmZmZmak_AAAAAAAA4D8DAAAAAD8AAKC_AABAQH7uns8';
    const old = decodeGenomeFragment(v3, known);
    if (!old.ok) throw new Error(old.error);
    expect(old.value.model).toBe('00c0ffee');
    expect(old.value.settings.controller).toMatchObject({ reflexes: true, reflexGate: false, tiltGain: 5 });
    expect(old.value.settings.fitness.eta).toBe(0.037);
    expect(Array.from(old.value.genome)).toEqual([0.5, -1.25, 3]);
  });

  it('carries the symmetry weight (format 9), and still reads a link of format 4', () => {
    const weighted = { ...cloneSettings(settings), fitness: { ...settings.fitness, symmetry: 2.5 } };
    const r = decodeGenomeFragment(encodeGenomeFragment(weighted, genome, MODEL), known);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.settings.fitness.symmetry).toBe(2.5);
    expect(Array.from(r.value.genome)).toEqual(Array.from(genome));
    // Written by the format-4 encoder (before the weight): biped with gated reflexes, η 0.037, model 00c0ffee, genes 0.5, −1.25, 3.
    const v4 = 'genome=BAViaXBlZO7_wAACAQEBAAAAAAAA8D8AAAAAAAAkQAAAAAAAAOA_AAAAAAAAAOA_MzMzMzMz0z-LbOf7qfGiPwAAAAAAADRAAAAAAAAAAEAAmpmZmZmZuT-amZmZmZmpPwAAAAAAAOA_AwAAAAA_AACgvwAAQEBhWPhU';
    const old = decodeGenomeFragment(v4, known);
    if (!old.ok) throw new Error(old.error);
    expect(old.value.model).toBe('00c0ffee');
    expect(old.value.settings.controller).toMatchObject({ reflexes: true, reflexGate: true });
    expect(old.value.settings.fitness).toMatchObject({ eta: 0.037, symmetry: 0 });
    expect(old.value.settings.controller.turnInput).toBe(false);
    expect(Array.from(old.value.genome)).toEqual([0.5, -1.25, 3]);
  });

  it('carries the turn input (format 10)', () => {
    const turning = { ...cloneSettings(settings), controller: { ...settings.controller, turnInput: true } };
    const r = decodeGenomeFragment(encodeGenomeFragment(turning, genome, MODEL), known);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.settings.controller.turnInput).toBe(true);
    const plain = decodeGenomeFragment(encodeGenomeFragment(settings, genome, MODEL), known);
    if (!plain.ok) throw new Error(plain.error);
    expect(plain.value.settings.controller.turnInput).toBe(false);
  });

  it('carries the mirror (format 11), and still reads a link of format 10', () => {
    const mirrored = { ...cloneSettings(settings), controller: { ...settings.controller, mirror: 'antiphase' as const } };
    const r = decodeGenomeFragment(encodeGenomeFragment(mirrored, genome, MODEL), known);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.settings.controller.mirror).toBe('antiphase');
    // Written by the format-10 encoder (before the mirror): biped turning right, 4 neurons, the antiphase mirror (which the link drops), reflexes, turn input, η 0.037, model 00c0ffee, genes 0.5, −1.25, 3.
    const v10 = 'genome=CgViaXBlZO7_wAADAQEAAQAAAAAAAPA_AAAAAAAAJEAAAAAAAADgPwIAAAAAAADgPzMzMzMzM9M_i2zn-6nxoj8AAAAAAAA0QAAAAAAAAABAAJqZmZmZmbk_mpmZmZmZqT8AAAAAAADgPwAAAAAAAAAAAwAAAAA_AACgvwAAQEBuAwoP';
    const old = decodeGenomeFragment(v10, known);
    if (!old.ok) throw new Error(old.error);
    expect(old.value.settings.controller).toMatchObject({ neurons: 4, reflexes: true, turnInput: true, mirror: 'none' });
    expect(old.value.settings.fitness).toMatchObject({ eta: 0.037, command: 'right' });
    expect(Array.from(old.value.genome)).toEqual([0.5, -1.25, 3]);
  });

  it('carries the fingerprint of the model (format 3), and refuses to write a malformed one', () => {
    const r = decodeGenomeFragment(encodeGenomeFragment(settings, genome, '00c0ffee'), known);
    expect(r.ok && r.value.model).toBe('00c0ffee');
    const v2 = decodeGenomeFragment('genome=AgViaXBlZAIBAQAAAAAAACRAAAAAAAAA4D8AAAAAAAAA4D8zMzMzMzPTP4ts5_up8aI_AAAAAAAANEAAAAAAAAAAQACamZmZmZm5P5qZmZmZmak_AAAAAAAA4D8DAAAAAD8AAKC_AABAQD6sI1c', known);
    if (!v2.ok) throw new Error(v2.error);
    expect('model' in v2.value).toBe(false);
    expect(() => encodeGenomeFragment(settings, genome, 'C0FFEE')).toThrow(/eight hex digits/);
    const older = { ...cloneSettings(settings), controller: { ...settings.controller, tiltGain: undefined as unknown as number } };
    expect(() => encodeGenomeFragment(older, genome, MODEL)).toThrow(/cannot write a genome link: tilt-gain must be a number/);
  });

  it('refuses truncation, tampering, a wrong version and junk with a reason', () => {
    const fragment = encodeGenomeFragment(settings, genome, MODEL);
    const body = fragment.slice('genome='.length);
    const cases: [string, RegExp][] = [
      ['', /no genome/],
      ['genome=' + body.slice(0, body.length - 7), /truncated|checksum/],
      ['genome=' + body.slice(0, 3), /^the genome link is truncated, or is not one: 3 characters are too few$/],
      ['genome=' + (body[10] === 'A' ? body.slice(0, 10) + 'B' : body.slice(0, 10) + 'A') + body.slice(11), /checksum|damaged/],
      ['genome=' + 'BQ' + body.slice(2), /format version 5; this evogait reads versions 1, 2, 3, 4, 9, 10, 11/],
      ['genome=' + 'DA' + body.slice(2), /format version 12/],
      ['genome=<script>alert(1)</script>', /^the genome link contains characters that base64url does not use: it was cut or altered$/],
      ['genome=', /^the link carries no genome$/],
      ['#foo=1', /^the address holds "foo=…", not a genome link \(#genome=…\)$/],
      ['x'.repeat(MAX_FRAGMENT_LENGTH + 1), /too long/],
    ];
    for (const [input, reason] of cases) {
      const r = decodeGenomeFragment(input, known);
      expect(r.ok, input.slice(0, 40)).toBe(false);
      if (!r.ok) expect(r.error).toMatch(reason);
    }
    expect(decodeGenomeFragment(42 as unknown)).toEqual({ ok: false, error: 'the genome link is not text' });
  });

  it('reads a link as pasted or as an address bar percent-encodes it', () => {
    const fragment = encodeGenomeFragment(settings, genome, MODEL);
    const plain = decodeGenomeFragment(fragment, known);
    expect(plain.ok).toBe(true);
    for (const pasted of [`#${fragment}%20`, ` ${fragment}\n`, `#${fragment.replace('=', '%3D')}`, `${fragment.slice(0, 30)}\n  ${fragment.slice(30)}`]) expect(decodeGenomeFragment(pasted, known), pasted.slice(0, 12)).toEqual(plain);
  });

  it('refuses an unknown character and non-finite genes', () => {
    const alien = encodeGenomeFragment({ ...settings, character: 'hexapod' }, genome, MODEL);
    expect(decodeGenomeFragment(alien, known)).toMatchObject({ ok: false, error: expect.stringMatching(/unknown character 'hexapod'/) });
    const bad = Float32Array.from(genome);
    bad[5] = NaN;
    expect(decodeGenomeFragment(encodeGenomeFragment(settings, bad, MODEL), known)).toEqual({ ok: false, error: 'gene 5 of the genome link is not a finite number' });
  });

  it('checks a genome against the network shape and the gene bounds', () => {
    const shape = { inputs: 2, outputs: 1, neurons: 0 as const };
    expect(checkGenome(shape, [0, 0, 0])).toBeUndefined();
    expect(checkGenome(shape, [0, 0])).toMatch(/has 2 genes; .* needs 3/);
    expect(checkGenome(shape, [0, 0, 100])).toMatch(/gene 2 \(100\) lies outside/);
  });

  it('uses the standard CRC-32', () => {
    expect(crc32(new TextEncoder().encode('123456789'))).toBe(0xcbf43926);
  });
});
