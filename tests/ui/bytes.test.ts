import { describe, expect, it } from 'vitest';
import { formatBytes } from '../../src/ui/bytes.ts';

describe('formatBytes', () => {
  it('gives three significant digits in powers of 1000', () => {
    expect(formatBytes(0)).toBe('0 B');
    expect(formatBytes(999)).toBe('999 B');
    expect(formatBytes(1000)).toBe('1 kB');
    expect(formatBytes(123_456)).toBe('123 kB');
    expect(formatBytes(1_234_567)).toBe('1.23 MB');
    expect(formatBytes(999_999)).toBe('1 MB');
    expect(formatBytes(10_737_418_240)).toBe('10.7 GB');
    expect(formatBytes(-5)).toBe('0 B');
  });
});
