/** The few DOM helpers every page module needs. */

/** The element with this id, of this type; throws naming the page and the id when the markup lacks it. */
export function byId<T extends HTMLElement>(id: string, type: new () => T = HTMLElement as unknown as new () => T, page = 'index.html'): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`${page} lacks #${id}`);
  return el;
}

/** `text` as a sentence of its own: its first letter capitalised, a full stop at its end. */
export function asSentence(text: string): string {
  return `${text.charAt(0).toUpperCase()}${text.slice(1)}.`;
}

/** An error's message, for a person: an Error's text, or the thrown value as a string. */
export function messageOf(err: unknown): string {
  return err instanceof Error ? err.message : String(err);
}

/**
 * Makes a select act on a choice, not on each key that moves through it: Chromium fires `change`
 * at every arrow key on a closed select, so a listener that loads what was picked loaded every
 * option passed on the way. A change made by keys is held (other `change` listeners do not see
 * it) until Enter or the focus leaves, then passed on as one `change`. A pick with the mouse or
 * the option list goes through at once. `onHold` runs as a change is held (to show the option
 * the keys reached where the select itself is hidden, as lil-gui hides it).
 */
export function actOnChoice(select: HTMLSelectElement, onHold: () => void = () => {}): void {
  let byKeys = false;
  let held = false;
  const release = (): void => {
    byKeys = false;
    if (!held) return;
    held = false;
    select.dispatchEvent(new Event('change', { bubbles: true }));
  };
  select.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') release();
    else if (e.key.length === 1 || /^(Arrow|Page|Home|End)/.test(e.key)) byKeys = true;
  });
  select.addEventListener('pointerdown', () => (byKeys = false));
  select.addEventListener('blur', release);
  // A capturing listener on the target runs before its other listeners: it can hold the event back.
  select.addEventListener(
    'change',
    (e) => {
      if (!byKeys || !e.isTrusted) return;
      held = true;
      e.stopImmediatePropagation();
      onHold();
    },
    true,
  );
}
