/**
 * The box under Share and Embed: the best's share link or embed code on one line, for a reader
 * whose clipboard is refused. It follows the best as it changes (a new generation's, a gallery
 * pick, a shipped gait), so what it shows is never an earlier genome's.
 */
import { embedSnippet } from './embed.ts';
import { copyText, shareLink } from './share.ts';
import type { AppState } from './state.ts';
import type { Store } from './store.ts';

export type ShareKind = 'link' | 'embed';

export class ShareBox {
  /** What the box shows while open. */
  private kind: ShareKind | undefined;

  constructor(
    private readonly store: Store<AppState>,
    private readonly box: HTMLElement,
    private readonly field: HTMLInputElement,
  ) {
    store.subscribe((s, prev) => {
      if (this.kind && (s.best !== prev.best || s.bestSettings !== prev.bestSettings)) this.render();
    });
  }

  /**
   * Shows the best's link or embed code and copies it (the embed code with its line break);
   * where the clipboard is refused, selects the box's text. Undefined without a best, else
   * whether it was copied.
   */
  async offer(kind: ShareKind): Promise<boolean | undefined> {
    this.kind = kind;
    const text = this.render();
    if (text === undefined) return undefined;
    const copied = await copyText(text);
    if (!copied) this.field.select();
    return copied;
  }

  private render(): string | undefined {
    const { best, bestSettings } = this.store.get();
    if (!best || !bestSettings) {
      this.box.hidden = true;
      this.kind = undefined;
      return undefined;
    }
    const text = this.kind === 'embed' ? embedSnippet(document.baseURI, bestSettings, best.genome) : shareLink(location.href, bestSettings, best.genome);
    // An input drops line breaks: one line in the box.
    this.field.value = text.replace(/\n/g, ' ');
    this.field.setAttribute('aria-label', this.kind === 'embed' ? 'embed code' : 'share link');
    this.box.hidden = false;
    return text;
  }
}
