/**
 * Where a render view hears about a run: the app in another window or tab of this site
 * (BroadcastChannel, which never leaves the browser), or `evogait evolve --serve` on this
 * machine (WebSocket; the view reconnects every second while no run is served, so it can be
 * opened before the run starts and follows the next one). Every message is read by
 * `parseViewMessage`; one that does not parse is reported and dropped.
 */
import { VIEW_CHANNEL, parseViewMessage, type ViewMessage } from '../core/view-message.ts';
import { quote } from '../core/quote.ts';
import type { Result } from '../core/settings.ts';

/** Seconds between connection attempts to a server that is not (or no longer) there. */
const RECONNECT_MS = 1000;

export interface ViewSourceEvents {
  message(m: ViewMessage): void;
  /** A line for the status: connected, waiting, or why a message was dropped. */
  status(text: string, connected: boolean): void;
}

export interface ViewSource {
  close(): void;
}

/**
 * Follows an app page in this browser: the one whose `source` is `app` (its View button opens the
 * view so), else the first that posts. Other pages' messages are passed over, so two pages that
 * run at once do not take turns in one view. Once the page followed is gone (closed or reloaded,
 * which gives it a new source), the view follows the next page that posts.
 */
export function listenToApp(events: ViewSourceEvents, app?: string): ViewSource {
  const channel = new BroadcastChannel(VIEW_CHANNEL);
  let followed = app;
  channel.onmessage = (e: MessageEvent) => {
    const m = parseViewMessage(e.data);
    if (!m.ok) {
      events.status(`A message from the app was dropped: ${m.error}`, true);
      return;
    }
    const message = m.value;
    if (message.kind === 'hello') return; // another view's
    if (message.source !== undefined) {
      followed ??= message.source;
      if (message.source !== followed) return;
      if (message.kind === 'end' && message.gone) followed = undefined;
    }
    events.message(message);
  };
  events.status('Following the app in another window: start a run there.', true);
  channel.postMessage({ kind: 'hello', ...(app === undefined ? {} : { source: app }) } satisfies ViewMessage);
  return { close: () => channel.close() };
}

/** The hosts a view may connect to: those its Content-Security-Policy (view.html) allows, this machine's. */
export const SERVE_HOSTS: readonly string[] = ['127.0.0.1', 'localhost'];

/**
 * A `?serve=` value: a ws: URL on this machine, as `evogait evolve --serve` prints it. Any other
 * the page's policy would block without a word, and the view would wait for nothing.
 */
export function checkServeUrl(text: string): Result<string> {
  let url: URL;
  try {
    url = new URL(text);
  } catch {
    return { ok: false, error: `serve must be a WebSocket address such as ws://127.0.0.1:8765; got ${quote(text)}` };
  }
  if (url.protocol !== 'ws:') return { ok: false, error: `serve must be a ws:// address, such as ws://127.0.0.1:8765; got ${quote(url.protocol)}` };
  if (!SERVE_HOSTS.includes(url.hostname)) {
    return { ok: false, error: `serve must be an address on this machine (${SERVE_HOSTS.join(' or ')}), where evogait evolve --serve listens; got ${quote(url.hostname)}` };
  }
  return { ok: true, value: url.href };
}

/** An `?app=` value (absent: undefined, follow the first page that posts): an app page's source. */
export function checkAppSource(text: string | null): Result<string | undefined> {
  if (text === null) return { ok: true, value: undefined };
  if (!/^[0-9a-f]{1,64}$/.test(text)) return { ok: false, error: `app must name an app page by the hex digits its View button gives; got ${quote(text)}` };
  return { ok: true, value: text };
}

/** Follows `evogait evolve --serve` at `url`. */
export function listenToServer(url: string, events: ViewSourceEvents): ViewSource {
  let socket: WebSocket | undefined;
  let timer: ReturnType<typeof setTimeout> | undefined;
  let closed = false;
  const connect = (): void => {
    if (closed) return;
    const ws = new WebSocket(url);
    socket = ws;
    ws.onopen = () => events.status(`Connected to the run at ${url}.`, true);
    ws.onmessage = (e: MessageEvent) => {
      const m = parseViewMessage(typeof e.data === 'string' ? e.data : '');
      if (m.ok) events.message(m.value);
      else events.status(`A message from ${url} was dropped: ${m.error}`, true);
    };
    ws.onclose = (e: CloseEvent) => {
      if (closed) return;
      const why = e.code === 1008 && e.reason ? ` (${e.reason})` : '';
      events.status(`Waiting for a run at ${url}${why}: start one with evogait evolve --serve.`, false);
      timer = setTimeout(connect, RECONNECT_MS);
    };
  };
  connect();
  return {
    close() {
      closed = true;
      clearTimeout(timer);
      socket?.close();
    },
  };
}
