/**
 * What a render view hears from a run: the app's page over a BroadcastChannel (a second window
 * or tab), or `evogait evolve --serve` over a WebSocket. The genome travels as its genome-URL
 * fragment (src/core/genome-url.ts), which carries the episode settings and a checksum, so a
 * view replays exactly what was evaluated and checks it as it would a share link.
 *
 * Several app pages may run at once in one browser, and all post on the one channel: each
 * signs its messages with its `source`, and a view follows one page (see view-page.ts).
 *
 * Reading a message never throws: it gives the message or a reason a person can read.
 */
import { MAX_FRAGMENT_LENGTH } from './genome-url.ts';
import type { Result } from './settings.ts';

/** The BroadcastChannel name the app and its view windows share. */
export const VIEW_CHANNEL = 'evogait-view';
/** Longest message text a view reads (a fragment plus a little): anything longer is refused unread. */
export const MAX_VIEW_MESSAGE_LENGTH = MAX_FRAGMENT_LENGTH + 4096;

export interface GenerationSummary {
  generation: number;
  best: number;
  mean: number;
  sigma: number;
}

/** The app page that sent a message (none from `evolve --serve`, which is one run). */
interface Signed {
  source?: string;
}

/** The longest `source` read; an app page's is 16 hex digits (`newViewSource`). */
const MAX_SOURCE_LENGTH = 64;

/** The best so far; `summary` is the generation it was found after (none for a shared link). */
export interface BestMessage extends Signed {
  kind: 'best';
  generation: number;
  fitness: number;
  /** `genome=…` as in a share link. */
  genome: string;
  summary?: GenerationSummary;
  /** Where a genome shown outside a run came from, as the app names it: "the link", "the run file “x.json”". */
  from?: string;
}

/** A view that opens asks for the current best: of the app page `source` only, if it names one. */
export interface HelloMessage {
  kind: 'hello';
  source?: string;
}

/** The run stopped; `reasons` say why. `gone`: the app page itself closed, and will send no more. */
export interface EndMessage extends Signed {
  kind: 'end';
  reasons: string[];
  gone?: boolean;
}

/**
 * Work before there is a best to show, in words: the competing starts of a run with `starts` > 1
 * (`evolve --serve` keeps only the kept start's generations, once the starts are decided).
 */
export interface ProgressMessage extends Signed {
  kind: 'progress';
  text: string;
}

export type ViewMessage = BestMessage | HelloMessage | EndMessage | ProgressMessage;

/** The longest progress text a view shows, and the longest name of where a genome came from. */
export const MAX_PROGRESS_TEXT = 200;

const isNumber = (x: unknown): x is number => typeof x === 'number';
/** JSON writes NaN and infinities as null: they come back as NaN. */
const numberOrNaN = (x: unknown): number | undefined => (x === null ? NaN : isNumber(x) ? x : undefined);

/** A fresh app page's `source`: random, so that two pages (or two loads of one) never share it. */
export function newViewSource(): string {
  const bytes = crypto.getRandomValues(new Uint8Array(8));
  return Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join('');
}

/** Reads a message: an object (BroadcastChannel) or its JSON text (WebSocket). */
export function parseViewMessage(data: unknown): Result<ViewMessage> {
  let value = data;
  if (typeof data === 'string') {
    if (data.length > MAX_VIEW_MESSAGE_LENGTH) return { ok: false, error: `a message of ${data.length} characters is too long (at most ${MAX_VIEW_MESSAGE_LENGTH})` };
    try {
      value = JSON.parse(data);
    } catch {
      return { ok: false, error: 'a message is not JSON' };
    }
  }
  if (typeof value !== 'object' || value === null) return { ok: false, error: 'a message is not an object' };
  const m = value as Record<string, unknown>;
  const source = m.source;
  if (source !== undefined && (typeof source !== 'string' || source.length === 0 || source.length > MAX_SOURCE_LENGTH)) return { ok: false, error: 'a message has a malformed source' };
  const signed = source === undefined ? {} : { source };
  switch (m.kind) {
    case 'hello':
      return { ok: true, value: { kind: 'hello', ...signed } };
    case 'end': {
      const reasons = Array.isArray(m.reasons) ? m.reasons.filter((r): r is string => typeof r === 'string').slice(0, 16) : [];
      return { ok: true, value: { kind: 'end', reasons, ...signed, ...(m.gone === true ? { gone: true } : {}) } };
    }
    case 'progress':
      if (typeof m.text !== 'string') return { ok: false, error: 'a progress message has no text' };
      return { ok: true, value: { kind: 'progress', text: m.text.slice(0, MAX_PROGRESS_TEXT), ...signed } };
    case 'best': {
      const generation = m.generation;
      const fitness = numberOrNaN(m.fitness);
      if (!isNumber(generation) || !Number.isInteger(generation) || generation < -1) return { ok: false, error: 'a best message has no valid generation' };
      if (fitness === undefined) return { ok: false, error: 'a best message has no fitness' };
      if (typeof m.genome !== 'string' || m.genome.length > MAX_FRAGMENT_LENGTH + 8) return { ok: false, error: 'a best message has no genome fragment' };
      const out: BestMessage = { kind: 'best', generation, fitness, genome: m.genome, ...signed };
      if (typeof m.from === 'string' && m.from.length > 0) out.from = m.from.slice(0, MAX_PROGRESS_TEXT);
      if (m.summary !== undefined) {
        const s = m.summary as Record<string, unknown> | null;
        const fields = s && typeof s === 'object' ? [s.generation, s.best, s.mean, s.sigma].map(numberOrNaN) : [];
        if (fields.length !== 4 || fields.some((f) => f === undefined)) return { ok: false, error: 'a best message has a malformed generation summary' };
        const [g, best, mean, sigma] = fields as number[];
        out.summary = { generation: g, best, mean, sigma };
      }
      return { ok: true, value: out };
    }
    default:
      return { ok: false, error: `unknown message kind ${JSON.stringify(String(m.kind)).slice(0, 40)}` };
  }
}
