/**
 * The render view (`view.html`): the current best of a run, replayed live with the network
 * view, for a beamer, a second screen or a headset. It follows the app's page in another window
 * (BroadcastChannel; the app's "View" button opens it) or, with `?serve=ws://127.0.0.1:PORT`,
 * a headless `evogait evolve --serve PORT`. Each new best plays from the next episode start.
 * `?app=` names the app page to follow (its View button sets it), where several pages run.
 *
 * For tests: `body[data-ready]` after the first frame, `body[data-source]` (app | serve),
 * `body[data-connected]`, `#status[data-generation]`, `body[data-best-fitness]` and
 * `body[data-messages]` (best messages received), `body[data-handled]` (of them, those handled) and
 * `body[data-playing-fitness]` (the evaluation's fitness of the genome playing).
 */
import { loadMujocoInBrowser } from '../../wasm/browser.ts';
import { browserCharacterSource, modelsBaseOf } from '../characters/model-xml-browser.ts';
import type { BestMessage, ViewMessage } from '../core/view-message.ts';
import { addVrButton } from '../render/vr.ts';
import { NetworkView, replayFrame } from './network-view.ts';
import { Replay } from './replay.ts';
import { readLink } from './share.ts';
import { checkAppSource, checkServeUrl, listenToApp, listenToServer } from './view-source.ts';
import { Viewer } from './viewer.ts';
import { asSentence, byId, messageOf } from './dom.ts';


const status = byId('status', HTMLElement, 'view.html');
const bestLine = byId('best', HTMLElement, 'view.html');
const errorBox = byId('error', HTMLElement, 'view.html');
const body = document.body;


/** Shows why the view follows nothing; the status no longer says it is loading. */
function stop(error: string): void {
  errorBox.textContent = error;
  status.textContent = 'Following no run: see the message.';
}

async function main(): Promise<void> {
  const query = new URLSearchParams(location.search);
  const serve = query.get('serve');
  const serveUrl = serve === null ? undefined : checkServeUrl(serve);
  if (serveUrl && !serveUrl.ok) return stop(serveUrl.error);
  const app = checkAppSource(query.get('app'));
  if (!app.ok) return stop(app.error);

  let replay: Replay;
  try {
    replay = new Replay(await loadMujocoInBrowser(), browserCharacterSource(modelsBaseOf(document.baseURI)));
  } catch (err) {
    stop(messageOf(err));
    throw err;
  }
  const network = new NetworkView();
  byId('network', HTMLElement, 'view.html').append(network.element);
  let viewer: Viewer;
  try {
    viewer = new Viewer(byId('view', HTMLElement, 'view.html') as HTMLCanvasElement, replay, () => {
      body.dataset.ready = 'true';
      body.dataset.playingFitness = String(replay.item?.expected);
      network.update(replayFrame(replay), performance.now());
    });
  } catch (err) {
    stop(messageOf(err)); // no WebGL, say
    throw err;
  }
  void addVrButton(viewer.renderer, byId('vr', HTMLElement, 'view.html'));

  let messages = 0;
  let shownGenome = '';
  /** The run said it ended: a lost connection after that is no news. */
  let ended = false;
  /** Messages are handled one at a time: a character may have to load first. */
  let queue = Promise.resolve();
  const onBest = async (m: BestMessage): Promise<void> => {
    messages++;
    // After an end (a reset, or the page followed gone), the best is another run's: it plays at once.
    const anotherRun = ended;
    ended = false;
    body.dataset.messages = String(messages);
    status.dataset.generation = String(m.generation);
    body.dataset.bestFitness = String(m.fitness);
    status.textContent = m.generation >= 0 ? `Generation ${m.generation}` : `Replaying the genome of ${m.from ?? 'a link'}`;
    bestLine.textContent = `best Z = ${Number(m.fitness.toPrecision(6))}${m.summary ? ` · mean ${Number(m.summary.mean.toPrecision(4))} · σ ${Number(m.summary.sigma.toPrecision(3))}` : ''}`;
    if (m.genome === shownGenome) {
      errorBox.textContent = ''; // the genome shown is good: an error of a later, bad one is past
      return;
    }
    const link = readLink(m.genome);
    if (!link.ok) {
      errorBox.textContent = `The best genome cannot be replayed: ${link.error}`;
      return;
    }
    const { settings, genome } = link.value;
    const changed = settings.character !== replay.spec?.id;
    if (!(await replay.showCharacter(settings.character))) return;
    shownGenome = m.genome;
    errorBox.textContent = '';
    replay.play({ genome, settings, expected: m.fitness }, changed || anotherRun || !replay.item);
    body.dataset.playingFitness = String(replay.item?.expected);
  };
  const onMessage = (m: ViewMessage): void => {
    const handle = async (): Promise<void> => {
      if (m.kind === 'best') await onBest(m).finally(() => (body.dataset.handled = String(messages)));
      else if (m.kind === 'progress' && Number(status.dataset.generation) < 0) status.textContent = m.text;
      else if (m.kind === 'end') {
        ended = true;
        const generation = Number(status.dataset.generation);
        const why = m.reasons.join('; ') || 'stopped';
        status.textContent = generation >= 0 ? `The run ended after generation ${generation}: ${why}` : asSentence(why);
      }
    };
    queue = queue.then(handle).catch((err: unknown) => void (errorBox.textContent = messageOf(err)));
  };
  const events = {
    message: onMessage,
    status: (text: string, connected: boolean) => {
      body.dataset.connected = String(connected);
      const generation = Number(status.dataset.generation);
      if (generation < 0) status.textContent = text;
      // A run that stopped without saying so (its command was killed): say it on screen, not in a tooltip.
      else if (!connected && !ended) status.textContent = `Generation ${generation}, the last one seen. ${text}`;
      else bestLine.title = text;
    },
  };
  body.dataset.source = serveUrl ? 'serve' : 'app';
  if (serveUrl) listenToServer(serveUrl.value, events);
  else listenToApp(events, app.value);
}

void main().catch((err: unknown) => console.error(err));
