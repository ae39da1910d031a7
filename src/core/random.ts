/**
 * Seeded pseudo-random numbers with explicit, serialisable state.
 *
 * Generator: xoshiro128** 1.1 (Blackman & Vigna, "Scrambled linear pseudorandom number
 * generators", 2018; https://prng.di.unimi.it/xoshiro128starstar.c), 128 bits of state in four
 * 32-bit words. Seeding expands a 32-bit seed with splitmix32 (the 32-bit variant of Steele,
 * Lea & Flood's SplitMix), as the xoshiro authors recommend, so similar seeds give unrelated
 * streams.
 *
 * Why our own: the built-in random generator cannot be seeded or saved; a run must be reproducible from its
 * seed and resumable from a saved state. The whole state is the four words returned by
 * `getState()` — `normal()` caches nothing, so there is no hidden spare value to lose.
 */
import * as dm from './detmath.ts';

/** The complete generator state: four unsigned 32-bit integers, not all zero. */
export type RngState = number[];

const TWO_POW_32 = 4294967296;

/** splitmix32's output function (also a good 32-bit integer hash). */
function mix32(x: number): number {
  let z = x | 0;
  z = Math.imul(z ^ (z >>> 16), 0x21f0aaad);
  z = Math.imul(z ^ (z >>> 15), 0x735a2d97);
  return (z ^ (z >>> 15)) >>> 0;
}

/** Golden-ratio increment of splitmix32. */
const GOLDEN = 0x9e3779b9;

/** FNV-1a over UTF-16 code units: turns a string label into 32 bits. */
function hashString(s: string): number {
  let h = 0x811c9dc5;
  for (let i = 0; i < s.length; i++) h = Math.imul(h ^ s.charCodeAt(i), 0x01000193);
  return h >>> 0;
}

function checkSeed(seed: number, what: string): number {
  if (!Number.isSafeInteger(seed)) throw new RangeError(`${what} must be an integer, got ${seed}`);
  return seed >>> 0; // taken modulo 2^32; negative seeds are fine
}

function labelBits(label: number | string): number {
  return typeof label === 'string' ? hashString(label) : checkSeed(label, 'label');
}

/**
 * A new 32-bit seed derived from `seed` and `k` (e.g. the k-th episode's seed). Pure: the
 * same (seed, k) always gives the same result; neighbouring k give unrelated seeds.
 */
export function deriveSeed(seed: number, k: number | string): number {
  const s = checkSeed(seed, 'seed');
  return mix32((mix32(s + GOLDEN) ^ labelBits(k)) + Math.imul(GOLDEN, 2));
}

export class Rng {
  // Private so the state can change only through the generator; getState() copies it.
  private readonly s: Uint32Array;

  /** Use `createRng(seed)` or `restoreRng(state)` instead. */
  private constructor(s: Uint32Array) {
    this.s = s;
  }

  /** @internal Built from already-checked words. */
  static fromWords(words: ArrayLike<number>): Rng {
    return new Rng(Uint32Array.from(words));
  }

  /** Next raw output: a uniform unsigned 32-bit integer. */
  nextUint32(): number {
    const s = this.s;
    const result = Math.imul(rotl(Math.imul(s[1], 5), 7), 9) >>> 0;
    const t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 11);
    return result;
  }

  /** Uniform in [0, 1), multiples of 2^-32. */
  next(): number {
    return this.nextUint32() / TWO_POW_32;
  }

  /** Uniform in [low, high). */
  uniform(low: number, high: number): number {
    return low + (high - low) * this.next();
  }

  /**
   * Uniform integer in 0..n-1, n an integer in 1..2^32. Rejection sampling: draws that fall
   * in the last, incomplete block of n values are redrawn, so there is no modulo bias.
   */
  int(n: number): number {
    if (!Number.isInteger(n) || n < 1 || n > TWO_POW_32) {
      throw new RangeError(`int(n): n must be an integer in 1..2^32, got ${n}`);
    }
    const limit = TWO_POW_32 - (TWO_POW_32 % n);
    for (;;) {
      const x = this.nextUint32();
      if (x < limit) return x % n;
    }
  }

  /**
   * Standard normal N(0, 1) by Box–Muller. Uses two uniforms per value and discards the
   * second (sine) value on purpose: caching it would add hidden state to save.
   */
  normal(): number {
    const u1 = 1 - this.next(); // in (0, 1]: log is finite
    const u2 = this.next();
    return Math.sqrt(-2 * dm.log(u1)) * dm.cos(2 * Math.PI * u2);
  }

  /** A copy of the full state, as plain numbers (JSON-safe). */
  getState(): RngState {
    return Array.from(this.s);
  }

  /** An independent copy that continues this exact sequence. */
  clone(): Rng {
    return Rng.fromWords(this.s);
  }

  /**
   * A new generator seeded from this one's current state and `label`. Does not advance this
   * generator: the same state and label always give the same child, different labels give
   * unrelated children (e.g. `rng.fork('es')`, `rng.fork(episode)`).
   */
  fork(label: number | string): Rng {
    const s = this.s;
    const h = mix32(s[0] ^ mix32(s[1] ^ mix32(s[2] ^ mix32(s[3] ^ GOLDEN))));
    return createRng(deriveSeed(h, label));
  }
}

function rotl(x: number, k: number): number {
  return (x << k) | (x >>> (32 - k));
}

/** A generator from a 32-bit integer seed (taken modulo 2^32). */
export function createRng(seed: number): Rng {
  let z = checkSeed(seed, 'seed');
  const words: number[] = [];
  for (let i = 0; i < 4; i++) {
    z = (z + GOLDEN) >>> 0;
    words.push(mix32(z));
  }
  // mix32 is a bijection and the four inputs differ, so at most one word is 0: never the
  // all-zero state, which is a fixed point of xoshiro.
  return Rng.fromWords(words);
}

/** Checks a saved state; returns a readable reason, or null when it is valid. */
export function checkRngState(state: unknown): string | null {
  if (!Array.isArray(state) || state.length !== 4) return 'rng state must be an array of 4 numbers';
  for (const w of state) {
    if (typeof w !== 'number' || !Number.isInteger(w) || w < 0 || w >= TWO_POW_32) {
      return `rng state words must be integers in 0..2^32-1, got ${String(w)}`;
    }
  }
  if (state.every((w) => w === 0)) return 'rng state must not be all zero';
  return null;
}

/** A generator that continues from a state saved with `getState()`. Throws if invalid. */
export function restoreRng(state: RngState): Rng {
  const problem = checkRngState(state);
  if (problem) throw new RangeError(problem);
  return Rng.fromWords(state);
}
