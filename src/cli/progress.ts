/** The evolve command's progress: a bar on a terminal, one line per generation elsewhere. */
import cliProgress from 'cli-progress';
import type { Progress } from '../evaluate/evolution.ts';
import type { Settings } from '../core/settings.ts';

/**
 * The generations a run evaluates, in the order it does: with `starts` > 1 each start's 0 …
 * `until` (they compete to there), then the kept start's from `until` + 1 to `max`.
 */
export interface RunPlan {
  starts: number;
  until: number;
  max: number;
}

export function runPlan({ evolution }: Pick<Settings, 'evolution'>): RunPlan {
  const { starts, startsGenerations, maxGenerations } = evolution;
  // A single start is its own generation 0, then the run from there.
  return { starts: Math.max(1, starts), until: starts > 1 ? Math.min(startsGenerations, maxGenerations) : 0, max: maxGenerations };
}

/** How many of the plan's generations are done once `p` is, and how many there are in all. */
export function generationsDone(plan: RunPlan, p: Pick<Progress, 'generation' | 'start'>): { done: number; total: number } {
  const perStart = plan.until + 1;
  const total = plan.starts * perStart + (plan.max - plan.until);
  // (Starts that ended early, at an abort or a cap, count as whole: the count never goes back.)
  const done = p.start !== undefined ? p.start * perStart + p.generation + 1 : plan.starts * perStart + Math.max(0, p.generation - plan.until);
  return { done, total };
}

/** Seconds left at the pace so far (the run's wall time covers every start), or NaN before there is a pace. */
export function etaSeconds(plan: RunPlan, p: Pick<Progress, 'generation' | 'start' | 'wallSeconds'>): number {
  const { done, total } = generationsDone(plan, p);
  // Generation 0 of the first start has no pace yet: its time is the workers' start as much as the work.
  return done > 1 ? ((total - done) * p.wallSeconds) / done : NaN;
}

/** Where the run is: "start 2/3 · gen 5/50" while starts compete, then "gen 60/1000". */
export function whereText(plan: RunPlan, p: Pick<Progress, 'generation' | 'start'>): string {
  return p.start !== undefined ? `start ${p.start + 1}/${plan.starts} · gen ${p.generation}/${plan.until}` : `gen ${p.generation}/${plan.max}`;
}

export function progressReporter(plan: RunPlan, enabled: boolean) {
  if (!enabled) return { update: (_p: Progress) => {}, stop: () => {} };
  const tty = Boolean(process.stderr.isTTY);
  const bar = tty
    ? new cliProgress.SingleBar({
        // The bar counts every generation to be evaluated, the starts' included, so its ETA is the whole run's.
        format: '{where} |{bar}| best {best} · mean {mean} · σ {sigma} · {rate} eval/s · ETA {eta_formatted}',
        stream: process.stderr,
        hideCursor: true,
        etaBuffer: 10,
      }, cliProgress.Presets.shades_classic)
    : undefined;
  let started = false;
  let stopped = false;
  return {
    update(p: Progress) {
      const fields = { where: whereText(plan, p), best: p.best.toFixed(3), mean: p.mean.toFixed(3), sigma: p.sigma.toFixed(4), rate: (p.evaluations / p.wallSeconds).toFixed(1) };
      if (bar) {
        const { done, total } = generationsDone(plan, p);
        if (!started) bar.start(total, done, fields);
        else bar.update(done, fields);
        started = true;
      } else {
        const eta = etaSeconds(plan, p);
        process.stderr.write(`${fields.where} best ${fields.best} mean ${fields.mean} σ ${fields.sigma} ${fields.rate} eval/s ETA ${Number.isFinite(eta) ? eta.toFixed(0) + ' s' : '—'}${p.failed ? ` (${p.failed} failed)` : ''}\n`);
      }
    },
    stop() {
      if (bar && started && !stopped) bar.stop();
      stopped = true;
    },
  };
}
