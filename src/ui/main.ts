/**
 * The page: a character picker over a full-window view of that character simulated with
 * zero control. MuJoCo runs in the main thread here (the evaluation workers keep their own).
 *
 * For tests it sets, and exposes nothing else: `body[data-ready="true"]` once the first
 * frame is drawn, `body[data-character]` to the character last drawn, and a performance mark
 * `evogait:first-frame`. Load failures are shown in `#error` (role="alert").
 */
import { loadMujocoInBrowser } from '../../wasm/browser.ts';
import type { Mujoco } from '../../wasm/mujoco.ts';
import { characterIds, characters } from '../characters/registry.ts';
import { Sim } from '../sim/sim.ts';
import { Viewer } from './viewer.ts';

type CharacterId = (typeof characterIds)[number];

function byId<T extends HTMLElement>(id: string, type: new () => T): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`index.html lacks #${id}`);
  return el;
}

const canvas = byId('view', HTMLCanvasElement);
const picker = byId('character', HTMLSelectElement);
const errorBox = byId('error', HTMLElement);

function showError(message: string): void {
  errorBox.textContent = message; // text, never markup: messages carry MuJoCo's and the server's words
}

function messageOf(err: unknown): string {
  return err instanceof Error ? err.message : String(err);
}

/** Fetches the character's MJCF from `public/models/`, relative to the page, so the built site works from any folder. */
async function fetchModel(id: CharacterId): Promise<string> {
  const url = new URL(`models/${characters[id].modelFile}`, document.baseURI);
  const res = await fetch(url);
  if (!res.ok) throw new Error(`Could not fetch the ${id} model (${url.pathname}): HTTP ${res.status}`);
  return res.text();
}

async function main(): Promise<void> {
  for (const id of characterIds) picker.add(new Option(characters[id].label, id));
  picker.disabled = true;

  let mj: Mujoco;
  let viewer: Viewer;
  try {
    mj = await loadMujocoInBrowser();
    viewer = new Viewer(canvas, (simName) => {
      if (document.body.dataset.ready !== 'true') {
        performance.mark('evogait:first-frame');
        document.body.dataset.ready = 'true';
      }
      document.body.dataset.character = simName;
    });
  } catch (err) {
    showError(messageOf(err));
    throw err;
  }

  // A later pick supersedes an earlier one still loading; the stale sim is freed unseen.
  let latest = 0;
  const load = async (id: CharacterId): Promise<void> => {
    const request = ++latest;
    try {
      const xml = await fetchModel(id);
      if (request !== latest) return;
      const sim = Sim.fromXml(mj, xml, id);
      showError('');
      viewer.show(sim);
    } catch (err) {
      if (request !== latest) return;
      viewer.clear();
      delete document.body.dataset.character;
      showError(messageOf(err));
      console.warn(err);
    }
  };

  picker.addEventListener('change', () => void load(picker.value as CharacterId));
  picker.disabled = false;
  await load(picker.value as CharacterId);
}

void main().catch((err: unknown) => console.error(err));
