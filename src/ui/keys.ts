/**
 * Keyboard shortcuts: space starts and pauses, backspace resets. Keys typed into a field (a
 * number box of the settings panel, the share link) are left alone.
 */
export interface KeyActions {
  toggle(): void;
  reset(): void;
}

function isTyping(target: EventTarget | null): boolean {
  if (!(target instanceof HTMLElement)) return false;
  return target.isContentEditable || target instanceof HTMLInputElement || target instanceof HTMLTextAreaElement || target instanceof HTMLSelectElement;
}

/** Installs the shortcuts; returns their removal. */
export function installKeys(actions: KeyActions, target: Window = window): () => void {
  const onKey = (e: KeyboardEvent): void => {
    if (e.defaultPrevented || e.altKey || e.ctrlKey || e.metaKey || isTyping(e.target)) return;
    if (e.key === ' ') {
      e.preventDefault(); // no page scroll, and no click of a focused button on top
      if (!e.repeat) actions.toggle();
    } else if (e.key === 'Backspace') {
      e.preventDefault();
      actions.reset();
    }
  };
  target.addEventListener('keydown', onKey);
  return () => target.removeEventListener('keydown', onKey);
}
