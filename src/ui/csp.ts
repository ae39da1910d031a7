/**
 * The Content-Security-Policy the built app ships (as a `<meta>` that vite.config.ts adds at
 * build time). Everything comes from the app's own origin; nothing inline, no plugins, no
 * <base>, no forms. The exceptions, each for a reason:
 * - `'wasm-unsafe-eval'`: compiling MuJoCo's WebAssembly (no `'unsafe-eval'`: the build replaces
 *   the `new Function` calls of MuJoCo's embind glue, see wasm/vite-no-eval.ts);
 * - `data:` images and fonts: the empty favicon and lil-gui's icon font, which are data URLs.
 * The dev server gets no policy: Vite injects the CSS of JS modules as inline <style> there.
 */
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "style-src 'self'",
  "img-src 'self' data:",
  "font-src 'self' data:",
  "connect-src 'self'",
  "worker-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');
