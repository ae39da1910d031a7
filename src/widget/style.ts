/**
 * The player's look, as one constructed stylesheet shared by every player's shadow root:
 * adopted stylesheets need no <style> element, so a page's `style-src` need not allow inline
 * styles. Page authors size the element (`width`, `height`) and may style the parts
 * (`::part(scene|message|controls|network)`).
 */
const CSS = `
:host { display: inline-block; position: relative; width: 480px; max-width: 100%; height: 320px; vertical-align: top;
  font: 13px/1.35 system-ui, sans-serif; color: #1d232a; contain: content; }
:host([hidden]) { display: none; }
.frame { display: flex; flex-direction: column; width: 100%; height: 100%; background: #dde6ee;
  border-radius: 6px; overflow: hidden; box-sizing: border-box; }
.stage { position: relative; flex: 1 1 auto; min-height: 0; }
.scene { display: block; width: 100%; height: 100%; touch-action: none; }
.scene:focus-visible { outline: 2px solid #2a6fdb; outline-offset: -2px; }
.message { position: absolute; inset: 0; margin: 0; padding: 1em; display: flex; align-items: center;
  justify-content: center; text-align: center; white-space: pre-wrap; overflow-wrap: anywhere; overflow: auto; }
.message[hidden], .bar[hidden], .network[hidden] { display: none; }
.message.error { background: #fde8e8; color: #8a1c1c; }
.message.note { inset: auto 0 0 0; padding: 0.4em 0.8em; font-size: 12px; background: rgb(255 255 255 / 0.85);
  pointer-events: none; }
.network { flex: 0 0 42%; min-height: 0; display: flex; flex-direction: column; padding: 4px 6px;
  background: rgb(255 255 255 / 0.92); font-size: 11px; box-sizing: border-box; }
.network > * { flex: 1 1 auto; }
.bar { display: flex; gap: 4px; align-items: center; padding: 4px 6px; background: rgb(255 255 255 / 0.86); }
.bar button { font: inherit; padding: 1px 8px; border: 1px solid #9aa6b2; border-radius: 4px; background: #f6f8fa; cursor: pointer; }
.bar button:disabled { opacity: 0.5; cursor: default; }
.clock { margin-left: auto; color: #4a5561; font-variant-numeric: tabular-nums; }
`;

let sheet: CSSStyleSheet | undefined;

export function playerStyles(): CSSStyleSheet {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
  }
  return sheet;
}
