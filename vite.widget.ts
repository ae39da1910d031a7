/**
 * The `<evogait-player>` build: after the app's build, one more pass writes the custom element as
 * one standalone ES module, `evogait-player.js`, beside the app in the same folder. It is an app
 * build with a script entry rather than a library build, because a library build inlines every
 * asset (MuJoCo's 9 MB .wasm would become base64 in the module); here the .wasm is emitted under
 * `assets/` (the same hashed file the app uses) and found relative to the module
 * (`new URL(…, import.meta.url)` under the relative base). The models come from the app's
 * `models/` folder beside it.
 */
import { resolve } from 'node:path';
import { build, type Plugin } from 'vite';
import { mujocoWithoutEval } from './wasm/vite-no-eval.ts';

export const WIDGET_ENTRY = 'src/widget/index.ts';
export const WIDGET_FILE = 'evogait-player.js';

/**
 * Under the dev server the widget is its source module, served at the address the build would
 * give it, so that the app's Embed snippet works there too (the dev server answered that address
 * with index.html, which a page cannot run as a module: the player stayed empty and silent).
 */
export function widgetDevServer(): Plugin {
  return {
    name: 'evogait:widget-dev',
    apply: 'serve',
    configureServer(server) {
      server.middlewares.use((req, _res, next) => {
        const [path, query] = (req.url ?? '').split('?');
        if (path === `/${WIDGET_FILE}`) req.url = `/${WIDGET_ENTRY}${query ? `?${query}` : ''}`;
        next();
      });
    },
  };
}

export function widgetBuild(): Plugin {
  let root = '';
  let outDir = '';
  let sourcemap: boolean | 'inline' | 'hidden' = false;
  return {
    name: 'evogait:widget',
    apply: (config, env) => env.command === 'build' && !config.build?.ssr,
    configResolved(config) {
      root = config.root;
      outDir = resolve(config.root, config.build.outDir);
      sourcemap = config.build.sourcemap;
    },
    async closeBundle() {
      await build({
        configFile: false,
        root,
        base: './',
        logLevel: 'warn',
        publicDir: false,
        plugins: [mujocoWithoutEval()],
        build: {
          outDir,
          emptyOutDir: false,
          copyPublicDir: false,
          target: 'es2022',
          sourcemap,
          rolldownOptions: {
            input: resolve(root, WIDGET_ENTRY),
            preserveEntrySignatures: 'strict',
            output: { entryFileNames: WIDGET_FILE, codeSplitting: false, format: 'es' },
          },
        },
      });
    },
  };
}
