/**
 * `evogait evolve --serve PORT`: the headless run, watched live from browser views. A WebSocket
 * server (the `ws` package) on this machine's loopback address sends each view the run's best
 * after every generation, as the same messages the app sends its view windows
 * (src/core/view-message.ts), and while competing starts run, how far they are, in words. A view that connects late gets every message sent so far first,
 * so it knows the whole run. Only pages served from this machine (a loopback origin) may
 * connect; other origins are refused with close code 1008. Views send nothing that is read: a
 * client whose frames are malformed or too large is dropped, and the run goes on (an error on
 * a socket with no listener would end the process, and the run with it).
 */
import { WebSocketServer, type WebSocket } from 'ws';
import { modelFingerprintOf } from '../characters/registry.ts';
import { encodeGenomeFragment } from '../core/genome-url.ts';
import type { Settings } from '../core/settings.ts';
import type { BestMessage, ProgressMessage, ViewMessage } from '../core/view-message.ts';
import type { Progress } from '../evaluate/evolution.ts';

/** Where the server listens: this machine only. */
export const SERVE_HOST = '127.0.0.1';

/** The largest message a view may send (it has nothing to say; ws's default is 100 MiB). */
const MAX_VIEW_MESSAGE_BYTES = 4096;

/** True for a browser origin on this machine (or none: a program that is not a browser page). */
export function isLoopbackOrigin(origin: string | undefined): boolean {
  if (origin === undefined) return true;
  try {
    const host = new URL(origin).hostname;
    return host === 'localhost' || host === '127.0.0.1' || host === '[::1]' || host.endsWith('.localhost');
  } catch {
    return false;
  }
}

export class ViewServer {
  /** Every message published so far, for views that connect later. */
  private readonly sent: string[] = [];

  private constructor(
    private readonly server: WebSocketServer,
    readonly port: number,
  ) {
    server.on('connection', (socket: WebSocket, request) => {
      socket.on('error', () => socket.terminate());
      if (!isLoopbackOrigin(request.headers.origin)) {
        socket.close(1008, 'only pages on this machine may watch this run');
        return;
      }
      for (const text of this.sent) socket.send(text);
    });
  }

  /** Listens on `port` (0 picks a free one); rejects with a readable reason when it cannot. */
  static start(port: number): Promise<ViewServer> {
    return new Promise((resolve, reject) => {
      const server = new WebSocketServer({ host: SERVE_HOST, port, maxPayload: MAX_VIEW_MESSAGE_BYTES });
      server.once('listening', () => {
        const address = server.address();
        resolve(new ViewServer(server, typeof address === 'object' && address ? address.port : port));
      });
      server.once('error', (err: NodeJS.ErrnoException) => {
        server.close();
        reject(new Error(err.code === 'EADDRINUSE' ? `port ${port} is in use; pick another with --serve` : `cannot serve on port ${port}: ${err.message}`));
      });
    });
  }

  /** The address views connect to. */
  get url(): string {
    return `ws://${SERVE_HOST}:${this.port}`;
  }

  /** Views connected now. */
  get views(): number {
    return this.server.clients.size;
  }

  /** Sends `message` to every view, and keeps it for those that connect later. */
  publish(message: ViewMessage): void {
    const text = JSON.stringify(message);
    this.sent.push(text);
    for (const socket of this.server.clients) if (socket.readyState === socket.OPEN) socket.send(text);
  }

  /** Closes every connection and stops listening. */
  close(): Promise<void> {
    for (const socket of this.server.clients) socket.close(1001, 'the run is over');
    return new Promise((resolve) => this.server.close(() => resolve()));
  }
}

/** The message for a generation's progress: its summary and the best so far. */
export function generationMessage(settings: Settings, p: Progress): BestMessage {
  return {
    kind: 'best',
    generation: p.generation,
    fitness: p.bestSoFar.fitness,
    genome: encodeGenomeFragment(settings, p.bestSoFar.genome, modelFingerprintOf(settings.character)),
    summary: { generation: p.generation, best: p.best, mean: p.mean, sigma: p.sigma },
  };
}

/** The message for a generation of a start that competes with others (`starts` > 1): words, since it may be dropped. */
export function startsMessage(settings: Settings, p: Progress): ProgressMessage {
  const { starts, startsGenerations } = settings.evolution;
  return {
    kind: 'progress',
    text: `Choosing among ${starts} starts: start ${(p.start ?? 0) + 1}, generation ${p.generation} of ${startsGenerations}, best Z = ${Number(p.bestSoFar.fitness.toPrecision(6))}`,
  };
}

/** Resolves at the first SIGINT or SIGTERM. */
export function untilStopped(): Promise<void> {
  return new Promise((resolve) => {
    const done = () => {
      process.off('SIGINT', done);
      process.off('SIGTERM', done);
      resolve();
    };
    process.once('SIGINT', done);
    process.once('SIGTERM', done);
  });
}
