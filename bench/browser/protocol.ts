/** Messages between the bench page and its Web Worker. */
import type { CharacterMeasure, MeasureOptions, Workload } from '../measure.ts';

export interface BrowserRequest {
  workload: Workload;
  options: MeasureOptions;
  /** The page's base URL: models are fetched from `models/` below it. */
  base: string;
}

export type WorkerMessage =
  | { kind: 'progress'; line: string }
  | { kind: 'result'; measure: CharacterMeasure; userAgent: string }
  | { kind: 'error'; message: string };
