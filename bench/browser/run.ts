/**
 * `npm run bench:browser`: the single-thread episode benchmark of `npm run bench` in a Chromium
 * Web Worker (Debian's Chromium, headless, driven by Playwright), next to the same workload in
 * Node and natively, in the same run. Builds bench/browser/ with Vite into a temporary folder
 * (outside the repository, so no build output lands where ESLint or git look), serves it with
 * `vite preview`, and writes the "browser" section of bench/results.json.
 *
 * Per character, Node measures first, Chromium right after on the very same workload, then
 * native, so that drift of a shared machine shows in all three alike. Options as `npm run bench` (--quick,
 * --characters, --reps, --no-native, --no-install, --out); the worker-scaling ones are ignored.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import os, { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser } from '@playwright/test';
import { build, preview, type PreviewServer } from 'vite';
import { parseArgsOrExit, TARGETS, type BenchConfig } from '../config.ts';
import type { CharacterMeasure, MeasureOptions, Workload } from '../measure.ts';
import { machine, machineLines, measureNodeAndNative, type NativeOutcome, type NodeCharacter } from '../node-side.ts';
import { writeSection } from '../results.ts';
import { fmt, fmtSummary, fmtTarget, meets } from '../stats.ts';
import { renderTable, type Table } from '../table.ts';

const DEFAULT_OUT = fileURLToPath(new URL('../results.json', import.meta.url));
const CONFIG_FILE = fileURLToPath(new URL('./vite.config.ts', import.meta.url));
const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
const MiB = 2 ** 20;

type BenchWindow = { evogaitBench(request: { workload: Workload; options: MeasureOptions }): Promise<{ measure: CharacterMeasure; userAgent: string }> };

interface Pair {
  node: NodeCharacter;
  chromium: CharacterMeasure;
}

async function main(): Promise<void> {
  const config = parseArgsOrExit(process.argv.slice(2), DEFAULT_OUT);
  const log = (line: string) => process.stderr.write(`  … ${line}\n`);
  const started = Date.now();
  const m = machine();
  for (const line of machineLines(m)) console.log(line);

  const outDir = mkdtempSync(join(tmpdir(), 'evogait-bench-browser-'));
  log(`building bench/browser with Vite into ${outDir}`);
  await build({ configFile: CONFIG_FILE, build: { outDir } });
  let server: PreviewServer | undefined;
  let browser: Browser | undefined;
  const pairs: Pair[] = [];
  let chromiumVersion = '';
  let userAgent = '';
  let native: NativeOutcome = { ok: false, reason: 'not run' };
  try {
    server = await preview({ configFile: CONFIG_FILE, build: { outDir }, preview: { host: '127.0.0.1', port: 4190, strictPort: false } });
    const url = server.resolvedUrls?.local[0];
    if (!url) throw new Error('vite preview is not listening');
    browser = await chromium.launch({
      executablePath: CHROMIUM,
      headless: true,
      args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update'],
    });
    chromiumVersion = browser.version();
    console.log(`chromium ${chromiumVersion} (${CHROMIUM}), headless, 1 Web Worker`);
    console.log(`mode: ${config.quick ? 'quick (a smoke run: figures mean little)' : 'full'}; ${config.reps} repetitions after a ${config.warmupSeconds} s warm-up; episodes of ${config.seconds} s; characters ${config.characters.join(', ')}\n`);
    const page = await browser.newPage();
    page.on('console', (msg) => log(`chromium: ${msg.text()}`));
    page.on('pageerror', (err) => log(`chromium page error: ${err.message}`));
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { state: 'attached' });

    const options: MeasureOptions = { reps: config.reps, bareRunsPerRep: config.bareRunsPerRep, warmupSeconds: config.warmupSeconds };
    // Per character: Node, then Chromium on the same workload, then native.
    const measured = await measureNodeAndNative(config, log, async (node) => {
      log(`${node.workload.character}: Chromium`);
      const r = await page.evaluate((request) => (window as unknown as BenchWindow).evogaitBench(request), { workload: node.workload, options });
      userAgent = r.userAgent;
      pairs.push({ node, chromium: r.measure });
    });
    native = measured.native;
  } finally {
    await browser?.close();
    await server?.close();
    rmSync(outDir, { recursive: true, force: true });
  }
  m.loadAverageEnd = os.loadavg().map((x) => Math.round(x * 100) / 100);

  for (const t of [ratioTable(config, pairs), targetTable(pairs, native)]) console.log(`${renderTable(t)}\n`);
  console.log(`load average at end ${m.loadAverageEnd.join(' ')} (${m.availableParallelism} cores): a load near or above the core count means other jobs shared the machine and the figures are noisy.`);

  const targets = pairs.map(({ node, chromium }) => {
    const n = native.ok ? native.characters[node.measure.character] : undefined;
    const value = n ? chromium.full.stepsPerSecond.median / n.episodes.median : NaN;
    return { measure: 'full episodes per core ÷ native C bare stepping (Chromium Web Worker)', character: node.measure.character, value, op: '≥', target: TARGETS.perCoreOverNativeChromium, met: meets(value, '≥', TARGETS.perCoreOverNativeChromium) };
  });
  writeSection(config.out, 'browser', {
    timestamp: new Date().toISOString(),
    wallSeconds: (Date.now() - started) / 1000,
    config,
    machine: m,
    chromium: { version: chromiumVersion, path: CHROMIUM, userAgent },
    native: native.ok ? { ok: true, python: native.pythonVersion, mujoco: native.mujoco, numpy: native.numpy } : { ok: false, reason: native.reason },
    characters: Object.fromEntries(
      pairs.map(({ node, chromium }) => {
        const n = native.ok ? native.characters[node.measure.character] : undefined;
        return [
          node.measure.character,
          {
            chromium,
            node: node.measure,
            native: n ?? null,
            chromiumOverNode: {
              bare: chromium.bare.stepsPerSecond.median / node.measure.bare.stepsPerSecond.median,
              full: chromium.full.stepsPerSecond.median / node.measure.full.stepsPerSecond.median,
              episodes: chromium.episodes.episodesPerSecond.median / node.measure.episodes.episodesPerSecond.median,
            },
            chromiumOverNative: n ? { bare: chromium.bare.stepsPerSecond.median / n.bare.median, full: chromium.full.stepsPerSecond.median / n.episodes.median } : null,
          },
        ];
      }),
    ),
    targets,
  });
  console.log(`wrote ${config.out}`);
}

function ratioTable(config: BenchConfig, pairs: Pair[]): Table {
  const ratio = (a: number, b: number) => fmt(a / b);
  return {
    title: `Chromium Web Worker vs Node, one thread, the same workload (${config.genomes} genomes, ${config.seconds} s episodes), steps/s or episodes/s`,
    header: ['character', 'bare Chromium', 'bare Node', 'C/N', 'full-length Chromium', 'full-length Node', 'C/N', 'episodes/s Chromium', 'episodes/s Node', 'C/N'],
    rows: pairs.map(({ node: { measure: n }, chromium: c }) => [
      n.character,
      fmtSummary(c.bare.stepsPerSecond),
      fmtSummary(n.bare.stepsPerSecond),
      ratio(c.bare.stepsPerSecond.median, n.bare.stepsPerSecond.median),
      fmtSummary(c.full.stepsPerSecond),
      fmtSummary(n.full.stepsPerSecond),
      ratio(c.full.stepsPerSecond.median, n.full.stepsPerSecond.median),
      fmtSummary(c.episodes.episodesPerSecond),
      fmtSummary(n.episodes.episodesPerSecond),
      ratio(c.episodes.episodesPerSecond.median, n.episodes.episodesPerSecond.median),
    ]),
    notes: ['bare: the fixed control sequence; full-length: episodes that no fall ends early; episodes/s: the default settings. C/N = Chromium ÷ Node.'],
  };
}

function targetTable(pairs: Pair[], native: NativeOutcome): Table {
  return {
    title: 'Chromium Web Worker against bare stepping and native C',
    header: ['character', 'full ÷ bare', 'overhead µs/step', 'of it, eligibility test', 'bare WASM/native', 'per core ÷ native', 'WASM heap'],
    rows: pairs.map(({ node, chromium: c }) => {
      const n = native.ok ? native.characters[node.measure.character] : undefined;
      return [
        c.character,
        `${fmtTarget(c.fullOverBare, '≥', TARGETS.fullOverBare)} [${fmt(c.fullOverBareRange.min)}–${fmt(c.fullOverBareRange.max)}]`,
        `${fmt(c.overhead.usPerStepVsReplay)} (${fmt(c.overhead.usPerStepVsBare)})`,
        fmt(c.overhead.eligibilityUsPerStep),
        n ? fmt(c.bare.stepsPerSecond.median / n.bare.median) : '–',
        n ? fmtTarget(c.full.stepsPerSecond.median / n.episodes.median, '≥', TARGETS.perCoreOverNativeChromium) : '– (no native)',
        `${fmt(c.wasmHeapBytes / MiB)} MiB`,
      ];
    }),
    notes: [
      native.ok ? `native: Python mujoco ${native.mujoco} (mujoco.rollout, one thread) in ${native.venv}, run after each Node repetition; Chromium ratios use medians` : `native comparison skipped: ${native.reason}`,
      'full ÷ bare: full-length episodes ÷ bare replay of their controls; overhead = full-length − replay µs/step (in brackets: − fixed-sequence bare);',
      '  of it, eligibility test: the CPG\'s free run that each episode begins with, timed alone beside it, ÷ the episode\'s physics steps (µs/step).',
      'per core ÷ native: full-length episode steps/s in the Web Worker ÷ native C steps/s on the same controls.',
      `replay bit-exact in Chromium: ${pairs.every((p) => p.chromium.replay.bitExact) ? 'yes' : 'NO'}.`,
    ],
  };
}

await main();
