import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { getCharacter } from '../../src/characters/registry.ts';

const root = new URL('../..', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'evogait-cli-'));

function evogait(...args: string[]) {
  const r = spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/main.ts', ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

describe('evogait CLI', () => {
  const out = join(dir, 'run.json');

  it('evolves and writes a run file', () => {
    const r = evogait('evolve', '--character', 'monoped', '--population', '8', '--generations', '2', '--seconds', '1', '--workers', '1', '--seed', '5', '--out', out);
    expect(r.err).toMatch(/gen 2\/2 best/);
    expect(r.err).toMatch(/start 3\/3 · gen 2\/2 best/); // the monoped's preset begins with 3 starts
    expect(r.code, r.err).toBe(0);
    const run = JSON.parse(readFileSync(out, 'utf8'));
    expect(run.format).toBe('evogait-run');
    expect(run.seed).toBe(5);
    expect(run.settings.character).toBe('monoped');
    expect(run.history.map((h: { generation: number }) => h.generation)).toEqual([0, 1, 2]);
    expect(Object.keys(run.history[0]).sort()).toEqual(['best', 'generation', 'mean', 'sigma']);
    expect(run.best.url).toMatch(/^#genome=/);
    expect(run.best.genome.length).toBeGreaterThan(10);
    expect(run.stats.evaluations).toBe(3 * 24); // each start: 8 initial + 2 × 8 offspring
    expect(run.starts.best).toHaveLength(3);
    expect(run.stats.steps).toBeGreaterThan(0);
    expect(run.operators.stepSizeRule).toBe('bounded');
  });

  it('stops at a wall-time cap, after the generation in flight, as a run whose budget is spent', () => {
    const capped = join(dir, 'capped.json');
    // A cap of 6 ms: generation 0 alone takes longer, so no generation follows it.
    const r = evogait('evolve', '--character', 'monoped', '--starts', '1', '--population', '8', '--generations', '50', '--seconds', '1', '--workers', '1', '--max-minutes', '0.0001', '--out', capped);
    expect(r.code, r.err).toBe(0);
    expect(r.out).toMatch(/stopped: wall-time cap of 0\.000100 min reached \(\d+ s\)/);
    const run = JSON.parse(readFileSync(capped, 'utf8'));
    expect(run.history).toHaveLength(1);
    expect(run.stopReasons.map((x: { reason: string }) => x.reason)).toEqual(['wallTime']);
    // The cap is on the run's whole wall time: resumed, the spent run makes no generation.
    const resumed = evogait('evolve', '--resume', capped, '--max-minutes', '0.0001', '--out', join(dir, 'capped-resumed.json'));
    expect(resumed.code, resumed.err).toBe(0);
    expect(JSON.parse(readFileSync(join(dir, 'capped-resumed.json'), 'utf8')).history).toHaveLength(1);
    // The competing starts end at the cap too: the pick is among those begun.
    const startsCapped = join(dir, 'starts-capped.json');
    const withStarts = evogait('evolve', '--character', 'monoped', '--starts', '3', '--population', '8', '--generations', '50', '--seconds', '1', '--workers', '1', '--max-minutes', '0.0001', '--out', startsCapped);
    expect(withStarts.code, withStarts.err).toBe(0);
    const started = JSON.parse(readFileSync(startsCapped, 'utf8'));
    // One start begun: none were compared, so the file has no starts record, and replay reads it.
    expect(started.starts).toBeUndefined();
    expect(started.history).toHaveLength(1);
    expect(evogait('replay', startsCapped)).toMatchObject({ code: 0, err: '' });
    expect(evogait('evolve', '--max-minutes', '0').err).toMatch(/^error: .*--max-minutes must be a number > 0/);
  });

  it('replays a run file, its URL and a bare fragment to the same terms, and writes a trajectory', () => {
    const run = JSON.parse(readFileSync(out, 'utf8'));
    const traj = join(dir, 'traj.json');
    const fromFile = evogait('replay', out, '--trajectory', traj);
    expect(fromFile.code, fromFile.err).toBe(0);
    expect(fromFile.out).toContain(`fitness Z`);
    expect(fromFile.out).toContain(run.best.fitness.toFixed(4));
    const fromUrl = evogait('replay', `https://example.org/evogait/${run.best.url}`);
    const fromFragment = evogait('replay', run.best.url.slice(1));
    expect(fromUrl.out).toBe(fromFile.out.split('\nwrote')[0] + '\n');
    expect(fromFragment.out).toBe(fromUrl.out);
    const t = JSON.parse(readFileSync(traj, 'utf8'));
    expect(t.model).toBe('monoped.xml');
    expect(t.qpos.length).toBe(run.best.terms.physicsSteps);
    expect(t.ctrl.length).toBe(t.qpos.length);
    expect(t.timestep).toBeGreaterThan(0);
  });

  it('warns when a run file no longer replays to the terms it recorded, and only then', () => {
    expect(evogait('replay', out).err).not.toMatch(/warning/);
    // The committed fixture too: it replays to its record (distance, ΣZ and steps, to the bit).
    expect(evogait('replay', join(root, 'tests/fixtures/run-monoped.json')).err).toBe('');
    const run = JSON.parse(readFileSync(out, 'utf8'));
    run.best.terms.distance += 0.25; // as if the model had changed since the run
    const stale = join(dir, 'stale.json');
    writeFileSync(stale, JSON.stringify(run));
    const r = evogait('replay', stale);
    expect(r.code, r.err).toBe(0);
    expect(r.err).toMatch(/^warning: this replay differs from the run's record \(distance -?\d+\.\d{3} m, recorded -?\d+\.\d{3} m\): the character's model or evogait's episode code changed/);
  });

  it('records the model it evolved on, and warns when a run file was made on another version of it', () => {
    const run = JSON.parse(readFileSync(out, 'utf8'));
    const current = getCharacter('monoped').modelFingerprint;
    expect(run.model).toBe(current);
    run.model = '0badf00d';
    const older = join(dir, 'older-model.json');
    writeFileSync(older, JSON.stringify(run));
    const r = evogait('replay', older);
    expect(r.code, r.err).toBe(0);
    expect(r.err).toContain(`warning: it was evolved on another version of the monoped model (fingerprint 0badf00d; this evogait's is ${current}), so it may move differently`);
    run.model = 'not hex';
    writeFileSync(older, JSON.stringify(run));
    expect(evogait('replay', older).err).toMatch(/^error: .*model fingerprint must be eight hex digits/);
  });

  it('refuses bad input with a one-line reason and a non-zero exit, never a stack trace', () => {
    const bad = join(dir, 'bad.json');
    writeFileSync(bad, '{"format": "something-else"}');
    for (const args of [['replay', '#genome=AAAA'], ['replay', 'genome=%%%'], ['replay', bad], ['replay', join(dir, 'missing.json')]]) {
      const r = evogait(...args);
      expect(r.code, args.join(' ')).toBe(2);
      expect(r.err.trim().split('\n')).toHaveLength(1);
      expect(r.err).toMatch(/^error: /);
      expect(r.err).not.toMatch(/\bat .*\.ts:\d+/);
    }
    const array = join(dir, 'array.json');
    writeFileSync(array, '[1, 2, 3]');
    const run = JSON.parse(readFileSync(out, 'utf8'));
    run.best.genome[0] = 1e40;
    const huge = join(dir, 'huge.json');
    writeFileSync(huge, JSON.stringify(run));
    const said: [string[], string][] = [
      [['replay', array], `error: ${array}: a run file holds a JSON object\n`],
      [['replay', bad], `error: ${bad}: not an evogait run file (format is "something-else", expected "evogait-run")\n`],
      [['replay', huge], `error: ${huge}: the best genome of the run file must be a list of at most 4096 numbers, each within a float32's range (±3.4e38)\n`],
      [['replay', 'genome='], 'error: the link carries no genome\n'],
      [['replay', 'https://example.org/evogait/'], 'error: the address https://example.org/evogait/ has no #genome=… fragment: copy the whole link that Share gives\n'],
    ];
    for (const [args, message] of said) expect(evogait(...args), args.join(' ')).toEqual({ code: 2, out: '', err: message });
    // A pasted link's stray space or line break is no part of it.
    expect(evogait('replay', ` ${run.best.url}\n`).out).toBe(evogait('replay', run.best.url).out);
    // Settings that cannot go together are refused as a bad value is, before any worker starts.
    const conflicts: [string[], string][] = [
      [['--character', 'biped', '--mirror', 'swap', '--neurons', '3'], 'error: the swap mirror needs 0 or 4 CPG neurons'],
      [['--character', 'monoped', '--mirror', 'antiphase'], 'error: a mirrored controller needs a left and a right'],
      [['--character', 'monoped', '--symmetry', '1'], 'error: the symmetry weight scores left–right pairs of joints'],
    ];
    for (const [args, start] of conflicts) {
      const r = evogait('evolve', ...args, '--out', join(dir, 'conflict.json'));
      expect(r, args.join(' ')).toMatchObject({ code: 2, out: '' });
      expect(r.err.startsWith(start), r.err).toBe(true);
      expect(existsSync(join(dir, 'conflict.json'))).toBe(false);
    }
    const flag = evogait('evolve', '--eta', '-3', '--out', join(dir, 'x.json'));
    expect(flag.code).toBe(2);
    expect(flag.err).toMatch(/eta must be a number from 0 to 10; got -3/);
    const unknown = evogait('evolve', '--bogus', '1');
    expect(unknown.code).toBe(2);
    expect(unknown.err).toMatch(/unknown option '--bogus'/);
    const choice = evogait('evolve', '--character', 'hexapod');
    expect(choice.err).toMatch(/Allowed choices are monoped, biped, quadruped/);
    expect(choice.code).toBe(2);
  });

  it('refuses, before any work, to write where it cannot or should not, and keeps the file it would replace', () => {
    const before = readFileSync(out, 'utf8');
    const tiny = ['--character', 'monoped', '--starts', '1', '--population', '4', '--generations', '1', '--seconds', '0.5', '--workers', '0', '--quiet'];
    const again = evogait('evolve', ...tiny, '--out', out);
    expect(again).toEqual({ code: 2, out: '', err: `error: --out ${out} exists; evolve would replace it: give another --out, --resume ${out} to go on with that run, or --overwrite to replace it\n` });
    expect(readFileSync(out, 'utf8')).toBe(before);
    const replaced = join(dir, 'replaced.json');
    writeFileSync(replaced, before);
    expect(evogait('evolve', ...tiny, '--out', replaced, '--overwrite').code).toBe(0);
    expect(JSON.parse(readFileSync(replaced, 'utf8')).settings.evolution.populationSize).toBe(4);
    const cases: [string, RegExp][] = [
      [join(dir, 'no-such-folder', 'run.json'), /^error: --out .*run\.json: there is no folder .*no-such-folder\n$/],
      [dir, /^error: --out .* is a folder; give a file name\n$/],
      ['/dev/null', /^error: --out \/dev\/null is not a regular file; give a file name\n$/],
      // A name the file system refuses, and a folder that takes no files: found before the run, not at its first save.
      [join(dir, `${'a'.repeat(250)}.json`), /^error: --out .*\.json: cannot write a file there: ENAMETOOLONG/],
      // (As root /proc passes the access check and refuses the file; otherwise the check refuses it.)
      ['/proc/evogait-run.json', /^error: --out \/proc\/evogait-run\.json: cannot write (a file there: |in \/proc)/],
    ];
    for (const [path, reason] of cases) {
      const r = evogait('evolve', ...tiny, '--out', path, '--overwrite');
      expect(r.code, path).toBe(2);
      expect(r.err).toMatch(reason);
    }
    expect(readdirSync(dir).filter((f) => f.endsWith('.tmp')), 'no temporary file is left by a refusal').toEqual([]);
    // replay's outputs: never the file it replays, and a folder that is there.
    const self = evogait('replay', out, '--trajectory', out);
    expect(self).toMatchObject({ code: 2, err: `error: --trajectory ${out} is the file being replayed; give another file\n` });
    expect(readFileSync(out, 'utf8')).toBe(before);
    expect(evogait('replay', out, '--export', join(dir, 'no-such-folder', 'm.glb')).err).toMatch(/^error: --export .*: there is no folder/);
    expect(evogait('evolve', ...tiny, '--workers', '1000').err).toMatch(/--workers must be an integer from 0 to 64/);
  });

  it('hands bench its options: its usage for --help, its refusal for an unknown one', () => {
    const help = evogait('bench', '--help');
    expect(help.code, help.err).toBe(0);
    expect(help.out + help.err).toMatch(/^usage: .*bench\/run\.ts \[--quick\]/m);
    const unknown = evogait('bench', '--bogus');
    expect(unknown.code).toBe(2);
    expect(unknown.err).toMatch(/^unknown option --bogus/);
  });

  it('resumes a saved run to the same result as an uninterrupted one', () => {
    // One start: a run that ends while its starts compete cannot be resumed (below).
    const common = ['--character', 'monoped', '--population', '8', '--seconds', '1', '--workers', '1', '--seed', '9', '--quiet', '--starts', '1'];
    const straight = join(dir, 'straight.json');
    const split = join(dir, 'split.json');
    expect(evogait('evolve', ...common, '--generations', '4', '--out', straight).code).toBe(0);
    expect(evogait('evolve', ...common, '--generations', '2', '--out', split).code).toBe(0);
    const resumed = evogait('evolve', '--resume', split, '--generations', '4', '--workers', '2', '--quiet');
    expect(resumed.code, resumed.err).toBe(0);
    const a = JSON.parse(readFileSync(straight, 'utf8'));
    const b = JSON.parse(readFileSync(split, 'utf8'));
    for (const key of ['history', 'best', 'state', 'settings']) expect(b[key], key).toEqual(a[key]);
    expect(b.stats.evaluations).toBe(a.stats.evaluations);
    expect(b.stats.steps).toBe(a.stats.steps);
    // A cap below the generation reached would rewrite the file as a run that went past its cap.
    expect(evogait('evolve', '--resume', split, '--generations', '3', '--quiet')).toMatchObject({
      code: 2,
      err: `error: --generations 3 is below the generation the run in ${split} has reached (4): give more to go on, or replay the file\n(run with --help for usage)\n`,
    });
    expect(JSON.parse(readFileSync(split, 'utf8'))).toEqual(b);
    const refused = evogait('evolve', '--resume', split, '--eta', '0.5');
    expect(refused.code).toBe(2);
    expect(refused.err).toMatch(/a resumed run keeps its settings; drop --eta/);
    expect(evogait('evolve', '--resume', split, '--character', 'biped', '--no-preset').err).toMatch(/a resumed run keeps its settings; drop --character, --no-preset\n/);
    const saved = JSON.parse(readFileSync(split, 'utf8'));
    saved.best.genome.pop();
    const misfit = join(dir, 'misfit.json');
    writeFileSync(misfit, JSON.stringify(saved));
    const short = evogait('evolve', '--resume', misfit, '--generations', '5', '--quiet');
    expect(short).toMatchObject({ code: 2, err: expect.stringMatching(/^error: .*misfit\.json: its best genome does not fit the monoped: the genome has \d+ genes; .* needs \d+\n$/) });
    expect(JSON.parse(readFileSync(misfit, 'utf8'))).toEqual(saved);
    // The file of the first test ended at generation 2, while its 3 starts competed until 50.
    const midStarts = evogait('evolve', '--resume', out, '--generations', '4', '--workers', '1', '--quiet');
    expect(midStarts.code).toBe(2); // refused before any work, as any input is
    expect(midStarts.err).toMatch(/while its 3 independent starts still competed/);
    expect(JSON.parse(readFileSync(out, 'utf8')).history).toHaveLength(3); // the file is kept as it was
  });

  it('through npm run, reads and writes paths from the folder it was called in', () => {
    const here = mkdtempSync(join(tmpdir(), 'evogait-cwd-'));
    writeFileSync(join(here, 'gait.json'), readFileSync(join(root, 'public/genomes/monoped-forward.json')));
    const npm = (...args: string[]) => spawnSync('npm', ['run', '-s', '--prefix', root, ...args], { cwd: here, encoding: 'utf8', timeout: 120_000 });
    const r = npm('evogait', '--', 'replay', 'gait.json', '--trajectory', 'motion.json');
    expect(r.status, r.stderr).toBe(0);
    expect(existsSync(join(here, 'motion.json'))).toBe(true);
    expect(existsSync(join(root, 'motion.json'))).toBe(false);
  });

  it('piped into a reader that stops early, goes on quietly to its end: the files asked for are written', () => {
    const motion = join(dir, 'piped-motion.json');
    const r = spawnSync('bash', ['-c', `"${process.execPath}" --import tsx src/cli/main.ts replay public/genomes/monoped-forward.json --trajectory ${motion} | head -1; exit \${PIPESTATUS[0]}`], { cwd: root, encoding: 'utf8', timeout: 120_000 });
    expect(r.stdout).toMatch(/^monoped · forward/);
    expect(r.stderr).toBe(''); // no "Unhandled 'error' event … EPIPE"
    expect(r.status).toBe(0);
    expect(existsSync(motion)).toBe(true);
    // An evolution whose progress reader has gone evolves to the end, and its file says so.
    const piped = join(dir, 'piped.json');
    const run = spawnSync('bash', ['-c', `"${process.execPath}" --import tsx src/cli/main.ts evolve --character monoped --starts 1 --population 4 --generations 6 --seconds 0.5 --workers 0 --out ${piped} 2>&1 | head -1; exit \${PIPESTATUS[0]}`], { cwd: root, encoding: 'utf8', timeout: 120_000 });
    expect(run.status, run.stderr).toBe(0);
    const file = JSON.parse(readFileSync(piped, 'utf8')) as { history: unknown[]; stopReasons: { reason: string }[] };
    expect(file.history).toHaveLength(7);
    expect(file.stopReasons.map((x) => x.reason)).toEqual(['maxGenerations']);
  });

  it('a stop signal a few seconds after the first stops at once, the generations finished kept', async () => {
    const out = join(dir, 'forced.json');
    // Generations of several seconds: 800 episodes of 10 s, none ended early by a fall (800 k steps).
    const cli = spawn(process.execPath, ['bin/evogait.js', 'evolve', '--character', 'monoped', '--no-preset', '--generations', '50', '--population', '800', '--seconds', '10', '--fall-grace', '10', '--workers', '1', '--out', out], { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
    let err = '';
    cli.stderr.on('data', (d: Buffer) => (err += String(d)));
    const exited = new Promise<number | null>((resolve) => cli.on('close', resolve));
    try {
      await Promise.race([new Promise<void>((resolve) => cli.stderr.on('data', () => /gen 0\//.test(err) && resolve())), exited.then(() => expect.fail(`ended before its first generation: ${err}`))]);
      cli.kill('SIGINT');
      await new Promise((resolve) => setTimeout(resolve, 2200));
      cli.kill('SIGINT');
      expect(await exited).toBe(130);
      expect(err).toMatch(/stopped at once, the generation in flight lost: .*forced\.json holds the generations before it/);
      expect(JSON.parse(readFileSync(out, 'utf8')).history).toHaveLength(1); // generation 0
    } finally {
      cli.kill('SIGKILL');
    }
  }, 120_000);

  it('a run whose every evaluation failed exits 1 and claims no best; its replay says there is no record to compare', () => {
    const failed = join(dir, 'all-failed.json');
    // A deadline of 1 ms: every batch is abandoned, every evaluation fails.
    const r = evogait('evolve', '--character', 'monoped', '--starts', '1', '--population', '4', '--generations', '3', '--seconds', '0.5', '--workers', '1', '--deadline', '1', '--out', failed);
    expect(r.code).toBe(1);
    expect(r.err).toMatch(/error: the run stopped: every evaluation of generation 0 failed/);
    expect(r.out).toMatch(/^best: none, no evaluation succeeded$/m);
    expect(r.out).not.toMatch(/travelled/);
    const replayed = evogait('replay', failed);
    expect(replayed.code).toBe(0);
    expect(replayed.err).toBe(`note: the run in ${failed} scored no genome (every evaluation failed): this is its first, replayed with nothing to compare\n`);
  });

  it('through npm run, Ctrl-C pressed twice still stops the run as it can and writes its file', async () => {
    const out = join(dir, 'interrupted.json');
    // Its own process group, as a terminal's foreground job: Ctrl-C signals every process in it (npm, the shell, node).
    const cli = spawn('npm', ['run', '-s', '--prefix', root, 'evolve', '--', '--character', 'monoped', '--no-preset', '--generations', '500', '--stall-window', '500', '--population', '32', '--seconds', '5', '--workers', '1', '--out', out], { cwd: root, detached: true, stdio: ['ignore', 'pipe', 'pipe'] });
    let output = '';
    cli.stdout.on('data', (d: Buffer) => (output += String(d)));
    cli.stderr.on('data', (d: Buffer) => (output += String(d)));
    // Once its output closes: node, the last of the group, has ended.
    const closed = new Promise<void>((resolve) => cli.on('close', () => resolve()));
    try {
      await new Promise<void>((resolve) => cli.stderr.on('data', (d: Buffer) => /gen 1\//.test(String(d)) && resolve()));
      process.kill(-cli.pid!, 'SIGINT');
      // Pressed again while the generation in flight (32 episodes, about a second) is finished; the
      // main thread is free (a worker evaluates), so each signal is handled as it comes.
      await new Promise((resolve) => setTimeout(resolve, 50));
      process.kill(-cli.pid!, 'SIGINT');
      await closed;
      // (npm itself ends by the signal, as a shell reports Ctrl-C: status 130.)
      expect(output).toMatch(/stopped: stopped by the user/);
      const run = JSON.parse(readFileSync(out, 'utf8')) as { stopReasons: { reason: string }[] };
      expect(run.stopReasons.map((r) => r.reason)).toEqual(['aborted']);
    } finally {
      try {
        process.kill(-cli.pid!, 'SIGKILL');
      } catch {
        // gone already
      }
    }
  }, 120_000);

  it("the analysis scripts refuse a source they cannot read, on stderr, exiting 2", () => {
    const script = (...args: string[]) => spawnSync(process.execPath, ['--import', 'tsx', 'scripts/assess.ts', ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 });
    expect(script(join(dir, 'nope.json'))).toMatchObject({ status: 2, stderr: expect.stringContaining('nope.json: no such file') });
    expect(script()).toMatchObject({ status: 2, stderr: 'give one or more run files or genome links\n' });
  });

  it('has --help', () => {
    const r = evogait('evolve', '--help');
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/--character <id>/);
    expect(r.out).toMatch(/--generations <value>/);
  });
});
