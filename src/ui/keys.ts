/**
 * Keyboard shortcuts: space starts and pauses, backspace resets. They apply only where no
 * control has the focus (the page itself, the view): a focused button, link, folder title or
 * field keeps its own keys, so space presses the button a keyboard user is on, and backspace
 * in a field deletes text.
 */
export interface KeyActions {
  toggle(): void;
  reset(): void;
}

/** Elements that take keys themselves: fields, and whatever space or enter activates. */
const CONTROLS = 'input, textarea, select, button, summary, a[href], [role="button"], [role="checkbox"], [role="tab"], [role="menuitem"], [role="slider"]';

function isOnControl(target: EventTarget | null): boolean {
  return target instanceof Element && (target.closest(CONTROLS) !== null || (target instanceof HTMLElement && target.isContentEditable));
}

/** Installs the shortcuts; returns their removal. */
export function installKeys(actions: KeyActions, target: Window = window): () => void {
  const onKey = (e: KeyboardEvent): void => {
    if (e.defaultPrevented || e.altKey || e.ctrlKey || e.metaKey || isOnControl(e.target)) return;
    if (e.key === ' ') {
      e.preventDefault(); // no page scroll
      if (!e.repeat) actions.toggle();
    } else if (e.key === 'Backspace') {
      e.preventDefault();
      actions.reset();
    }
  };
  target.addEventListener('keydown', onKey);
  return () => target.removeEventListener('keydown', onKey);
}
