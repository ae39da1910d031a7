/**
 * The Web Worker of the browser bench: the same measurements as under Node (bench/measure.ts),
 * on MuJoCo loaded the browser's way, models fetched from the page's `models/`.
 */
import { getCharacter } from '../../src/characters/registry.ts';
import { Sim } from '../../src/sim/sim.ts';
import { loadMujocoInBrowser } from '../../wasm/browser.ts';
import { measureCharacter } from '../measure.ts';
import type { BrowserRequest, WorkerMessage } from './protocol.ts';

const post = (m: WorkerMessage) => (self as unknown as Worker).postMessage(m);

self.onmessage = async (event: MessageEvent<BrowserRequest>) => {
  try {
    const { workload, options, base } = event.data;
    const spec = getCharacter(workload.character);
    const mj = await loadMujocoInBrowser();
    const url = new URL(`models/${spec.modelFile}`, base);
    const res = await fetch(url);
    if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
    const sim = Sim.fromXml(mj, await res.text(), spec.id);
    try {
      const { measure } = measureCharacter(sim, spec, workload, options, (line) => post({ kind: 'progress', line }));
      post({ kind: 'result', measure, userAgent: navigator.userAgent });
    } finally {
      sim.dispose();
    }
  } catch (err) {
    post({ kind: 'error', message: err instanceof Error ? `${err.message}\n${err.stack ?? ''}` : String(err) });
  }
};
