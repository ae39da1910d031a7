/**
 * The genome URL: everything after `#`, so it never reaches a server. It carries a format
 * version, the character and the fingerprint of its model (from format 3), every setting that
 * changes an episode, the float32 genes and a CRC-32, as base64url: `#genome=<base64url>`.
 *
 * Decoding never throws: it returns the genome and settings, or a reason a person can read.
 */
import { crc32 } from './crc32.ts';
import { FINGERPRINT_PATTERN } from './model-fingerprint.ts';
import { CPG_SIZES, geneBounds, geneLayout, type NetworkShape } from './network.ts';
import { DEFAULT_SETTINGS, EPISODE_SETTING_NAMES, SETTINGS_SCHEMA, checkSetting, cloneSettings, getSetting, withSetting, type Result, type Settings } from './settings.ts';

/**
 * 2 added the episode settings whose schema entry has `since: 2`; 3 those with `since: 3` and
 * the model's fingerprint; 4 those with `since: 4` (the reflex gate); 9 those with `since: 9`
 * (the symmetry weight); 10 the turn input; 11 the mirror, a setting since version 8 that
 * changes an episode since the mirrored start of a right turn depends on its kind (episode.ts).
 * The format follows the settings' versions (a setting's `link` where it differs), and 5–8
 * added no episode setting, so no link has them. Older links still read, a setting they lack
 * taking its default.
 */
export const GENOME_URL_VERSION = 11;
const URL_VERSIONS: readonly number[] = [1, 2, 3, 4, 9, 10, 11];
/** Far above any of our genomes (a few hundred genes), far below what would hang a decoder. */
export const MAX_FRAGMENT_LENGTH = 32_768;
const MAX_GENES = 4096;
const PREFIX = 'genome=';

export interface SharedGenome {
  settings: Settings;
  genome: Float32Array;
  /** The fingerprint of the model it was evolved on (model-fingerprint.ts); absent before format 3. */
  model?: string;
}

/** The episode settings a link of format `version` carries, in order (a newer setting: its default in older links). */
function episodeSettingsOf(version: number): string[] {
  return EPISODE_SETTING_NAMES.filter((name) => (SETTINGS_SCHEMA[name].link ?? SETTINGS_SCHEMA[name].since ?? 1) <= version);
}

/**
 * The orders of episode settings a link of format `version` may have been written in. Format 1
 * has two: `eligibility` became an episode setting while format 1 was current, so the format-1
 * links written before then lack it.
 */
function layoutsOf(version: number): string[][] {
  const names = episodeSettingsOf(version);
  return version === 1 ? [names, names.filter((name) => name !== 'eligibility')] : [names];
}

/** `genome=…` for `location.hash` (without the `#`); `model`: the fingerprint of the model it was evolved on. */
export function encodeGenomeFragment(settings: Settings, genome: Float32Array, model: string): string {
  const w = new ByteWriter();
  w.u8(GENOME_URL_VERSION);
  const name = new TextEncoder().encode(settings.character);
  if (name.length > 64) throw new Error('character id too long for a genome URL');
  w.u8(name.length);
  w.bytes(name);
  if (!FINGERPRINT_PATTERN.test(model)) throw new Error(`a model fingerprint is eight hex digits, not ${JSON.stringify(model)}`);
  w.u32(parseInt(model, 16));
  for (const key of episodeSettingsOf(GENOME_URL_VERSION)) {
    const spec = SETTINGS_SCHEMA[key];
    const value = getSetting(settings, key);
    // A settings object read raw from an older file lacks the newer settings: never write NaN for one.
    const checked = checkSetting(key, value);
    if (!checked.ok) throw new Error(`cannot write a genome link: ${checked.error}`);
    if (spec.kind === 'choice') w.u8(spec.choices.findIndex((c) => c === value));
    else if (spec.kind === 'flag') w.u8(value ? 1 : 0);
    else w.f64(value as number);
  }
  w.u16(genome.length);
  for (const g of genome) w.f32(g);
  const body = w.finish();
  const out = new Uint8Array(body.length + 4);
  out.set(body);
  new DataView(out.buffer).setUint32(body.length, crc32(body), true);
  return PREFIX + toBase64Url(out);
}

/**
 * Decodes a fragment (with or without `#`, with or without `genome=`). On success the settings
 * are the defaults with the character and the episode settings from the URL.
 */
export function decodeGenomeFragment(fragment: unknown, knownCharacters?: readonly string[]): Result<SharedGenome> {
  try {
    return decode(fragment, knownCharacters);
  } catch (err) {
    // Every read below is bounds-checked; this is only a last guard so that decoding never throws.
    return { ok: false, error: `the genome link is damaged (${err instanceof Error ? err.message : String(err)})` };
  }
}

function decode(fragment: unknown, knownCharacters?: readonly string[]): Result<SharedGenome> {
  if (typeof fragment !== 'string') return { ok: false, error: 'the genome link is not text' };
  // Before unescaping, which may shorten it up to three times (%XX).
  if (fragment.length > 3 * MAX_FRAGMENT_LENGTH) return { ok: false, error: `the genome link is too long (${fragment.length} characters; at most ${MAX_FRAGMENT_LENGTH})` };
  // A browser's address may percent-encode what was pasted, a pasted link often brings a space
  // or a line break along, and an editor may wrap a long one (a page's attribute): no white
  // space is part of a link.
  const trimmed = unescaped(fragment).replace(/\s+/g, '');
  let text = trimmed.startsWith('#') ? trimmed.slice(1) : trimmed;
  if (text.length > MAX_FRAGMENT_LENGTH) return { ok: false, error: `the genome link is too long (${text.length} characters; at most ${MAX_FRAGMENT_LENGTH})` };
  if (text.startsWith(PREFIX)) text = text.slice(PREFIX.length);
  else if (/^[^=]{1,40}=/.test(text)) return { ok: false, error: `the address holds ${JSON.stringify(text.slice(0, text.indexOf('=') + 1) + '…')}, not a genome link (#genome=…)` };
  if (text.length === 0) return { ok: false, error: 'the link carries no genome' };
  if (!/^[A-Za-z0-9_-]+$/.test(text)) return { ok: false, error: 'the genome link contains characters that base64url does not use: it was cut or altered' };
  const bytes = fromBase64Url(text);
  if (!bytes || bytes.length < 6) return { ok: false, error: `the genome link is truncated, or is not one: ${text.length} characters are too few` };
  // Unused low bits of the last character could change without changing the bytes: refuse them.
  if (toBase64Url(bytes) !== text) return { ok: false, error: 'the genome link is truncated or altered (it is not how evogait writes one)' };
  const body = bytes.subarray(0, bytes.length - 4);
  const stored = new DataView(bytes.buffer, bytes.byteOffset + body.length, 4).getUint32(0, true);
  const r = new ByteReader(body);
  const version = r.u8();
  if (!URL_VERSIONS.includes(version)) return { ok: false, error: `the genome link has format version ${version}; this evogait reads versions ${URL_VERSIONS.join(', ')}` };
  if (crc32(body) !== stored) return { ok: false, error: 'the genome link is damaged: its checksum does not match (truncated or altered?)' };

  const nameLength = r.u8();
  const nameBytes = r.bytes(nameLength);
  if (!nameBytes) return { ok: false, error: 'the genome link is truncated (character name)' };
  const character = new TextDecoder('utf-8', { fatal: false }).decode(nameBytes);
  if (knownCharacters && !knownCharacters.includes(character)) {
    return { ok: false, error: `the genome link is for an unknown character '${character.slice(0, 32)}' (known: ${knownCharacters.join(', ')})` };
  }
  let model: string | undefined;
  if (version >= 3) {
    const fingerprint = r.u32();
    if (r.overrun) return { ok: false, error: 'the genome link is truncated (model fingerprint)' };
    model = fingerprint.toString(16).padStart(8, '0');
  }
  // A layout that does not fit leaves no doubt: a setting out of range, or the genes not ending the link.
  const start = r.position;
  let first: Result<SharedGenome> | undefined;
  for (const layout of layoutsOf(version)) {
    r.seek(start);
    const read = readSettingsAndGenes(r, layout, character);
    if (read.ok) return { ok: true, value: { ...read.value, ...(model ? { model } : {}) } };
    first ??= read;
  }
  return first!;
}

/** The episode settings in `layout`'s order, then the genes, to the end of the link. */
function readSettingsAndGenes(r: ByteReader, layout: readonly string[], character: string): Result<SharedGenome> {
  let settings = cloneSettings(DEFAULT_SETTINGS);
  settings.character = character;
  for (const key of layout) {
    const spec = SETTINGS_SCHEMA[key];
    let value: unknown;
    if (spec.kind === 'choice') {
      const index = r.u8();
      value = index < spec.choices.length ? spec.choices[index] : `choice #${index}`;
    } else if (spec.kind === 'flag') {
      const byte = r.u8();
      if (byte > 1) return { ok: false, error: `the genome link has a bad setting: ${key} is neither on (1) nor off (0) but ${byte}` };
      value = byte === 1;
    } else value = r.f64();
    if (r.overrun) return { ok: false, error: `the genome link is truncated (setting ${key})` };
    const checked = checkSetting(key, value);
    if (!checked.ok) return { ok: false, error: `the genome link has a bad setting: ${checked.error}` };
    const next = withSetting(settings, key, checked.value);
    if (!next.ok) return { ok: false, error: `the genome link has a bad setting: ${next.error}` };
    settings = next.value;
  }
  const count = r.u16();
  if (r.overrun) return { ok: false, error: 'the genome link is truncated (gene count)' };
  if (count > MAX_GENES) return { ok: false, error: `the genome link claims ${count} genes; at most ${MAX_GENES} are allowed` };
  const genome = new Float32Array(count);
  for (let i = 0; i < count; i++) genome[i] = r.f32();
  if (r.overrun) return { ok: false, error: `the genome link is truncated (${count} genes announced)` };
  if (r.remaining !== 0) return { ok: false, error: 'the genome link has extra bytes after the genes' };
  for (let i = 0; i < count; i++) if (!Number.isFinite(genome[i])) return { ok: false, error: `gene ${i} of the genome link is not a finite number` };
  return { ok: true, value: { settings, genome } };
}

/** `text` with its percent-escapes decoded, or as it is where they are malformed. */
function unescaped(text: string): string {
  if (!text.includes('%')) return text;
  try {
    return decodeURIComponent(text);
  } catch {
    return text;
  }
}

/** Checks a genome against a network shape: length, finite genes, within the gene bounds. */
export function checkGenome(shape: NetworkShape, genome: ArrayLike<number>): string | undefined {
  if (!CPG_SIZES.includes(shape.neurons)) return `${shape.neurons} CPG neurons is not a variant (${CPG_SIZES.join(', ')})`;
  const size = geneLayout(shape).size;
  if (genome.length !== size) return `the genome has ${genome.length} genes; this character with ${shape.neurons} CPG neurons needs ${size}`;
  const { lower, upper } = geneBounds(shape);
  for (let i = 0; i < size; i++) {
    const g = genome[i];
    if (!Number.isFinite(g)) return `gene ${i} is not a finite number`;
    if (g < lower[i] || g > upper[i]) return `gene ${i} (${g}) lies outside its range [${lower[i]}, ${upper[i]}]`;
  }
  return undefined;
}

class ByteWriter {
  private buf = new Uint8Array(256);
  private view = new DataView(this.buf.buffer);
  private n = 0;
  private ensure(k: number) {
    if (this.n + k <= this.buf.length) return;
    const next = new Uint8Array(Math.max(this.buf.length * 2, this.n + k));
    next.set(this.buf);
    this.buf = next;
    this.view = new DataView(next.buffer);
  }
  u8(v: number) { this.ensure(1); this.view.setUint8(this.n, v); this.n += 1; }
  u16(v: number) { this.ensure(2); this.view.setUint16(this.n, v, true); this.n += 2; }
  u32(v: number) { this.ensure(4); this.view.setUint32(this.n, v, true); this.n += 4; }
  f32(v: number) { this.ensure(4); this.view.setFloat32(this.n, v, true); this.n += 4; }
  f64(v: number) { this.ensure(8); this.view.setFloat64(this.n, v, true); this.n += 8; }
  bytes(b: Uint8Array) { this.ensure(b.length); this.buf.set(b, this.n); this.n += b.length; }
  finish(): Uint8Array { return this.buf.slice(0, this.n); }
}

/** Reads past the end set `overrun` and return 0 instead of throwing. */
class ByteReader {
  private readonly view: DataView;
  private n = 0;
  overrun = false;
  constructor(private readonly buf: Uint8Array) {
    this.view = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  }
  get remaining() { return this.buf.length - this.n; }
  get position() { return this.n; }
  /** Reads again from byte `at`. */
  seek(at: number) { this.n = at; this.overrun = false; }
  private take(k: number): number {
    if (this.n + k > this.buf.length) { this.overrun = true; return -1; }
    const at = this.n;
    this.n += k;
    return at;
  }
  u8() { const at = this.take(1); return at < 0 ? 0 : this.view.getUint8(at); }
  u16() { const at = this.take(2); return at < 0 ? 0 : this.view.getUint16(at, true); }
  u32() { const at = this.take(4); return at < 0 ? 0 : this.view.getUint32(at, true); }
  f32() { const at = this.take(4); return at < 0 ? 0 : this.view.getFloat32(at, true); }
  f64() { const at = this.take(8); return at < 0 ? 0 : this.view.getFloat64(at, true); }
  bytes(k: number): Uint8Array | undefined { const at = this.take(k); return at < 0 ? undefined : this.buf.subarray(at, at + k); }
}

function toBase64Url(bytes: Uint8Array): string {
  let s = '';
  for (const b of bytes) s += String.fromCharCode(b);
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array | undefined {
  if (text.length % 4 === 1) return undefined;
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  let s: string;
  try {
    s = atob(b64);
  } catch {
    return undefined;
  }
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}
