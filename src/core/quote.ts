/**
 * A value from outside (a flag, an address, a file, an attribute) as a message quotes it back:
 * text JSON-quoted, so control characters show, and cut short, so a long one cannot flood the
 * message; a number as written (JSON would write Infinity as null).
 */

/** Longest piece of a value quoted back. */
const QUOTE_LENGTH = 40;

/** Text cut to `QUOTE_LENGTH` characters, with an ellipsis where it was longer. */
export function cut(text: string): string {
  return text.length > QUOTE_LENGTH ? `${text.slice(0, QUOTE_LENGTH)}…` : text;
}

export function quote(value: unknown): string {
  if (typeof value === 'number') return String(value);
  if (typeof value === 'string') return JSON.stringify(cut(value));
  return cut(JSON.stringify(value) ?? String(value));
}
