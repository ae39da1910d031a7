import { describe, expect, it } from 'vitest';
import { etaSeconds, generationsDone, runPlan, whereText } from '../../src/cli/progress.ts';

const plan = runPlan({ evolution: { starts: 3, startsGenerations: 50, maxGenerations: 1000 } as never });

describe('evolve progress', () => {
  it('counts the competing starts in the run: three starts to generation 50, then the kept one to 1000', () => {
    expect(plan).toEqual({ starts: 3, until: 50, max: 1000 });
    expect(generationsDone(plan, { generation: 0, start: 0 })).toEqual({ done: 1, total: 3 * 51 + 950 });
    expect(generationsDone(plan, { generation: 50, start: 2 })).toEqual({ done: 153, total: 1103 });
    expect(generationsDone(plan, { generation: 51 })).toEqual({ done: 154, total: 1103 });
    expect(generationsDone(plan, { generation: 1000 })).toEqual({ done: 1103, total: 1103 });
    // The starts stopped early (an abort at generation 20 of the last): the kept run's first report does not count back.
    expect(generationsDone(plan, { generation: 20 }).done).toBe(153);
    expect(whereText(plan, { generation: 5, start: 1 })).toBe('start 2/3 · gen 5/50');
    expect(whereText(plan, { generation: 60 })).toBe('gen 60/1000');
  });

  it("gives the whole run's time left at its pace: not each start's generations against the run's wall time", () => {
    // Start 2's first generation after 51 s for 51 generations: 1 s each, 1103 − 52 to go.
    expect(etaSeconds(plan, { generation: 0, start: 1, wallSeconds: 52 })).toBeCloseTo(1103 - 52, 9);
    // After the starts, at generation 100 (153 + 50 done) after 203 s.
    expect(etaSeconds(plan, { generation: 100, wallSeconds: 203 })).toBeCloseTo(1103 - 203, 9);
    expect(etaSeconds(plan, { generation: 1000, wallSeconds: 1103 })).toBe(0);
    expect(etaSeconds(plan, { generation: 0, start: 0, wallSeconds: 2 })).toBeNaN();
  });

  it('is the plain count for a single start', () => {
    const single = runPlan({ evolution: { starts: 1, startsGenerations: 50, maxGenerations: 200 } as never });
    expect(generationsDone(single, { generation: 10 })).toEqual({ done: 11, total: 201 });
    expect(whereText(single, { generation: 10 })).toBe('gen 10/200');
    // Fewer generations than the starts compete for: they stop at the run's end.
    expect(runPlan({ evolution: { starts: 3, startsGenerations: 50, maxGenerations: 2 } as never })).toEqual({ starts: 3, until: 2, max: 2 });
  });
});
