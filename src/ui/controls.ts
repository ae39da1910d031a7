/**
 * The settings panel (lil-gui). Every value goes through the session, so through
 * `withSetting`: a value it refuses is reported with its allowed range and the control shows
 * the previous value again. Values apply when an edit is finished (Enter, blur, end of a drag),
 * not at every keystroke. Sliders are used where the schema's range is a sensible slider range;
 * elsewhere a number box, where any number can be typed and is then checked.
 *
 * Text typed into a number box goes to the session as typed, read as the address reads it.
 * lil-gui itself reads the box with parseFloat at each keystroke and clamps it to a slider's
 * range, so `12abc` became 12, `abc` was put back without a word, and 5 typed beside a slider
 * ending at 2 became 2.
 */
import GUI, { type Controller } from 'lil-gui';
import { characterIds, characters } from '../characters/registry.ts';
import type { CharacterId } from '../characters/types.ts';
import { COMMANDS } from '../core/fitness.ts';
import { CPG_SIZES } from '../core/network.ts';
import { SETTINGS_SCHEMA, getSetting, type Result, type Settings } from '../core/settings.ts';
import type { EvolutionSession } from './session.ts';
import type { ViewOptions } from './viewer.ts';
import type { AppState } from './state.ts';
import type { Store } from './store.ts';
import { actOnChoice } from './dom.ts';
import { labelOf } from './setting-labels.ts';

/** Windows this narrow have the panel closed, and the HUD across the view's top (page.css lays the page out to match); the panel may be opened. */
export const NARROW = '(max-width: 720px)';

interface SettingControl {
  name: string;
  slider?: boolean;
}

const FITNESS: SettingControl[] = [
  { name: 'eta' },
  { name: 'radius', slider: true },
  { name: 'max-steps' },
  { name: 'speed', slider: true },
  { name: 'seconds' },
  { name: 'fall-factor', slider: true },
];

const EVOLUTION: SettingControl[] = [
  { name: 'population' },
  { name: 'mutation-probability', slider: true },
  { name: 'tournament-size' },
  { name: 'seed' },
];

export class Controls {
  private readonly gui: GUI;
  /** What the controllers display, by setting name. */
  private readonly values: Record<string, unknown> = {};
  private readonly bySetting = new Map<string, Controller>();
  private readonly population: Controller;
  private readonly fallHeight: Controller;
  /** Settings whose typed text was just applied: lil-gui's own finish of the same edit is dropped. */
  private readonly typedApplied = new Set<string>();

  constructor(
    container: HTMLElement,
    private readonly store: Store<AppState>,
    private readonly session: EvolutionSession,
    private readonly report: (result: Result<string>) => void,
    view: ViewOptions,
    reframe: () => void,
  ) {
    // lil-gui would inject its styles as a <style> element, which the Content-Security-Policy
    // refuses (no 'unsafe-inline'); page.css imports them as a file instead.
    this.gui = new GUI({ container, title: 'settings', width: 270, injectStyles: false });
    // And close as the window becomes narrow (a phone turned, a window resized): open, it covers the HUD's buttons.
    const narrow = matchMedia(NARROW);
    if (narrow.matches) this.gui.close();
    narrow.addEventListener('change', () => narrow.matches && this.gui.close());
    const s = store.get().settings;

    const who = this.gui.addFolder('character and command');
    this.values.character = s.character;
    const characterOptions = Object.fromEntries(characterIds.map((id) => [characters[id].label, id]));
    this.track('character', who.add(this.values, 'character', characterOptions).name('character')).onFinishChange((v: string) => this.apply('character', () => session.setCharacter(v)));
    this.values.command = s.fitness.command;
    this.track('command', who.add(this.values, 'command', [...COMMANDS]).name('command')).onFinishChange((v: string) => this.apply('command', () => session.setSetting('command', v)));
    who.add({ preset: () => this.apply('', () => session.loadPreset()) }, 'preset').name('load preset (character × command)');

    const fitness = this.gui.addFolder('fitness');
    for (const c of FITNESS) this.addSetting(fitness, c);
    this.values.fallHeight = this.spec().fallHeight;
    this.fallHeight = fitness.add(this.values, 'fallHeight').name('fall height (m, per character)').disable();

    const evolution = this.gui.addFolder('evolution strategy');
    for (const c of EVOLUTION) this.addSetting(evolution, c);
    this.population = this.bySetting.get('population')!;
    this.values.neurons = s.controller.neurons;
    this.track('neurons', evolution.add(this.values, 'neurons', [...CPG_SIZES]).name(labelOf('neurons'))).onFinishChange((v: number) => this.apply('neurons', () => session.setSetting('neurons', v)));
    this.values.workers = store.get().workers;
    this.addNumberBox('workers', evolution.add(this.values, 'workers').name(labelOf('workers')), (v) => session.setWorkers(v));

    const viewFolder = this.gui.addFolder('view').close();
    viewFolder.add(view, 'followCamera').name('follow camera');
    viewFolder.add(view, 'showTarget').name('show target');
    viewFolder.add({ reframe }, 'reframe').name('frame the character');

    this.sync();
    store.subscribe((next, prev) => {
      if (next.settings !== prev.settings || next.workers !== prev.workers) this.sync();
    });
  }

  /** Shows the store's settings in every control. */
  sync(): void {
    const { settings, workers } = this.store.get();
    for (const name of this.bySetting.keys()) this.values[name] = this.read(settings, name, workers);
    this.values.fallHeight = this.spec().fallHeight;
    this.population.name(`${labelOf('population')} (0 = ${this.spec().defaultPopulation})`);
    for (const c of [...this.bySetting.values(), this.fallHeight]) c.updateDisplay();
  }

  private addSetting(folder: GUI, c: SettingControl): void {
    const spec = SETTINGS_SCHEMA[c.name];
    this.values[c.name] = getSetting(this.store.get().settings, c.name);
    const controller = c.slider && spec.kind === 'number' ? folder.add(this.values, c.name, spec.min, spec.max) : folder.add(this.values, c.name);
    this.addNumberBox(c.name, controller.name(labelOf(c.name)), (v) => this.session.setSetting(c.name, v));
  }

  /** A number box (and slider) whose edits go to `change`: a drag or arrow key as a number, typed text as text. */
  private addNumberBox(name: string, controller: Controller, change: (value: unknown) => Result<string>): void {
    this.track(name, controller).onFinishChange((v: unknown) => {
      if (!this.typedApplied.has(name)) this.apply(name, () => change(v));
    });
    const input = controller.domElement.querySelector('input');
    if (!input) return;
    let typed = false;
    input.addEventListener('input', () => (typed = true));
    // Captured on the row, so it runs before lil-gui's blur handler puts its parsed value in the box.
    controller.domElement.addEventListener(
      'blur',
      () => {
        if (!typed) return;
        typed = false;
        this.typedApplied.add(name);
        setTimeout(() => this.typedApplied.delete(name)); // after lil-gui's finish of this edit
        this.apply(name, () => change(input.value));
      },
      true,
    );
  }

  private track(name: string, controller: Controller): Controller {
    this.bySetting.set(name, controller);
    controller.domElement.dataset.setting = name; // a stable handle for tests
    // A dropdown applies the option chosen, not each one that arrow keys pass (a character load each).
    const select = controller.domElement.querySelector('select');
    const display = controller.domElement.querySelector('.lil-display');
    if (select) actOnChoice(select, () => display && (display.textContent = select.selectedOptions[0]?.textContent ?? ''));
    return controller;
  }

  /** Runs a change; on refusal shows why and puts the control back. */
  private apply(name: string, change: () => Result<string>): void {
    const result = change();
    // The settings' own refusals name them as the address does ("max-steps must be …"): here, as the panel does.
    this.report(!result.ok && name && result.error.startsWith(`${name} `) ? { ok: false, error: `${labelOf(name)}${result.error.slice(name.length)}` } : result);
    if (!result.ok && name) {
      this.values[name] = this.read(this.store.get().settings, name, this.store.get().workers);
      this.bySetting.get(name)?.updateDisplay();
    }
  }

  private read(settings: Settings, name: string, workers: number): unknown {
    if (name === 'character') return settings.character;
    if (name === 'workers') return workers;
    return getSetting(settings, name);
  }

  private spec() {
    return characters[this.store.get().settings.character as CharacterId];
  }
}
