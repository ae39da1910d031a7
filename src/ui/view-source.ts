/**
 * Where a render view hears about a run: the app in another window or tab of this site
 * (BroadcastChannel, which never leaves the browser), or `evogait evolve --serve` on this
 * machine (WebSocket; the view reconnects every second while no run is served, so it can be
 * opened before the run starts and follows the next one). Every message is read by
 * `parseViewMessage`; one that does not parse is reported and dropped.
 */
import { VIEW_CHANNEL, parseViewMessage, type ViewMessage } from '../core/view-message.ts';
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

/** Follows the app's page in this browser. */
export function listenToApp(events: ViewSourceEvents): ViewSource {
  const channel = new BroadcastChannel(VIEW_CHANNEL);
  channel.onmessage = (e: MessageEvent) => {
    const m = parseViewMessage(e.data);
    if (m.ok) events.message(m.value);
    else events.status(`A message from the app was dropped: ${m.error}`, true);
  };
  events.status('Following the app in another window: start a run there.', true);
  channel.postMessage({ kind: 'hello' } satisfies ViewMessage);
  return { close: () => channel.close() };
}

/** A `?serve=` value: a ws: or wss: URL. */
export function checkServeUrl(text: string): Result<string> {
  let url: URL;
  try {
    url = new URL(text);
  } catch {
    return { ok: false, error: `serve must be a WebSocket address such as ws://127.0.0.1:8765; got ${JSON.stringify(text.slice(0, 60))}` };
  }
  if (url.protocol !== 'ws:' && url.protocol !== 'wss:') return { ok: false, error: `serve must be a ws:// or wss:// address; got ${url.protocol}` };
  return { ok: true, value: url.href };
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
