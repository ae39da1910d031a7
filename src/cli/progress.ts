/** The evolve command's progress: a bar on a terminal, one line per generation elsewhere. */
import cliProgress from 'cli-progress';
import type { Progress } from '../evaluate/evolution.ts';

export function progressReporter(total: number, enabled: boolean) {
  if (!enabled) return { update: (_p: Progress) => {}, stop: () => {} };
  const tty = Boolean(process.stderr.isTTY);
  const bar = tty
    ? new cliProgress.SingleBar({
        format: 'gen {value}/{total} |{bar}| best {best} · mean {mean} · σ {sigma} · {rate} eval/s · ETA {eta_formatted}',
        stream: process.stderr,
        hideCursor: true,
        etaBuffer: 10,
      }, cliProgress.Presets.shades_classic)
    : undefined;
  let started = false;
  let stopped = false;
  return {
    update(p: Progress) {
      const fields = { best: p.best.toFixed(3), mean: p.mean.toFixed(3), sigma: p.sigma.toFixed(4), rate: (p.evaluations / p.wallSeconds).toFixed(1) };
      if (bar) {
        if (!started) bar.start(total, p.generation, fields);
        else bar.update(p.generation, fields);
        started = true;
      } else {
        const eta = p.generation > 0 ? ((total - p.generation) * p.wallSeconds) / p.generation : NaN;
        process.stderr.write(`${p.start === undefined ? '' : `start ${p.start + 1} · `}gen ${p.generation}/${total} best ${fields.best} mean ${fields.mean} σ ${fields.sigma} ${fields.rate} eval/s ETA ${Number.isFinite(eta) ? eta.toFixed(0) + ' s' : '—'}${p.failed ? ` (${p.failed} failed)` : ''}\n`);
      }
    },
    stop() {
      if (bar && started && !stopped) bar.stop();
      stopped = true;
    },
  };
}
