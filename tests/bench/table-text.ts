/**
 * The benches' printed tables, read back by their smoke tests: the rows under the header that
 * starts with `header[0]` and names every column, each split on runs of 2+ spaces.
 */
import { expect } from 'vitest';

export function table(stdout: string, header: string[]): string[][] {
  const lines = stdout.split('\n');
  const at = lines.findIndex((l) => l.startsWith(header[0]) && header.every((h) => l.includes(h)));
  expect(at, `a table with the columns ${header.join(' | ')}`).toBeGreaterThanOrEqual(0);
  expect(lines[at].trim().split(/\s{2,}/)).toEqual(header);
  const rows: string[][] = [];
  for (let i = at + 2; i < lines.length && lines[i].trim() !== '' && !lines[i].startsWith('  '); i++) rows.push(lines[i].trim().split(/\s{2,}/));
  return rows;
}
