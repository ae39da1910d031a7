/**
 * The evolution behind the page, without DOM: start, pause, step one generation, reset, and
 * settings changed in the middle of a run. Generations run one at a time on the evaluator
 * (Web Workers); the page stays responsive because it only awaits them.
 *
 * Settings take effect as follows, and `setSetting` says which applies:
 * - s_max and the fall cost: at once, by re-scoring the population from its recorded terms;
 * - every other setting that changes an episode: from the next generation, which first
 *   re-evaluates the population under it, so that parents and children compare fairly;
 * - CPG neurons and the character change the genome itself: they reset the run;
 * - the strategy's settings and the seed: when the run is reset.
 */
import { getCharacter } from '../characters/registry.ts';
import { quote } from '../core/quote.ts';
import { score } from '../core/fitness.ts';
import { EPISODE_SETTING_NAMES, SETTINGS_SCHEMA, cloneSettings, getSetting, numberFromText, withSetting, type Result, type Settings } from '../core/settings.ts';
import { EvolutionRun, conditionsAt, evaluationSettingsAt, type Best, type EvolutionResult, type Progress, type SavedRun } from '../evaluate/evolution.ts';
import { MAX_WORKERS, type Evaluation, type Evaluator } from '../evaluate/types.ts';
import { RESCORABLE, TermsLedger, rescored, withFitness } from './ledger.ts';
import { applyPreset, presetNote } from './presets.ts';
import { runAround } from './seeded.ts';
import { labelOf } from './setting-labels.ts';
import { replacedRunNote, type AppState } from './state.ts';
import type { Store } from './store.ts';

export interface SessionOptions {
  store: Store<AppState>;
  /** The evaluator for `workers` workers; it reports finished individuals through `onProgress`. */
  createEvaluator(workers: number, onProgress: (done: number, total: number) => void): Evaluator;
  /** Called whenever the run's state changed (a generation, a re-scoring, a resume): the moment to save it. */
  onRunChanged?(run: EvolutionRun): void;
  /** Milliseconds on a monotonic clock (tests give their own); `performance.now` by default. */
  now?(): number;
}

/**
 * How long a notice stays before a generation with nothing to say may clear it: a short
 * generation (a small population, short episodes) would otherwise wipe it before it is read.
 */
export const NOTICE_HOLD_MS = 8000;


/** A worker count from a control or the address, or the reason it is refused. */
export function checkWorkers(value: unknown): Result<number> {
  const n = numberFromText(value);
  if (typeof n !== 'number' || !Number.isInteger(n) || n < 1 || n > MAX_WORKERS) {
    return { ok: false, error: `workers must be an integer from 1 to ${MAX_WORKERS}; got ${typeof n === 'number' && Number.isFinite(n) ? n : quote(value)}` };
  }
  return { ok: true, value: n };
}

export class EvolutionSession {
  private readonly store: Store<AppState>;
  private evaluator: { workers: number; evaluator: Evaluator } | undefined;
  private ledger: TermsLedger | undefined;
  private run: EvolutionRun | undefined;
  /** The genome the next run starts around ("Evolve from here"). */
  private center: Float32Array | undefined;
  /** The shared genome's own evaluation, shown again after a reset. */
  private sharedBest: { best: Best; settings: Settings } | undefined;
  private wantRunning = false;
  private stepsWanted = 0;
  private busy = false;
  /** Bumped by `reset`: work begun in an older epoch is dropped when it finishes. */
  private epoch = 0;
  /** Stop reasons already reported: Start goes on past them. */
  private readonly acknowledged = new Set<string>();
  private progressLabel = '';
  /** A note from before the generation (a re-evaluation), shown with its result. */
  private pendingNotice = '';

  /** When the store's notice last changed (`options.now`). */
  private noticeSince = -Infinity;

  constructor(private readonly options: SessionOptions) {
    this.store = options.store;
    this.store.subscribe((s, prev) => {
      if (s.notice !== prev.notice) this.noticeSince = this.now();
    });
  }

  private now(): number {
    return this.options.now?.() ?? performance.now();
  }

  get running(): boolean {
    return this.wantRunning;
  }

  /** The run going on (or paused), if any. */
  get currentRun(): EvolutionRun | undefined {
    return this.run;
  }

  /**
   * The run as plain data, for a run file. Its settings are those its scores mean now (the
   * page's episode settings once they applied), so a resumed run compares parents and children fairly.
   */
  snapshot(): EvolutionResult | undefined {
    if (!this.run || !this.ledger) return undefined;
    return { ...this.run.result(this.run.stopReasons()), settings: cloneSettings(this.ledger.settings) };
  }

  /** Drops the current run and goes on with a saved one, paused at its last generation; the page takes over its settings. */
  resume(saved: SavedRun): EvolutionRun {
    const spec = getCharacter(saved.settings.character);
    this.sharedBest = undefined;
    this.store.set({ settings: cloneSettings(saved.settings), shared: undefined });
    this.reset();
    const ledger = new TermsLedger(this.evaluatorFor(this.store.get().workers), cloneSettings(saved.settings));
    const run = EvolutionRun.resume(saved, spec, ledger);
    this.run = run;
    this.ledger = ledger;
    this.publishRun({ phase: 'paused', error: '', notice: `Resumed at generation ${run.state.generation}: Start or Step goes on.` });
    return run;
  }

  start(): void {
    this.wantRunning = true;
    this.pump();
  }

  /** Stops after the generation in flight. */
  pause(): void {
    this.wantRunning = false;
    this.stepsWanted = 0;
    this.store.set({ phase: this.busy ? 'pausing' : this.run ? 'paused' : 'idle' });
  }

  toggle(): void {
    if (this.wantRunning) this.pause();
    else this.start();
  }

  /** Runs one generation (the first creates the run), then pauses. */
  step(): void {
    if (this.busy) return;
    this.wantRunning = false;
    this.stepsWanted = 1;
    this.pump();
  }

  /** Drops the run; a generation in flight is abandoned (its workers are terminated). */
  reset(): void {
    this.epoch++;
    this.wantRunning = false;
    this.stepsWanted = 0;
    this.run = undefined;
    this.ledger = undefined;
    this.center = undefined;
    this.acknowledged.clear();
    if (this.busy) {
      void this.evaluator?.evaluator.close();
      this.evaluator = undefined;
      this.busy = false;
    }
    const shared = this.sharedBest;
    this.store.set({
      phase: 'idle',
      generation: -1,
      history: [],
      best: shared?.best,
      bestSettings: shared?.settings,
      bestSource: shared ? 'link' : undefined,
      evaluationsPerSecond: NaN,
      progress: undefined,
      notice: '',
    });
  }

  /** Resets, then evolves from a population built around `genome`, under the current settings. */
  evolveFrom(genome: Float32Array): void {
    this.reset();
    this.center = genome;
    this.start();
  }

  /** Shows a genome opened from a link, with its evaluation in this page, and takes over its settings. */
  showShared(best: Best, settings: Settings): void {
    this.sharedBest = { best, settings };
    const current = this.store.get().settings;
    // The link carries the character and the episode settings; the strategy's settings stay the user's.
    const merged = cloneSettings(settings);
    merged.seed = current.seed;
    merged.evolution = { ...current.evolution };
    this.store.set({ settings: merged });
    this.reset();
  }

  /**
   * Changes one setting (by schema name) if it is valid; returns a note on when it takes
   * effect, or the reason it was refused. A change of command also applies its preset.
   */
  setSetting(name: string, value: unknown): Result<string> {
    const r = withSetting(this.store.get().settings, name, value);
    if (!r.ok) return r;
    let next = r.value;
    let note = '';
    if (name === 'command') {
      const p = applyPreset(next);
      if (!p.ok) return p;
      note = `${presetNote(next, p.value)} `;
      next = p.value;
    }
    this.store.set({ settings: next });
    if (!this.run) {
      // A genome shown outside a run plays as it was evaluated: an episode setting waits for a run.
      const { bestSource, sharedFrom } = this.store.get();
      const waits = bestSource === 'link' && EPISODE_SETTING_NAMES.includes(name) ? `${labelOf(name)} applies to the run you evolve (Start, or Evolve from here); the replay keeps the settings ${sharedFrom} was evaluated with.` : '';
      return { ok: true, value: `${note}${waits}` };
    }
    if (name === 'neurons') {
      const before = this.store.get();
      this.reset();
      return { ok: true, value: replacedRunNote(before, 'as the CPG size changes the genome') || 'The CPG size changes the genome: the run was reset.' };
    }
    // The controller's settings shape the genome or its ties: the run keeps its own until reset.
    if (!EPISODE_SETTING_NAMES.includes(name) || SETTINGS_SCHEMA[name].section === 'controller') return { ok: true, value: `${labelOf(name)} takes effect when the run is reset.` };
    return { ok: true, value: note + this.applyOrDefer(labelOf(name)) };
  }

  /** Switches the character (and applies its preset); resets the run. */
  setCharacter(id: string): Result<string> {
    const current = this.store.get().settings;
    if (current.character === id) return { ok: true, value: '' };
    try {
      getCharacter(id);
    } catch (err) {
      return { ok: false, error: err instanceof Error ? err.message : String(err) };
    }
    const next = cloneSettings(current);
    next.character = id;
    const p = applyPreset(next);
    if (!p.ok) return p;
    const before = this.store.get();
    this.sharedBest = undefined;
    this.store.set({ settings: p.value, shared: undefined });
    this.reset();
    return { ok: true, value: [replacedRunNote(before, `to switch to the ${id}`), presetNote(next, p.value)].filter(Boolean).join(' ') };
  }

  /** Re-applies the preset of the current character × command. */
  loadPreset(): Result<string> {
    const before = this.store.get().settings;
    const p = applyPreset(before);
    if (!p.ok) return p;
    this.store.set({ settings: p.value });
    const note = presetNote(before, p.value);
    return { ok: true, value: this.run && this.pendingChanges().length ? `${note} ${this.applyOrDefer('the preset')}` : note };
  }

  /** After a change of episode settings: re-scores now where the terms allow, else says when it applies. */
  private applyOrDefer(what: string): string {
    const changes = this.pendingChanges();
    if (!changes.length) return '';
    if (this.canRescore()) {
      if (!this.busy) this.rescore();
      return `${what}: the population was re-scored from its fitness terms${this.busy ? ' once this generation ends' : ''}.`;
    }
    return `${what} takes effect from the next generation (the population is re-evaluated under it first).`;
  }

  setWorkers(value: unknown): Result<string> {
    const n = checkWorkers(value);
    if (!n.ok) return n;
    this.store.set({ workers: n.value });
    return { ok: true, value: this.run ? `${labelOf('workers')} takes effect when the run is reset.` : '' };
  }

  /** Stops the workers; the session cannot run afterwards. */
  async close(): Promise<void> {
    this.reset();
    await this.evaluator?.evaluator.close();
    this.evaluator = undefined;
  }

  private pump(): void {
    if (this.busy) return;
    void this.loop();
  }

  private async loop(): Promise<void> {
    const epoch = this.epoch;
    this.busy = true;
    this.store.set({ phase: 'running', error: '' });
    try {
      while (epoch === this.epoch && (this.wantRunning || this.stepsWanted > 0)) {
        await this.generation(epoch);
        if (epoch !== this.epoch) return;
        if (this.stepsWanted > 0) this.stepsWanted--;
        if (this.afterGeneration()) await this.validate(epoch);
      }
    } catch (err) {
      if (epoch !== this.epoch) return;
      this.wantRunning = false;
      this.stepsWanted = 0;
      this.store.set({ error: `The run stopped: ${err instanceof Error ? err.message : String(err)}` });
    } finally {
      if (epoch === this.epoch) {
        this.busy = false;
        this.store.set({ phase: this.run ? 'paused' : 'idle', progress: undefined });
      }
    }
  }

  private async generation(epoch: number): Promise<void> {
    if (this.run && this.ledger) {
      await this.applyPendingChanges(epoch);
      if (epoch !== this.epoch) return;
      this.progressLabel = `generation ${this.run.state.generation + 1}`;
      await this.run.next();
      return;
    }
    const settings = cloneSettings(this.store.get().settings);
    const spec = getCharacter(settings.character);
    const ledger = new TermsLedger(this.evaluatorFor(this.store.get().workers), settings);
    this.progressLabel = 'generation 0';
    const of = settings.evolution.starts;
    // Competing starts run within this one step: the label says which one is being evolved.
    const label = (p: Progress) => {
      this.progressLabel = `start ${(p.start ?? 0) + 1} of ${of}, generation ${p.generation + 1}`;
    };
    const run = this.center ? await runAround(this.center, settings, spec, ledger) : await EvolutionRun.start(settings, spec, ledger, of > 1 ? { onGeneration: label } : {});
    if (epoch !== this.epoch) return;
    this.run = run;
    this.ledger = ledger;
  }

  /** Publishes the generation; true when the run stopped by its own reasons (it pauses). */
  private afterGeneration(): boolean {
    const run = this.run!;
    const ledger = this.ledger!;
    ledger.keepOnly([...run.state.population, run.best.genome]);
    const report = ledger.last;
    let notice = this.pendingNotice;
    this.pendingNotice = '';
    let error = '';
    if (report.evaluations > 0 && report.failed === report.evaluations) {
      this.wantRunning = false;
      this.stepsWanted = 0;
      error = `Every evaluation of generation ${run.state.generation} failed, so the run stopped: ${report.failure}`;
    } else if (report.failed > 0) {
      notice = `In generation ${run.state.generation}, ${report.failed} of ${report.evaluations} evaluations failed and rank last: ${report.failure}`;
    }
    const reasons = run.stopReasons().filter((r) => !this.acknowledged.has(r.reason));
    const stopped = reasons.length > 0 && this.wantRunning;
    if (stopped) {
      this.wantRunning = false;
      for (const r of reasons) this.acknowledged.add(r.reason);
      notice = `Paused: ${reasons.map((r) => r.message).join('; ')}. Start goes on regardless.`;
    }
    // A generation with nothing to say leaves a recent notice up (a changed setting's, a link's).
    if (!notice && this.now() - this.noticeSince < NOTICE_HOLD_MS) notice = this.store.get().notice;
    this.publishRun({ notice, ...(error ? { error } : {}), evaluationsPerSecond: report.seconds > 0 ? report.evaluations / report.seconds : NaN });
    // A change of s_max or the fall cost made while the generation ran applies now.
    if (this.pendingChanges().length && this.canRescore()) this.rescore();
    return stopped && !error;
  }

  /** A run that stopped makes its final pick (with a validation set), as the CLI's does. */
  private async validate(epoch: number): Promise<void> {
    const run = this.run!;
    const trials = run.settings.evolution.validationTrials;
    if (trials === 0) return;
    const notice = this.store.get().notice;
    this.progressLabel = `validating the series leaders on ${trials} held-out starts`;
    const v = await run.validate();
    if (epoch !== this.epoch || !v) return;
    const pick = v.candidates[v.chosen];
    this.publishRun({ notice: `${notice} Of ${v.candidates.length} series leaders scored on ${trials} held-out starts, the best is the leader of generation ${pick.generation}.` });
  }

  private publishRun(extra: Partial<AppState> = {}): void {
    const run = this.run!;
    this.store.set({
      generation: run.state.generation,
      history: [...run.history],
      best: run.final,
      bestSettings: this.ledger!.settings,
      bestSource: 'run',
      ...extra,
    });
    this.options.onRunChanged?.(run);
  }

  /**
   * Whether the pending changes can be applied from recorded terms: only s_max and the fall
   * cost, not while disturbed trials count (the fitness is then their mean, and the terms are
   * the nominal episode's), and not in a resumed run, which has no terms of its population yet.
   */
  private canRescore(): boolean {
    const run = this.run!;
    const changes = this.pendingChanges();
    const trials = evaluationSettingsAt(run.settings, run.state.generation).evolution.trials;
    return trials === 1 && changes.every((n) => RESCORABLE.has(n)) && run.state.population.every((g) => this.ledger!.termsOf(g) !== undefined);
  }

  /** The settings the run's evaluations should use now: the run's own, with the page's episode settings. */
  private wantedSettings(): Settings {
    const run = this.run!;
    const ui = this.store.get().settings;
    const next = cloneSettings(run.settings);
    next.episode = { ...ui.episode };
    next.fitness = { ...ui.fitness };
    return next;
  }

  /** Episode settings (by name) in which the page differs from what the run's scores mean. */
  private pendingChanges(): string[] {
    if (!this.run || !this.ledger) return [];
    const wanted = this.wantedSettings();
    const have = this.ledger.settings;
    return EPISODE_SETTING_NAMES.filter((n) => n !== 'neurons' && getSetting(have, n) !== getSetting(wanted, n));
  }

  /** Re-scores the population from its terms under the page's s_max and fall cost. */
  private rescore(): void {
    const run = this.run!;
    const ledger = this.ledger!;
    ledger.settings = this.wantedSettings();
    const weights = ledger.settings.fitness;
    run.state = withFitness(run.state, run.state.population.map((g) => rescored(ledger, g, weights)));
    const top = run.state.population[0];
    const terms = ledger.termsOf(top);
    run.dropPick();
    run.best = terms && Number.isFinite(run.state.fitness[0]) ? { genome: top, fitness: run.state.fitness[0], terms } : { ...run.best, fitness: score(run.best.terms, weights) };
    this.publishRun();
  }

  /** Before a generation: re-scores, or re-evaluates the population under changed episode settings. */
  private async applyPendingChanges(epoch: number): Promise<void> {
    const changes = this.pendingChanges();
    if (!changes.length) return;
    if (this.canRescore()) {
      this.rescore();
      return;
    }
    const run = this.run!;
    const ledger = this.ledger!;
    ledger.settings = this.wantedSettings();
    this.progressLabel = `re-evaluating the population (${changes.map(labelOf).join(', ')} changed)`;
    const population = run.state.population;
    // Under the conditions the parents' scores were earned in (trials, assist, series of starts).
    const g = run.state.generation;
    const results = await ledger.evaluate(evaluationSettingsAt(run.settings, g), population.map((genome, id) => ({ id, genome })), conditionsAt(run.settings, g));
    if (epoch !== this.epoch) return;
    run.stats.evaluations += results.length;
    run.stats.wallSeconds += ledger.last.seconds;
    for (const r of results) run.stats.physicsSteps += r.steps;
    run.state = withFitness(run.state, results.map((r) => r.fitness));
    const top = bestOf(population, results);
    run.dropPick();
    if (top) run.best = top;
    this.pendingNotice = `Re-evaluated the population under the new ${changes.map(labelOf).join(', ')}, then ran the generation.`;
    this.publishRun({ notice: this.pendingNotice });
  }

  private evaluatorFor(workers: number): Evaluator {
    if (this.evaluator?.workers !== workers) {
      void this.evaluator?.evaluator.close();
      const evaluator = this.options.createEvaluator(workers, (done, total) => {
        if (this.evaluator?.evaluator === evaluator && this.busy) this.store.set({ progress: { done, total, label: this.progressLabel } });
      });
      this.evaluator = { workers, evaluator };
    }
    return this.evaluator.evaluator;
  }
}

function bestOf(genomes: readonly Float32Array[], results: readonly Evaluation[]): Best | undefined {
  let at = -1;
  results.forEach((r, i) => {
    if (Number.isFinite(r.fitness) && (at < 0 || r.fitness > results[at].fitness)) at = i;
  });
  return at < 0 ? undefined : { genome: genomes[at], fitness: results[at].fitness, terms: results[at].terms };
}
