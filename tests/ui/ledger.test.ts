import { describe, expect, it } from 'vitest';
import { emptyTerms } from '../../src/core/fitness.ts';
import { cloneSettings, DEFAULT_SETTINGS, type Settings } from '../../src/core/settings.ts';
import { evaluationSettingsAt } from '../../src/evaluate/evolution.ts';
import type { Conditions, Evaluation, Evaluator, Individual } from '../../src/evaluate/types.ts';
import { TermsLedger } from '../../src/ui/ledger.ts';

/** An evaluator that records what it was asked under. */
class Recorder implements Evaluator {
  readonly workers = 0;
  calls: { settings: Settings; conditions?: Conditions }[] = [];
  async evaluate(settings: Settings, individuals: readonly Individual[], conditions?: Conditions): Promise<Evaluation[]> {
    this.calls.push({ settings, conditions });
    return individuals.map((ind) => ({ id: ind.id, fitness: 1, terms: emptyTerms(), steps: 0 }));
  }
  async close(): Promise<void> {}
}

describe('TermsLedger', () => {
  it("evaluates under the session's settings with the run's trials of the generation and its conditions", async () => {
    const session = cloneSettings(DEFAULT_SETTINGS);
    session.evolution.trials = 3;
    session.fitness.eta = 0.5; // changed by the user mid-run
    const inner = new Recorder();
    const ledger = new TermsLedger(inner, session);
    const before = { ...session, evolution: { ...session.evolution, trials: 1 } }; // the trials have not begun
    await ledger.evaluate(before, [{ id: 0, genome: new Float32Array(3) }], { assist: 0.25, trialSeries: 4 });
    expect(inner.calls[0].settings.evolution.trials).toBe(1);
    expect(inner.calls[0].settings.fitness.eta).toBe(0.5);
    expect(inner.calls[0].conditions).toEqual({ assist: 0.25, trialSeries: 4 });
    await ledger.evaluate(session, [{ id: 0, genome: new Float32Array(3) }]);
    expect(inner.calls[1].settings).toBe(session);
  });

  it("takes the run's symmetry weight of the generation: before symmetry-from it is off", async () => {
    const session = cloneSettings(DEFAULT_SETTINGS);
    session.character = 'biped';
    session.fitness.symmetry = 2;
    session.evolution.symmetryFrom = 5;
    const inner = new Recorder();
    const ledger = new TermsLedger(inner, session);
    await ledger.evaluate(evaluationSettingsAt(session, 4), [{ id: 0, genome: new Float32Array(3) }]);
    expect(inner.calls[0].settings.fitness.symmetry).toBe(0);
    await ledger.evaluate(evaluationSettingsAt(session, 5), [{ id: 0, genome: new Float32Array(3) }]);
    expect(inner.calls[1].settings).toBe(session);
  });
});
