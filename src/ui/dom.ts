/** The few DOM helpers every page module needs. */

/** The element with this id, of this type; throws naming the page and the id when the markup lacks it. */
export function byId<T extends HTMLElement>(id: string, type: new () => T = HTMLElement as unknown as new () => T, page = 'index.html'): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`${page} lacks #${id}`);
  return el;
}

/** An error's message, for a person: an Error's text, or the thrown value as a string. */
export function messageOf(err: unknown): string {
  return err instanceof Error ? err.message : String(err);
}
