import { spawn } from 'node:child_process';
import { connect, type Socket } from 'node:net';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import { WebSocket } from 'ws';
import { ViewServer, isLoopbackOrigin } from '../../src/cli/serve.ts';
import type { ViewMessage } from '../../src/core/view-message.ts';

let server: ViewServer | undefined;
afterEach(async () => {
  await server?.close();
  server = undefined;
});

/** Connects and collects `n` messages, or the close code when the server refuses. */
function listen(url: string, n: number, origin?: string): Promise<{ messages: ViewMessage[]; closed?: number }> {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, origin ? { origin } : {});
    const messages: ViewMessage[] = [];
    ws.on('message', (data) => {
      messages.push(JSON.parse(String(data)) as ViewMessage);
      if (messages.length === n) {
        ws.close();
        resolve({ messages });
      }
    });
    ws.on('close', (code) => resolve({ messages, closed: code }));
    ws.on('error', reject);
  });
}

const root = new URL('../..', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'evogait-serve-'));

/** Runs the CLI (asynchronously: a server in this process must go on answering meanwhile). */
function evogait(...args: string[]): Promise<{ code: number | null; err: string }> {
  return new Promise((resolve) => {
    const child = spawn(process.execPath, ['--import', 'tsx', 'src/cli/main.ts', ...args], { cwd: root, stdio: ['ignore', 'ignore', 'pipe'] });
    let err = '';
    child.stderr.on('data', (d: Buffer) => (err += d));
    child.on('close', (code) => resolve({ code, err }));
  });
}

/** A WebSocket connection by hand, upgraded, so that it can send what no client library would. */
function rawUpgrade(port: number): Promise<Socket> {
  return new Promise((resolve, reject) => {
    const socket = connect(port, '127.0.0.1', () => {
      socket.write(`GET / HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n`);
    });
    socket.once('data', (d) => (String(d).startsWith('HTTP/1.1 101') ? resolve(socket) : reject(new Error(String(d)))));
    socket.on('error', reject);
  });
}

const best = (generation: number): ViewMessage => ({ kind: 'best', generation, fitness: generation / 2, genome: `genome=G${generation}` });

describe('evolve --serve', () => {
  it('sends a late view every message so far, then the new ones', async () => {
    server = await ViewServer.start(0);
    expect(server.url).toBe(`ws://127.0.0.1:${server.port}`);
    server.publish(best(0));
    server.publish(best(1));
    const late = listen(server.url, 4, 'http://localhost:5173');
    await expect.poll(() => server!.views).toBe(1);
    server.publish(best(2));
    server.publish({ kind: 'end', reasons: ['reached maxGenerations = 2'] });
    const { messages } = await late;
    expect(messages).toEqual([best(0), best(1), best(2), { kind: 'end', reasons: ['reached maxGenerations = 2'] }]);
  });

  it('drops a view that sends a malformed or oversized frame, and goes on serving the others', async () => {
    server = await ViewServer.start(0);
    server.publish(best(0));
    // A frame from a client without its mask: ws raises an error on that socket, which used to end the process.
    const raw = await rawUpgrade(server.port);
    const rawClosed = new Promise((resolve) => raw.on('close', resolve));
    raw.write(Buffer.from([0x81, 0x02, 0x68, 0x69]));
    await rawClosed;
    const big = new WebSocket(server.url);
    await new Promise((resolve) => big.on('open', resolve));
    const bigClosed = new Promise<number>((resolve) => big.on('close', resolve));
    big.send(new Uint8Array(64 * 1024));
    expect(await bigClosed).toBe(1009); // message too big
    expect(await listen(server.url, 1)).toEqual({ messages: [best(0)] });
  });

  it('refuses pages of other sites with close code 1008', async () => {
    server = await ViewServer.start(0);
    server.publish(best(0));
    const refused = await listen(server.url, 1, 'https://elsewhere.example');
    expect(refused).toEqual({ messages: [], closed: 1008 });
  });

  it('says when the port is taken', async () => {
    server = await ViewServer.start(0);
    await expect(ViewServer.start(server.port)).rejects.toThrow(`port ${server.port} is in use; pick another with --serve`);
  });

  it('counts only this machine as a loopback origin', () => {
    for (const o of [undefined, 'http://localhost:5173', 'http://127.0.0.1:8080', 'http://[::1]:3000', 'http://app.localhost']) expect(isLoopbackOrigin(o), String(o)).toBe(true);
    for (const o of ['https://example.org', 'null', 'http://localhost.example.org', 'file://']) expect(isLoopbackOrigin(o), o).toBe(false);
  });

  it('tells views how far the competing starts are, then sends the kept start\'s generations', async () => {
    // A free port for the command: taken here, then released.
    const probe = await ViewServer.start(0);
    const port = probe.port;
    await probe.close();
    const cli = spawn(
      process.execPath,
      ['--import', 'tsx', 'src/cli/main.ts', 'evolve', '--serve', String(port), '--character', 'monoped', '--starts', '2', '--starts-generations', '1', '--generations', '2', '--population', '4', '--seconds', '0.5', '--workers', '0', '--seed', '3', '--out', join(dir, 'starts.json'), '--quiet'],
      { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] },
    );
    try {
      await new Promise<void>((resolve) => cli.stdout.on('data', (d: Buffer) => String(d).includes('serving the run') && resolve()));
      // Every message so far comes first (the backlog), then the live ones, up to the end.
      const { messages: all } = await listen(`ws://127.0.0.1:${port}`, 8);
      const kinds = all.map((m) => m.kind);
      // Generations 0 and 1 of each start in words, then the kept start's 0 … 2 and the end.
      expect(kinds).toEqual(['progress', 'progress', 'progress', 'progress', 'best', 'best', 'best', 'end']);
      expect(all[0]).toMatchObject({ kind: 'progress', text: expect.stringMatching(/^Choosing among 2 starts: start 1, generation 0 of 1, best Z = /) });
      expect(all[3]).toMatchObject({ kind: 'progress', text: expect.stringMatching(/^Choosing among 2 starts: start 2, generation 1 of 1, /) });
      expect(all.slice(4, 7).map((m) => (m.kind === 'best' ? m.generation : -1))).toEqual([0, 1, 2]);
    } finally {
      cli.kill('SIGTERM');
    }
  }, 120_000);

  it('stops on a terminate signal as on Ctrl-C: the views are told and the run file is written', async () => {
    const probe = await ViewServer.start(0);
    const port = probe.port;
    await probe.close();
    const out = join(dir, 'terminated.json');
    const cli = spawn(
      process.execPath,
      ['--import', 'tsx', 'src/cli/main.ts', 'evolve', '--serve', String(port), '--character', 'monoped', '--no-preset', '--generations', '500', '--stall-window', '500', '--population', '8', '--seconds', '5', '--workers', '0', '--seed', '4', '--out', out, '--quiet'],
      { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] },
    );
    const exited = new Promise<number | null>((resolve) => cli.on('close', resolve));
    try {
      await new Promise<void>((resolve) => cli.stdout.on('data', (d: Buffer) => String(d).includes('serving the run') && resolve()));
      const messages: ViewMessage[] = [];
      const ws = new WebSocket(`ws://127.0.0.1:${port}`);
      ws.on('message', (data) => {
        messages.push(JSON.parse(String(data)) as ViewMessage);
        if (messages.length === 2) cli.kill('SIGTERM'); // mid-run
      });
      expect(await exited).toBe(0);
      expect(messages.at(-1)).toEqual({ kind: 'end', reasons: ['stopped by the user'] });
      const run = JSON.parse(readFileSync(out, 'utf8')) as { stopReasons: { reason: string }[] };
      expect(run.stopReasons.map((r) => r.reason)).toEqual(['aborted']);
    } finally {
      cli.kill('SIGKILL');
    }
  }, 120_000);

  it('refuses a bad or taken port before any work starts', async () => {
    const bad = await evogait('evolve', '--serve', '70000', '--workers', '0');
    expect(bad.code).not.toBe(0);
    expect(bad.err).toContain('--serve must be a port number from 1 to 65535');
    server = await ViewServer.start(0);
    const taken = await evogait('evolve', '--serve', String(server.port), '--workers', '0', '--generations', '1', '--population', '4', '--seconds', '1', '--out', join(dir, 'taken.json'));
    expect(taken).toEqual({ code: 2, err: `error: port ${server.port} is in use; pick another with --serve\n` });
  });
});
