import { describe, expect, it } from 'vitest';
import { MAX_PROGRESS_TEXT, MAX_VIEW_MESSAGE_LENGTH, newViewSource, parseViewMessage } from '../../src/core/view-message.ts';

describe('view messages', () => {
  const best = { kind: 'best', generation: 3, fitness: 1.25, genome: 'genome=AQ', summary: { generation: 3, best: 1.25, mean: 0.5, sigma: 0.1 } };

  it('read the same from an object (BroadcastChannel) and from JSON (WebSocket)', () => {
    expect(parseViewMessage(best)).toEqual({ ok: true, value: best });
    expect(parseViewMessage(JSON.stringify(best))).toEqual({ ok: true, value: best });
    expect(parseViewMessage({ kind: 'hello' })).toEqual({ ok: true, value: { kind: 'hello' } });
    expect(parseViewMessage('{"kind":"end","reasons":["done",3]}')).toEqual({ ok: true, value: { kind: 'end', reasons: ['done'] } });
    expect(parseViewMessage('{"kind":"progress","text":"start 1 of 3"}')).toEqual({ ok: true, value: { kind: 'progress', text: 'start 1 of 3' } });
  });

  it('keep the app page that signed them, and an end that says the page is gone', () => {
    expect(parseViewMessage({ ...best, source: '0123abcd' })).toEqual({ ok: true, value: { ...best, source: '0123abcd' } });
    expect(parseViewMessage({ kind: 'hello', source: 'ab' })).toEqual({ ok: true, value: { kind: 'hello', source: 'ab' } });
    expect(parseViewMessage(JSON.stringify({ kind: 'end', reasons: ['closed'], source: 'ab', gone: true }))).toEqual({ ok: true, value: { kind: 'end', reasons: ['closed'], source: 'ab', gone: true } });
    expect(parseViewMessage({ kind: 'end', reasons: [], gone: 'yes' })).toEqual({ ok: true, value: { kind: 'end', reasons: [] } });
    for (const source of [3, '', 'x'.repeat(65)]) expect(parseViewMessage({ kind: 'hello', source })).toEqual({ ok: false, error: 'a message has a malformed source' });
    expect(newViewSource()).toMatch(/^[0-9a-f]{16}$/);
    expect(newViewSource()).not.toBe(newViewSource());
  });

  it('keep where a genome shown outside a run came from, cut to the length a view shows', () => {
    const shared = { kind: 'best', generation: -1, fitness: 2, genome: 'genome=AQ', from: 'the run file “x.json”' };
    expect(parseViewMessage(shared)).toEqual({ ok: true, value: shared });
    const long = parseViewMessage({ ...shared, from: 'y'.repeat(MAX_PROGRESS_TEXT + 9) });
    expect(long.ok && long.value.kind === 'best' && long.value.from).toBe('y'.repeat(MAX_PROGRESS_TEXT));
    for (const from of [3, '', null]) expect(parseViewMessage({ ...shared, from })).toEqual({ ok: true, value: { kind: 'best', generation: -1, fitness: 2, genome: 'genome=AQ' } });
  });

  it('cut a progress text to the length a view shows', () => {
    const r = parseViewMessage({ kind: 'progress', text: 'x'.repeat(MAX_PROGRESS_TEXT + 50) });
    expect(r.ok && r.value.kind === 'progress' && r.value.text.length).toBe(MAX_PROGRESS_TEXT);
  });

  it('turn the nulls JSON writes for NaN back into NaN', () => {
    const r = parseViewMessage(JSON.stringify({ ...best, summary: { ...best.summary, mean: NaN } }));
    expect(r.ok && r.value.kind === 'best' && r.value.summary?.mean).toBeNaN();
  });

  it('say why a message is dropped, and never throw', () => {
    const bad: [unknown, RegExp][] = [
      ['not json', /not JSON/],
      ['x'.repeat(MAX_VIEW_MESSAGE_LENGTH + 1), /too long/],
      [null, /not an object/],
      [42, /not an object/],
      [{ kind: 'best', generation: 1.5, fitness: 1, genome: '' }, /generation/],
      [{ kind: 'best', generation: 1, fitness: '1', genome: '' }, /fitness/],
      [{ kind: 'best', generation: 1, fitness: 1 }, /genome/],
      [{ ...best, summary: { generation: 1 } }, /summary/],
      [{ kind: 'progress', text: 3 }, /progress message has no text/],
      [{ kind: '<script>' }, /unknown message kind/],
    ];
    for (const [data, why] of bad) {
      const r = parseViewMessage(data);
      expect(r.ok).toBe(false);
      if (!r.ok) expect(r.error).toMatch(why);
    }
  });
});
