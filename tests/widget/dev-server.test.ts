/**
 * `npm run dev` serves the widget at the address the build gives it, so that the app's Embed
 * snippet works under the dev server too (it answered with index.html, which no page can run).
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { createServer, type ViteDevServer } from 'vite';
import { WIDGET_FILE } from '../../vite.widget.ts';

describe('the dev server', () => {
  let server: ViteDevServer;
  let origin = '';

  beforeAll(async () => {
    server = await createServer({ configFile: 'vite.config.ts', logLevel: 'silent', server: { port: 0, host: 'localhost' } });
    await server.listen();
    const address = server.httpServer!.address();
    if (!address || typeof address === 'string') throw new Error('the dev server has no port');
    origin = `http://localhost:${address.port}`;
  });
  afterAll(() => server?.close());

  it(`serves ${WIDGET_FILE} as the module that defines <evogait-player>, to pages of other local origins`, async () => {
    const response = await fetch(`${origin}/${WIDGET_FILE}`, { headers: { origin: 'http://localhost:5999' } });
    expect(response.status).toBe(200);
    expect(response.headers.get('content-type')).toMatch(/javascript/);
    expect(response.headers.get('access-control-allow-origin')).toBe('http://localhost:5999');
    expect(await response.text()).toContain('customElements.define(TAG, EvogaitPlayer)');
  });
});
