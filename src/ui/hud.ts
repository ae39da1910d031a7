/**
 * The HUD: status line, progress bar, and the fitness terms of the best (as evaluated) beside
 * the replay's live ones. Everything is written as text, never markup. For tests, the exact
 * numbers sit in data attributes: `#terms[data-best-fitness]`, `[data-best-terms]` (JSON),
 * `[data-replay-fitness]` and `[data-replay-terms]` once a replay episode ended, and
 * `#status[data-generation]`.
 */
import { footLabel } from '../core/character.ts';
import { score, type FitnessTerms } from '../core/fitness.ts';
import { evaluationSettingsAt } from '../evaluate/evolution.ts';
import { gaitName } from '../sim/assess.ts';
import type { Replay } from './replay.ts';
import type { AppState } from './state.ts';
import { byId } from './dom.ts';

interface Row {
  label: string;
  value: (t: FitnessTerms, fitness: number) => string;
}

const ROWS: Row[] = [
  { label: 'fitness Z', value: (_t, f) => num(f, 6) },
  { label: 'Σ Z(t)', value: (t) => num(t.sumZ, 4) },
  { label: 'steps s', value: (t) => String(t.steps) },
  { label: 'distance (m)', value: (t) => fixed(t.distance, 2) },
  { label: 'Σ d(t) (s)', value: (t) => fixed(t.sumD, 2) },
  { label: 'Σ e(t)', value: (t) => num(t.sumE, 4) },
  { label: 'penalty (s)', value: (t) => fixed(t.penaltyTime, 2) },
  { label: 'time (s)', value: (t) => fixed(t.duration, 2) },
  { label: 'state', value: (t) => (t.ineligible ? 'CPG silent' : t.unstable ? 'unstable' : t.fell ? 'fell' : 'upright') },
];

/** Live terms are refreshed this often (ms): text layout every frame would cost frame time. */
const LIVE_INTERVAL_MS = 125;

function num(v: number, digits: number): string {
  return Number.isFinite(v) ? String(Number(v.toPrecision(digits))) : '–';
}
function fixed(v: number, digits: number): string {
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}
/** JSON that keeps NaN and infinities distinguishable. */
function termsJson(terms: FitnessTerms): string {
  return JSON.stringify(terms, (_k, v: unknown) => (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v));
}


export class Hud {
  private readonly status = byId('status');
  /** What a screen reader is told: the status as its phase changes, not at every generation (about once a second). */
  private readonly announce = byId('announce');
  private readonly notice = byId('notice');
  private readonly progressBox = byId('progress-box');
  private readonly progress = byId('progress') as HTMLProgressElement;
  private readonly progressLabel = byId('progress-label');
  private readonly table = byId('terms');
  private readonly bestHeading = byId('best-heading');
  private readonly check = byId('check');
  private readonly gait = byId('gait');
  private readonly bestCells: HTMLTableCellElement[] = [];
  private readonly liveCells: HTMLTableCellElement[] = [];
  /** The fitness the strategy ranks by, where it is not the nominal episode's (disturbed trials count); hidden otherwise. */
  private readonly trialsRow = document.createElement('tr');
  private readonly trialsLabel = document.createElement('td');
  private readonly trialsCell = document.createElement('td');
  private lastLiveMs = -Infinity;
  /** The finished episode the check line describes; a sentinel until the first render. */
  private shownFinish: unknown = {};
  private shownBest = false;

  constructor() {
    const body = this.table.querySelector('tbody')!;
    for (const row of ROWS) {
      const tr = document.createElement('tr');
      const th = document.createElement('td');
      th.textContent = row.label;
      const best = document.createElement('td');
      const live = document.createElement('td');
      best.textContent = live.textContent = '–';
      tr.append(th, best, live);
      body.append(tr);
      this.bestCells.push(best);
      this.liveCells.push(live);
    }
    const none = document.createElement('td');
    none.textContent = '–'; // the replay plays the nominal episode only
    this.trialsRow.append(this.trialsLabel, this.trialsCell, none);
    this.trialsRow.hidden = true;
    this.bestCells[0].parentElement!.after(this.trialsRow);
  }

  render(s: AppState, previous: AppState | undefined): void {
    this.status.dataset.generation = String(s.generation);
    this.status.dataset.phase = s.phase;
    // A live region re-announces what is written to it: only changed text is written.
    setText(this.status, statusText(s));
    if (s.phase !== previous?.phase) setText(this.announce, statusText(s));
    setText(this.notice, s.notice);

    this.progressBox.hidden = !s.progress;
    if (s.progress) {
      this.progress.max = Math.max(1, s.progress.total);
      this.progress.value = s.progress.done;
      this.progressLabel.textContent = `${s.progress.label}: ${s.progress.done}/${s.progress.total}`;
    }

    if (s.best !== previous?.best || s.bestSettings !== previous?.bestSettings) {
      const best = s.best;
      this.bestHeading.textContent = s.bestSource === 'link' ? 'link' : 'best';
      // The terms are the nominal episode's, and so is the replay: its Z too. With disturbed
      // trials the strategy ranks by their mean (or worst), which then has a row of its own.
      // (A run that scored nothing has no Z at all, not the 0 of its empty terms.)
      const nominal = best && s.bestSettings && Number.isFinite(best.fitness) ? score(best.terms, s.bestSettings.fitness) : best?.fitness;
      ROWS.forEach((row, i) => (this.bestCells[i].textContent = best ? row.value(best.terms, nominal!) : '–'));
      const trials = s.bestSettings ? evaluationSettingsAt(s.bestSettings, Math.max(0, s.generation)).evolution.trials : 1;
      const ranked = best !== undefined && trials > 1 && !Object.is(best.fitness, nominal);
      this.trialsRow.hidden = !ranked;
      if (ranked) {
        this.trialsLabel.textContent = `Z, ${s.bestSettings!.evolution.trialScore === 'worst' ? 'worst' : 'mean'} of the trials`;
        this.trialsCell.textContent = num(best.fitness, 6);
        this.trialsCell.title = String(best.fitness);
      }
      if (best) {
        this.table.dataset.bestFitness = String(best.fitness);
        this.table.dataset.bestTerms = termsJson(best.terms);
        this.bestCells[0].title = String(nominal);
      } else {
        delete this.table.dataset.bestFitness;
        delete this.table.dataset.bestTerms;
      }
    }
  }

  /** The replay's column: live terms while it plays, a check against the evaluation when it ends. */
  renderReplay(replay: Replay, nowMs: number, best: AppState['best']): void {
    const finished = replay.finished;
    if (finished !== this.shownFinish || (!finished && Boolean(best) !== this.shownBest)) {
      this.shownFinish = finished;
      this.shownBest = Boolean(best);
      if (finished) {
        this.table.dataset.replayFitness = String(finished.result.fitness);
        this.table.dataset.replayTerms = termsJson(finished.result.terms);
        const expected = finished.item.expected;
        const same = Object.is(finished.result.fitness, expected);
        // A new best (or a run started over a link's genome) plays from the next episode start.
        const which = best && finished.item.genome !== best.genome ? 'replay of the genome shown before' : 'replay';
        this.check.dataset.matches = String(same);
        this.check.dataset.perturbed = String(finished.perturbed);
        this.check.textContent = finished.perturbed
          ? `${which} ended: Z = ${finished.result.fitness}, perturbed by a push (its evaluation gave ${expected})`
          : Number.isNaN(expected)
          ? `${which} ended: Z = ${finished.result.fitness}`
          : same
            ? `${which} ended: Z = ${Number(expected.toPrecision(6))}, its evaluation's, bit for bit`
            : // In full: the two may differ in their last digits only.
              `${which} ended: Z = ${finished.result.fitness}, but its evaluation gave ${expected}`;
      } else {
        delete this.table.dataset.replayFitness;
        delete this.table.dataset.replayTerms;
        delete this.check.dataset.matches;
        delete this.check.dataset.perturbed;
        this.check.textContent = best ? 'replaying the best…' : 'No genome yet: press Start to evolve one.';
      }
    }
    if (nowMs - this.lastLiveMs < LIVE_INTERVAL_MS) return;
    this.lastLiveMs = nowMs;
    const { episode, item } = replay;
    this.renderGait(replay);
    if (!episode || !item) {
      for (const cell of this.liveCells) cell.textContent = '–';
      return;
    }
    const terms = episode.done ? episode.result().terms : episode.liveTerms();
    const fitness = score(terms, item.settings.fitness);
    ROWS.forEach((row, i) => (this.liveCells[i].textContent = row.value(terms, fitness)));
  }

  /**
   * The replay's gait by its footfall so far (src/sim/assess.ts: each foot's share of the time
   * down, after the first second, and the kind once the first foot has made a cycle); the name
   * sits in `#gait[data-gait]`. Until the episode ends it reads "so far": its first cycles may
   * make another pattern than the whole episode does.
   */
  private renderGait(replay: Replay): void {
    const footfall = replay.footfall?.footfall();
    if (!footfall || !footfall.dutyFactors.every(Number.isFinite)) {
      this.gait.textContent = '';
      delete this.gait.dataset.gait;
      return;
    }
    // Until the first foot has made a cycle no foot has a phase, whatever the gait.
    const name = Number.isFinite(footfall.pairPhases[0]?.[0]) || replay.episode?.done ? gaitName(footfall) : 'not yet known';
    this.gait.dataset.gait = name;
    const feet = replay.spec?.feet.map(footLabel) ?? [];
    this.gait.textContent = `gait${replay.episode?.done ? '' : ' so far'}: ${name} · on the floor ${footfall.dutyFactors.map((d, f) => `${feet[f] ?? f} ${Math.round(100 * d)} %`).join(', ')} of the time`;
  }
}

function setText(el: HTMLElement, text: string): void {
  if (el.textContent !== text) el.textContent = text;
}

function statusText(s: AppState): string {
  const rate = Number.isFinite(s.evaluationsPerSecond) ? ` · ${s.evaluationsPerSecond.toFixed(1)} evaluations/s` : '';
  const workers = ` · ${s.workers} worker${s.workers === 1 ? '' : 's'}`;
  switch (s.phase) {
    case 'loading':
      return 'Loading MuJoCo…';
    case 'idle':
      return s.bestSource === 'link' ? `Replaying the genome of ${s.sharedFrom}. “Evolve from here” goes on from it.` : `Ready: press Start (or space) to evolve${workers}.`;
    case 'running':
      return s.generation < 0 ? `Evaluating the first population${workers}…` : `Running · generation ${s.generation}${rate}${workers}`;
    case 'pausing':
      return `Pausing after this generation · generation ${s.generation}${rate}`;
    case 'paused':
      return `Paused · generation ${s.generation}${workers}`; // no rate: nothing is evaluated
  }
}
