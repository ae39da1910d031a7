/**
 * The page: evolution in Web Workers, the best replayed in real time on the page's own MuJoCo,
 * settings panel, HUD, fitness chart, share links. This file only wires the parts together.
 *
 * For tests: `body[data-ready="true"]` once the first frame is drawn (and a performance mark
 * `evogait:first-frame`), `body[data-character]`, `body[data-fps]`; see hud.ts for the terms.
 * Errors are shown as text in `#error` (role="alert").
 */
import { loadMujocoInBrowser } from '../../wasm/browser.ts';
import { browserCharacterSource, modelsBaseOf } from '../characters/model-xml-browser.ts';
import { getCharacter } from '../characters/registry.ts';
import { score } from '../core/fitness.ts';
import { checkGenome } from '../core/genome-url.ts';
import { DEFAULT_SETTINGS, type Result } from '../core/settings.ts';
import { WebWorkerPool, defaultWorkerCount } from '../evaluate/web-pool.ts';
import { controllerShape } from '../sim/sensors.ts';
import { FitnessChart } from './chart.ts';
import { Autosave } from './autosave.ts';
import { Controls, NARROW } from './controls.ts';
import { Gallery } from './gallery.ts';
import { Hud } from './hud.ts';
import { installKeys } from './keys.ts';
import { installViews } from './app-views.ts';
import { settingsFromQuery } from './query.ts';
import { Replay } from './replay.ts';
import { DEMO_GAITS, loadDemoGait } from './demo-gaits.ts';
import { genomeFileText, readRunFile, type LoadedRun } from './run-files.ts';
import { SavedRuns, type SavedEntry } from './saved-runs.ts';
import { ShareBox } from './share-box.ts';
import { EvolutionSession } from './session.ts';
import { modelNotice, readLink } from './share.ts';
import { initialState, replacedRunNote, type AppState } from './state.ts';
import { createStore, type Store } from './store.ts';
import { Viewer, type FrameInfo } from './viewer.ts';
import { ExportPanel } from './export-panel.ts';
import { actOnChoice, asSentence, byId, messageOf } from './dom.ts';



const errorBox = byId('error', HTMLElement);
const buttons = {
  start: byId('start', HTMLButtonElement),
  step: byId('step', HTMLButtonElement),
  reset: byId('reset', HTMLButtonElement),
  share: byId('share', HTMLButtonElement),
  evolveHere: byId('evolve-here', HTMLButtonElement),
  resumeSaved: byId('resume-saved', HTMLButtonElement),
  demo: byId('demo', HTMLSelectElement),
};
const savedLine = byId('saved', HTMLElement);

/** Says why the page cannot run, in the message box and in place of the status line's “Loading MuJoCo…”, and stops it. */
function cannotStart(store: Store<AppState>, err: unknown): never {
  store.set({ error: messageOf(err) });
  byId('status', HTMLElement).textContent = 'evogait cannot start in this browser: the reason is in the message box.';
  throw err;
}

async function main(): Promise<void> {
  const query = settingsFromQuery(location.search, DEFAULT_SETTINGS);
  const store = createStore<AppState>(initialState(query.settings, query.workers ?? defaultWorkerCount()));
  // Text, never markup: messages carry words from the address, MuJoCo and the server.
  store.subscribe((s) => (errorBox.textContent = s.error));
  byId('error-close', HTMLButtonElement).addEventListener('click', () => store.set({ error: '' }));
  if (query.errors.length) store.set({ error: `Some settings in the address were left out:\n${query.errors.join('\n')}` });

  // Browser storage opens while MuJoCo loads; without it the page works, but keeps nothing.
  const storageOpening = SavedRuns.open().then(
    (storage) => ({ storage, unavailable: '' }),
    (err: unknown) => ({ storage: undefined, unavailable: `browser storage is unavailable here (${messageOf(err)})` }),
  );

  const { storage, unavailable } = await storageOpening;
  const autosave = new Autosave(
    storage,
    unavailable,
    () => {
      const run = session.currentRun;
      const result = session.snapshot();
      return run && result ? { run, result, workers: store.get().workers } : undefined;
    },
    (saved) => store.set({ saved }),
    () => {
      if (gallery.isOpen) void gallery.refresh();
    },
  );

  const modelsBase = modelsBaseOf(document.baseURI);
  const session = new EvolutionSession({
    store,
    createEvaluator: (workers, onProgress) => new WebWorkerPool({ modelsBase, workers, onProgress }),
    onRunChanged: (run) => autosave.save(run),
  });

  let replay: Replay;
  try {
    replay = new Replay(await loadMujocoInBrowser(), browserCharacterSource(modelsBase));
    // A visitor whose system asks for reduced motion sees the character hold its pose until Play replay.
    replay.paused = matchMedia('(prefers-reduced-motion: reduce)').matches;
  } catch (err) {
    cannotStart(store, err);
  }

  const hud = new Hud();
  const chart = new FitnessChart(byId('chart', HTMLElement));
  const onFrame = (frame: FrameInfo): void => {
    const body = document.body;
    if (body.dataset.ready !== 'true') {
      const mark = performance.mark('evogait:first-frame');
      body.dataset.ready = 'true';
      // For the curious (and the Performance panel's mark), not the header's text.
      byId('subtitle', HTMLElement).title = `first frame after ${Math.round(mark.startTime)} ms`;
    }
    body.dataset.character = frame.character;
    if (Number.isFinite(frame.fps)) body.dataset.fps = frame.fps.toFixed(1);
    hud.renderReplay(replay, performance.now(), store.get().best);
  };
  let viewer: Viewer;
  try {
    viewer = new Viewer(byId('view', HTMLCanvasElement), replay, onFrame);
  } catch (err) {
    cannotStart(store, err); // no WebGL: the page cannot show what it is for
  }

  // In a narrow window the HUD column spans the top of the view: the character is framed below it.
  const narrow = matchMedia(NARROW);
  const covering = ['hud', 'network-panel'].map((id) => byId(id, HTMLElement));
  const measureCover = (): void => viewer.setCoveredTop(narrow.matches ? Math.max(0, ...covering.filter((el) => !el.hidden).map((el) => el.getBoundingClientRect().bottom)) : 0);
  const coverObserver = new ResizeObserver(measureCover);
  for (const el of covering) coverObserver.observe(el);
  narrow.addEventListener('change', measureCover);

  const report = (r: Result<string>): void => {
    if (r.ok) store.set({ error: '', ...(r.value ? { notice: r.value } : {}) });
    else store.set({ error: r.error });
  };
  new Controls(byId('gui', HTMLElement), store, session, report, viewer.options, () => viewer.reframe());
  new ExportPanel(replay, viewer, byId('view', HTMLCanvasElement), byId('hud', HTMLElement), report);

  /** The error of the latest character load, cleared once a character loads. */
  let loadError = '';
  /** Shows the store's character; plays its best once loaded. */
  const showCharacter = async (id: string): Promise<void> => {
    try {
      if (!(await replay.showCharacter(id))) return;
      if (loadError && store.get().error === loadError) store.set({ error: '' });
      loadError = '';
      feedReplay(store.get(), true);
    } catch (err) {
      loadError = messageOf(err);
      store.set({ error: loadError });
      console.warn(err);
    }
  };

  /** Hands the best to the replay: at once when it is new to it, else from its next episode. */
  const feedReplay = (s: AppState, now: boolean): void => {
    if (!s.best || !s.bestSettings || !Number.isFinite(s.best.fitness)) {
      replay.stop();
      return;
    }
    if (s.bestSettings.character !== replay.spec?.id) return;
    // The replay is the nominal episode: with several trials, the fitness is their mean, so compare with the nominal score.
    replay.play({ genome: s.best.genome, settings: s.bestSettings, expected: score(s.best.terms, s.bestSettings.fitness) }, now);
  };

  store.subscribe((s, prev) => {
    hud.render(s, prev);
    chart.update(s.history);
    renderButtons(s);
    if (s.settings.character !== prev.settings.character) void showCharacter(s.settings.character);
    else if (s.best !== prev.best || s.bestSettings !== prev.bestSettings) feedReplay(s, s.bestSource === 'link' || !replay.item);
  });

  if (!storage) store.set({ notice: `Runs are not saved: ${unavailable}.` });
  /** The run this browser saved last, offered by “Resume saved run” while no run goes on. */
  let offer: SavedEntry | undefined;
  const gallery = new Gallery(storage, unavailable, {
    replay: (run, label) => openRun(run, label),
    resume: (run, entry) => resumeRun(run, entry.id, entry.name),
    currentGenome: () => {
      const { best, bestSettings, bestSource, history } = store.get();
      if (!best || !bestSettings || !Number.isFinite(best.fitness)) return { ok: false, error: 'There is no genome to save yet: evolve one, or open a link or a run file.' };
      const s = bestSettings;
      const name = `${s.character}-${s.fitness.command}-Z${Number(best.fitness.toPrecision(4))}`;
      return { ok: true, value: { text: genomeFileText(s, best, bestSource === 'run' ? history : []), name } };
    },
    report,
    hasRun: () => store.get().generation >= 0,
  });
  // Leaving would lose a generation that is not in storage yet (or at all): ask first.
  window.addEventListener('beforeunload', (e) => {
    if (autosave.unsaved) e.preventDefault();
  });

  /** Replays a run file's best genome, evaluated in this page, as a link's would be. */
  const openRun = async (run: LoadedRun, label: string): Promise<void> => {
    const { settings, best } = run;
    try {
      if (!(await replay.showCharacter(settings.character))) return;
      const result = replay.evaluate(best.genome, settings);
      const before = store.get();
      session.showShared({ genome: best.genome, fitness: result.fitness, terms: result.terms }, settings);
      // The replay is the nominal episode; with several trials the file's fitness is their mean,
      // so the page's evaluation is compared with the score of the file's nominal terms.
      const recorded = settings.evolution.trials > 1 ? score(best.terms, settings.fitness) : best.fitness;
      const same = Object.is(result.fitness, recorded) || !Number.isFinite(recorded);
      const changed = modelNotice(settings.character, run.file.model);
      const differs = same ? '' : `The file gives Z = ${recorded} for its best's episode; this page's evaluation gives ${result.fitness}${changed ? '.' : ' (another evogait or MuJoCo version?).'}`;
      store.set({
        shared: { settings, genome: best.genome },
        sharedFrom: label,
        error: '',
        // The status line names the file; a notice only where a run was replaced, or its model or its score differs from this page's.
        notice: [replacedRunNote(before, `to replay ${label}`), changed, differs].filter(Boolean).join(' '),
      });
      gallery.close();
    } catch (err) {
      store.set({ error: `The best genome of ${label} cannot be replayed: ${messageOf(err)}` });
    }
  };

  /** Goes on with a saved run, writing on into the entry it came from. */
  const resumeRun = (run: LoadedRun, id: string, name: string): void => {
    if (!run.resume) return;
    try {
      autosave.adoptNext(id, name);
      session.resume(run.resume);
      const changed = modelNotice(run.settings.character, run.file.model);
      if (changed) store.set({ notice: `${changed} Its scores so far are that model's; the new generations are scored on this one.` });
      buttons.resumeSaved.hidden = true;
      offer = undefined;
    } catch (err) {
      store.set({ error: `“${name}” cannot be resumed: ${messageOf(err)}` });
    }
  };

  /** Finds the run saved last (it changes as this page's runs are saved), for the button and its tooltip. */
  const refreshOffer = async (): Promise<void> => {
    offer = await autosave.latest().catch(() => undefined);
    buttons.resumeSaved.title = offer ? `${offer.name}: ${offer.character} · ${offer.command} · generation ${offer.generation}, saved ${new Date(offer.savedAt).toLocaleString()}` : '';
    renderResume(store.get());
  };
  const renderResume = (s: AppState): void => {
    buttons.resumeSaved.hidden = !offer || s.phase === 'loading' || s.generation >= 0;
  };
  await refreshOffer();
  buttons.resumeSaved.addEventListener('click', () => void resumeOffer());
  const resumeOffer = async (): Promise<void> => {
    if (!offer || !storage) return;
    const entry = offer;
    const text = await storage.read(entry.id);
    const read = text === undefined ? { ok: false as const, error: 'it is no longer in storage' } : readRunFile(text);
    if (!read.ok) store.set({ error: `The saved run “${entry.name}” cannot be resumed: ${read.error}` });
    else resumeRun(read.value, entry.id, entry.name);
  };
  if (offer) store.set({ notice: `A run saved in this browser (${offer.character} · ${offer.command} · generation ${offer.generation}, ${new Date(offer.savedAt).toLocaleString()}) can be resumed.` });
  store.subscribe((s, prev) => {
    renderResume(s);
    if (s.generation < 0 && prev.generation >= 0) {
      autosave.clear();
      void refreshOffer(); // the run just left, if it was saved
    }
    if (s.saved !== prev.saved) {
      savedLine.textContent = s.saved.note;
      savedLine.dataset.generation = String(s.saved.generation);
      savedLine.dataset.failed = String(s.saved.failed);
    }
  });

  const openLink = async (hash: string): Promise<void> => {
    if (hash === '' || hash === '#') return;
    const link = readLink(hash);
    if (!link.ok) {
      store.set({ error: `This link's genome cannot be replayed: ${link.error}. You can still evolve your own.` });
      return;
    }
    const { settings, genome } = link.value;
    try {
      if (!(await replay.showCharacter(settings.character))) return;
      const result = replay.evaluate(genome, settings);
      const before = store.get();
      session.showShared({ genome, fitness: result.fitness, terms: result.terms }, settings);
      const notices = [
        modelNotice(settings.character, link.value.model),
        linkOverAddress(settings.character),
        replacedRunNote(before, 'to replay this link'),
      ].filter(Boolean);
      store.set({ shared: link.value, sharedFrom: 'the link', error: '', ...(notices.length ? { notice: notices.join(' ') } : {}) });
    } catch (err) {
      store.set({ error: `This link's genome cannot be replayed: ${messageOf(err)}` });
    }
  };

  buttons.start.addEventListener('click', () => isEnabled(buttons.start) && session.toggle());
  buttons.step.addEventListener('click', () => isEnabled(buttons.step) && session.step());
  buttons.reset.addEventListener('click', () => session.reset());
  buttons.evolveHere.addEventListener('click', () => {
    const { shared, settings } = store.get();
    if (!shared) return;
    const problem = checkGenome(controllerShape(getCharacter(settings.character), settings.controller), shared.genome);
    if (problem) store.set({ error: `Cannot evolve from the link's genome with these settings: ${problem}` });
    else session.evolveFrom(shared.genome);
  });
  buttons.share.addEventListener('click', () => void share());
  const share = async (): Promise<void> => {
    const copied = await shareBox.offer('link');
    if (copied !== undefined) store.set({ notice: copied ? 'Link copied: it replays this genome exactly.' : 'Copy the link below: it replays this genome exactly.' });
  };
  installKeys({ toggle: () => session.toggle(), reset: () => session.reset() });
  const shareBox = new ShareBox(store, byId('share-box', HTMLElement), byId('share-url', HTMLInputElement));
  installViews(store, replay, viewer, shareBox);

  for (const gait of DEMO_GAITS) buttons.demo.add(new Option(gait.label, gait.id));
  const playDemo = async (id: string): Promise<void> => {
    const run = await loadDemoGait(id);
    if (!run.ok) store.set({ error: asSentence(run.error) });
    else await openRun(run.value, run.value.gait.name);
  };
  actOnChoice(buttons.demo);
  buttons.demo.addEventListener('change', () => {
    const id = buttons.demo.value;
    buttons.demo.value = '';
    if (id) void playDemo(id);
  });

  await showCharacter(store.get().settings.character);
  await openLink(location.hash);
  // A visitor at the bare address (no link, no settings, no run to resume) first sees a gait.
  if (!location.hash && !location.search && !offer) await playDemo(store.get().settings.character);
  window.addEventListener('hashchange', () => void openLink(location.hash));
  store.set({ phase: 'idle' });
}

/** Where the address asks for another character than the link's: the link's is replayed. */
function linkOverAddress(character: string): string {
  const asked = new URLSearchParams(location.search).getAll('character').at(-1);
  return asked && asked !== character ? `The link is for the ${character}, so the ${character} is shown, not the address's ${asked}.` : '';
}

/**
 * Start and Step are turned off while a generation runs, as a keyboard user presses them: marked
 * `aria-disabled`, not `disabled`, which would drop the focus to the page at every step.
 */
function setEnabled(button: HTMLButtonElement, enabled: boolean): void {
  button.disabled = false;
  button.setAttribute('aria-disabled', String(!enabled));
}

function isEnabled(button: HTMLButtonElement): boolean {
  return button.getAttribute('aria-disabled') !== 'true';
}

function renderButtons(s: AppState): void {
  const loading = s.phase === 'loading';
  const running = s.phase === 'running' || s.phase === 'pausing';
  setEnabled(buttons.start, !loading && s.phase !== 'pausing');
  buttons.start.textContent = s.phase === 'running' ? 'Pause' : s.phase === 'pausing' ? 'Pausing…' : s.generation >= 0 ? 'Resume' : 'Start';
  setEnabled(buttons.step, !loading && !running);
  buttons.reset.disabled = loading;
  buttons.share.disabled = !s.best || !s.bestSettings || !Number.isFinite(s.best.fitness);
  buttons.evolveHere.hidden = !(s.shared && s.bestSource === 'link');
  buttons.evolveHere.disabled = running;
}

void main().catch((err: unknown) => console.error(err));
