/** The page's state, as the store holds it. Plain data: views render it, the session writes it. */
import type { SharedGenome } from '../core/genome-url.ts';
import type { Settings } from '../core/settings.ts';
import type { Best, GenerationRecord } from '../evaluate/evolution.ts';
import type { SaveStatus } from './autosave.ts';

export type Phase = 'loading' | 'idle' | 'running' | 'pausing' | 'paused';

export interface AppState {
  phase: Phase;
  /** What the controls show; the next run starts from these. */
  settings: Settings;
  /** Web Workers the next run uses. */
  workers: number;
  /** Generation last completed; -1 while there is no run. */
  generation: number;
  history: GenerationRecord[];
  /** The run's best so far, or the shared genome's own evaluation. */
  best: Best | undefined;
  /** The settings `best`'s terms were computed with: what a share link must carry. */
  bestSettings: Settings | undefined;
  /** Where `best` comes from. */
  bestSource: 'run' | 'link' | undefined;
  /** Of the latest generation. */
  evaluationsPerSecond: number;
  /** While a generation (or a re-evaluation) runs. */
  progress: { done: number; total: number; label: string } | undefined;
  /** Shown in the alert box; '' for none. */
  error: string;
  /** Shown in the status line; '' for none. */
  notice: string;
  /** The genome the page was opened with, if its link was valid, or one replayed from a run file. */
  shared: SharedGenome | undefined;
  /** Where `shared` came from, for the status line ("the link", "the run file “x”"). */
  sharedFrom: string;
  /** Whether and when the run was last saved in browser storage. */
  saved: SaveStatus;
}

export function initialState(settings: Settings, workers: number): AppState {
  return {
    phase: 'loading',
    settings,
    workers,
    generation: -1,
    history: [],
    best: undefined,
    bestSettings: undefined,
    bestSource: undefined,
    evaluationsPerSecond: NaN,
    progress: undefined,
    error: '',
    notice: '',
    shared: undefined,
    sharedFrom: 'the link',
    saved: { generation: -1, note: '', failed: false },
  };
}

/**
 * What became of the run going on in `state` (none: '') when something else replaced it
 * (`why`: "to replay this link"): where it is kept, if it is.
 */
export function replacedRunNote(state: AppState, why: string): string {
  const { generation, bestSource, saved } = state;
  if (generation < 0 || bestSource !== 'run') return '';
  const kept = saved.generation >= 0 && !saved.failed ? `; Saved runs keeps it as of generation ${saved.generation}` : '';
  return `The run was stopped at generation ${generation} ${why}${kept}.`;
}
