/** bench/results.json: one section per bench command ("node", "browser"), each rewritten whole by its command. */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname } from 'node:path';

export function writeSection(path: string, section: 'node' | 'browser', value: unknown): void {
  let doc: Record<string, unknown> = {};
  if (existsSync(path)) {
    try {
      const old = JSON.parse(readFileSync(path, 'utf8')) as unknown;
      if (old && typeof old === 'object' && !Array.isArray(old)) doc = old as Record<string, unknown>;
    } catch {
      // An unreadable file is replaced.
    }
  }
  doc.format = 'evogait-bench';
  doc[section] = value;
  mkdirSync(dirname(path), { recursive: true });
  writeFileSync(path, `${JSON.stringify(doc, null, 2)}\n`);
}
