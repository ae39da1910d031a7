/**
 * Elementary functions computed with +, −, ×, ÷ and exact bit operations only, so that they
 * give the same bits in every JavaScript engine. `Math.exp`, `Math.log`, `Math.sin`,
 * `Math.atan2` … are not specified to the bit, and do differ: Node 20 and Chromium 156 disagree
 * in the last bit for about 10 % of `Math.exp` arguments and 24 % of `Math.atan2` ones. An
 * episode computed in a worker under Node must replay bit for bit in any browser (a shared
 * link, a run file), so the controller and the fitness use these instead. MuJoCo itself is
 * WebAssembly, whose arithmetic is exact IEEE 754 everywhere, with its own libm compiled in.
 *
 * The algorithms are fdlibm's (Sun Microsystems, 1993; the reference of most libms): the same
 * reductions and minimax polynomials, accurate to about 1 ulp.
 */

const buffer = new DataView(new ArrayBuffer(8));
/** A double and its two 32-bit halves, for `log`'s bit work: cheaper than a DataView per call. */
const F64 = new Float64Array(1);
const U32 = new Uint32Array(F64.buffer);
/** Index of the high half (sign, exponent, top of the mantissa) in U32: 1 on little-endian machines. */
const HI = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1 ? 1 : 0;

/** 2^k for the integers k in [−1022, 1023], built bit by bit once: a lookup is cheaper than a DataView. */
const POW2 = new Float64Array(2046);
for (let k = -1022; k <= 1023; k++) {
  buffer.setUint32(0, (k + 1023) << 20);
  buffer.setUint32(4, 0);
  POW2[k + 1022] = buffer.getFloat64(0);
}
const pow2 = (k: number) => POW2[k + 1022];

const LN2_HI = 6.93147180369123816490e-1;
const LN2_LO = 1.90821492927058770002e-10;
const INV_LN2 = 1.44269504088896338700;
const P1 = 1.66666666666666019037e-1;
const P2 = -2.77777777770155933842e-3;
const P3 = 6.61375632143793436117e-5;
const P4 = -1.65339022054652515390e-6;
const P5 = 4.13813679705723846039e-8;

/** e^x. */
export function exp(x: number): number {
  // The common range here, the rest out of line: small enough for V8 to inline into the
  // controller's loops (the eligibility test's free run got 1.2× faster). Same operations, same bits.
  if (!(x > -708 && x < 709)) return expOutside(x);
  if (x > -3.725290298461914e-9 && x < 3.725290298461914e-9) return 1 + x;
  // x = k ln2 + r, |r| ≤ ln2 / 2; here −1021 ≤ k ≤ 1023, so 2^k is normal.
  const k = Math.round(x * INV_LN2);
  return expReduced(x, k) * POW2[k + 1022];
}

/** e^r · 2^−k for x = k ln2 + r. */
function expReduced(x: number, k: number): number {
  const hi = x - k * LN2_HI;
  const lo = k * LN2_LO;
  const r = hi - lo;
  const t = r * r;
  const c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  return 1 - (lo - (r * c) / (2 - c) - hi);
}

/** e^x beyond (−708, 709): NaN, overflow, underflow and subnormal results. */
function expOutside(x: number): number {
  if (x !== x) return NaN;
  if (x > 709.782712893383973096) return Infinity;
  if (x < -745.13321910194110842) return 0;
  const k = Math.round(x * INV_LN2);
  const y = expReduced(x, k);
  if (k >= -1021) return k === 1024 ? y * 2 * pow2(1023) : y * pow2(k);
  return y * pow2(k + 1000) * pow2(-1000); // subnormal result
}

/**
 * e^x[i] into out[i] for i < n (out may be x): `exp`'s operations, so its bits. The controller's
 * kernels work on arrays because a double that crosses a call V8 did not inline is boxed, 16
 * bytes allocated per call, and in a controller step V8's inlining budget runs out before every
 * call is inlined (the biped's network allocated 114 bytes a step so). An array crosses a call
 * as it is, and this body calls nothing in the common range, inlined or not.
 */
export function expArray(x: Float64Array, out: Float64Array, n: number): void {
  for (let i = 0; i < n; i++) {
    const v = x[i];
    if (!(v > -708 && v < 709) || (v > -3.725290298461914e-9 && v < 3.725290298461914e-9)) {
      out[i] = exp(v);
      continue;
    }
    const k = Math.round(v * INV_LN2);
    // expReduced, inline.
    const hi = v - k * LN2_HI;
    const lo = k * LN2_LO;
    const r = hi - lo;
    const t = r * r;
    const c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
    out[i] = (1 - (lo - (r * c) / (2 - c) - hi)) * POW2[k + 1022];
  }
}

/** σ(x[i]) into out[i] for i < n (out may be x): `sigmoid`, bit for bit, without boxing (`expArray`). */
export function sigmoidArray(x: Float64Array, out: Float64Array, n: number): void {
  for (let i = 0; i < n; i++) out[i] = -x[i];
  expArray(out, out, n);
  for (let i = 0; i < n; i++) out[i] = 1 / (1 + out[i]);
}

/** e^2|x| for `tanhArray`, grown on demand. */
let tanhScratch = new Float64Array(16);

/** tanh x[i] into out[i] for i < n (out may be x): `tanh`, bit for bit, without boxing (`expArray`). */
export function tanhArray(x: Float64Array, out: Float64Array, n: number): void {
  if (tanhScratch.length < n) tanhScratch = new Float64Array(n);
  const e = tanhScratch;
  for (let i = 0; i < n; i++) {
    const v = x[i];
    e[i] = 2 * (v < 0 ? -v : v);
  }
  expArray(e, e, n);
  for (let i = 0; i < n; i++) {
    const v = x[i];
    const a = v < 0 ? -v : v;
    if (v !== v) out[i] = NaN;
    else if (a > 22) out[i] = v < 0 ? -1 : 1;
    else if (a < 1e-8) out[i] = v;
    else {
      const em1 = e[i] - 1;
      const t = em1 / (em1 + 2);
      out[i] = v < 0 ? -t : t;
    }
  }
}

const LG1 = 6.666666666666735130e-1;
const LG2 = 3.999999999940941908e-1;
const LG3 = 2.857142874366239149e-1;
const LG4 = 2.222219843214978396e-1;
const LG5 = 1.818357216161805012e-1;
const LG6 = 1.531383769920937332e-1;
const LG7 = 1.479819860511658591e-1;

/** ln x. */
export function log(x: number): number {
  if (!(x >= 2.2250738585072014e-308 && x < Infinity)) return logOutside(x);
  return logNormal(x, 0);
}

/** ln x for the rest: NaN, negative, zero, infinite and subnormal x. */
function logOutside(x: number): number {
  if (x !== x || x < 0) return NaN;
  if (x === 0) return -Infinity;
  if (x === Infinity) return Infinity;
  return logNormal(x * 18014398509481984, -54); // 2^54: subnormal to normal
}

/** ln(x · 2^k) for a normal x. */
function logNormal(x: number, k: number): number {
  F64[0] = x;
  let hx = U32[HI];
  k += (hx >>> 20) - 1023;
  hx &= 0x000fffff;
  // Normalise x to [√2/2, √2): m = 1 + f.
  const i = (hx + 0x95f64) & 0x100000;
  U32[HI] = hx | (i ^ 0x3ff00000);
  k += i >>> 20;
  const f = F64[0] - 1;
  const s = f / (2 + f);
  const z = s * s;
  const w = z * z;
  const t1 = w * (LG2 + w * (LG4 + w * LG6));
  const t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
  const R = t2 + t1;
  const hfsq = 0.5 * f * f;
  return k * LN2_HI - (hfsq - (s * (hfsq + R) + k * LN2_LO) - f);
}

/** ln(1 + x), accurate for small x too. */
export function log1p(x: number): number {
  const u = 1 + x;
  if (u === 1) return x;
  if (!(u > 0) || u === Infinity) return log(u);
  // log(u) is log(1 + x) up to the rounding of u; correct it to first order.
  return log(u) + (x - (u - 1)) / u;
}

/**
 * tanh x as (e^2|x| − 1)/(e^2|x| + 1). Near 0 the subtraction costs relative accuracy (about
 * 1e-16 / |x|, 5e-13 at |x| = 1e-4), which a controller output does not notice; its bits are
 * what matters, and they are the same everywhere.
 */
export function tanh(x: number): number {
  if (x !== x) return NaN;
  const a = x < 0 ? -x : x;
  if (a > 22) return x < 0 ? -1 : 1;
  if (a < 1e-8) return x;
  const em1 = exp(2 * a) - 1;
  const t = em1 / (em1 + 2);
  return x < 0 ? -t : t;
}

/** 1 / (1 + e^−x). */
export function sigmoid(x: number): number {
  return 1 / (1 + exp(-x));
}

// π/2 in three parts for Cody–Waite reduction (fdlibm's pio2_1, pio2_2, pio2_3 and their tails).
const PIO2_1 = 1.57079632673412561417e0;
const PIO2_1T = 6.07710050650619224932e-11;
const PIO2_2 = 6.07710050630396597660e-11;
const PIO2_2T = 2.02226624879595063154e-21;
const INV_PIO2 = 6.36619772367581382433e-1;

/** x − n π/2 as hi + lo, with n; for |x| up to about 2^20 π/2 (beyond, precision degrades, bits stay fixed). */
function reduce(x: number): { n: number; hi: number; lo: number } {
  const n = Math.round(x * INV_PIO2);
  let r = x - n * PIO2_1;
  let w = n * PIO2_1T;
  let hi = r - w;
  // A second step where cancellation was severe.
  const t = r;
  w = n * PIO2_2;
  r = t - w;
  w = n * PIO2_2T - (t - r - w);
  hi = r - w;
  const lo = r - hi - w;
  return { n, hi, lo };
}

const S1 = -1.66666666666666324348e-1;
const S2 = 8.33333333332248946124e-3;
const S3 = -1.98412698298579493134e-4;
const S4 = 2.75573137070700676789e-6;
const S5 = -2.50507602534068634195e-8;
const S6 = 1.58969099521155010221e-10;

function kernelSin(x: number, y: number): number {
  const z = x * x;
  const v = z * x;
  const r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  return x - (z * (0.5 * y - v * r) - y - v * S1);
}

const C1 = 4.16666666666666019037e-2;
const C2 = -1.38888888888741095749e-3;
const C3 = 2.48015872894767294178e-5;
const C4 = -2.75573143513906633035e-7;
const C5 = 2.08757232129817482790e-9;
const C6 = -1.13596475577881948265e-11;

function kernelCos(x: number, y: number): number {
  const z = x * x;
  const r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const hz = 0.5 * z;
  const w = 1 - hz;
  return w + (1 - w - hz + (z * r - x * y));
}

export function sin(x: number): number {
  if (!Number.isFinite(x)) return NaN;
  if (x > -0.7853981633974483 && x < 0.7853981633974483) return kernelSin(x, 0);
  const { n, hi, lo } = reduce(x);
  switch (n & 3) {
    case 0: return kernelSin(hi, lo);
    case 1: return kernelCos(hi, lo);
    case 2: return -kernelSin(hi, lo);
    default: return -kernelCos(hi, lo);
  }
}

export function cos(x: number): number {
  if (!Number.isFinite(x)) return NaN;
  if (x > -0.7853981633974483 && x < 0.7853981633974483) return kernelCos(x, 0);
  const { n, hi, lo } = reduce(x);
  switch (n & 3) {
    case 0: return kernelCos(hi, lo);
    case 1: return -kernelSin(hi, lo);
    case 2: return -kernelCos(hi, lo);
    default: return kernelSin(hi, lo);
  }
}

const ATAN_HI = [4.63647609000806093515e-1, 7.85398163397448278999e-1, 9.82793723247329054082e-1, 1.57079632679489655800e0];
const ATAN_LO = [2.26987774529616870924e-17, 3.06161699786838301793e-17, 1.39033110312309984516e-17, 6.12323399573676603587e-17];
const AT = [
  3.33333333333329318027e-1, -1.99999999998764832476e-1, 1.42857142725034663711e-1, -1.11111104054623557880e-1, 9.09088713343650656196e-2,
  -7.69187620504482999495e-2, 6.66107313738753120669e-2, -5.83357013379057348645e-2, 4.97687799461593236017e-2, -3.65315727442169155270e-2,
  1.62858201153657823623e-2,
];

export function atan(x: number): number {
  if (x !== x) return NaN;
  const negative = x < 0;
  let a = negative ? -x : x;
  if (a > 7.0e18) return negative ? -ATAN_HI[3] - ATAN_LO[3] : ATAN_HI[3] + ATAN_LO[3];
  if (a < 7.450580596923828e-9) return x; // 2^-27: atan x = x to the last bit (and −0 stays −0)
  let id = -1;
  if (a >= 0.4375) {
    if (a < 1.1875) {
      if (a < 0.6875) {
        id = 0;
        a = (2 * a - 1) / (2 + a);
      } else {
        id = 1;
        a = (a - 1) / (a + 1);
      }
    } else if (a < 2.4375) {
      id = 2;
      a = (a - 1.5) / (1 + 1.5 * a);
    } else {
      id = 3;
      a = -1 / a;
    }
  }
  const z = a * a;
  const w = z * z;
  const s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
  const s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
  const r = id < 0 ? a - a * (s1 + s2) : ATAN_HI[id] - (a * (s1 + s2) - ATAN_LO[id] - a);
  return negative ? -r : r;
}

const PI = 3.1415926535897931160e0;
const PI_LO = 1.2246467991473532e-16; // fdlibm's pi_lo, 1.2246467991473531772e-16, written as the double it rounds to

/** The angle of (x, y), in (−π, π]. */
export function atan2(y: number, x: number): number {
  if (x !== x || y !== y) return NaN;
  if (y === 0) return x > 0 || Object.is(x, 0) ? y : Object.is(y, -0) ? -PI : PI;
  if (x === 0) return y > 0 ? PI / 2 : -PI / 2;
  if (!Number.isFinite(x) || !Number.isFinite(y)) {
    if (!Number.isFinite(x) && !Number.isFinite(y)) {
      const q = x > 0 ? PI / 4 : (3 * PI) / 4;
      return y > 0 ? q : -q;
    }
    if (!Number.isFinite(y)) return y > 0 ? PI / 2 : -PI / 2;
    return x > 0 ? (y > 0 ? 0 : -0) : y > 0 ? PI : -PI;
  }
  const t = atan(Math.abs(y / x));
  if (x > 0) return y > 0 ? t : -t;
  const r = PI - (t - PI_LO);
  return y > 0 ? r : -r;
}

/** √(x² + y²) without Math.hypot, whose rounding is not specified (√ itself is exact IEEE). */
export function hypot3(x: number, y: number, z: number): number {
  return Math.sqrt(x * x + y * y + z * z);
}
