/** Plain-text tables for the bench's output. */

export interface Table {
  title: string;
  header: string[];
  rows: string[][];
  notes?: string[];
}

/** Display width: every character here (✓ ✗ – × ÷ µ) is one column wide. */
const width = (s: string) => [...s].length;

export function renderTable(t: Table): string {
  const cols = t.header.length;
  const w = Array.from({ length: cols }, (_, c) => Math.max(width(t.header[c]), ...t.rows.map((r) => width(r[c] ?? ''))));
  const line = (cells: string[]) => cells.map((cell, c) => (c === 0 ? cell.padEnd(w[c] + cell.length - width(cell)) : cell.padStart(w[c] + cell.length - width(cell)))).join('  ');
  const out = [t.title, line(t.header), w.map((n) => '-'.repeat(n)).join('  '), ...t.rows.map(line)];
  for (const n of t.notes ?? []) out.push(`  ${n}`);
  return out.join('\n');
}
