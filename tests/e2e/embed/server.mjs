// The embed tests' "other site": a plain static server on a second port, for pages that load
// <evogait-player> from the app's server (another origin). `node server.mjs PORT APP_ORIGIN`.
// index.html is a template: {{APP}} becomes the app's origin, {{PLAYERS}} the players given as
// JSON in the `players` query parameter ([{attribute: value}, …]), every value HTML-escaped, or
// the HTML of the `paste` parameter as it is.
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const [port, app] = [Number(process.argv[2]), process.argv[3]];
if (!Number.isInteger(port) || !/^http:\/\/localhost:\d+$/.test(app ?? '')) {
  console.error('usage: node server.mjs PORT http://localhost:APP_PORT');
  process.exit(2);
}
const here = fileURLToPath(new URL('.', import.meta.url));
const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css' };
const ATTRIBUTES = new Set(['id', 'genome', 'character', 'autoplay', 'controls', 'camera', 'aria-label']);
const escape = (v) => String(v).replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;').replace(/>/g, '&gt;');

function players(query) {
  const list = JSON.parse(query ?? '[]');
  return list
    .map((attrs) => {
      const text = Object.entries(attrs)
        .filter(([name]) => ATTRIBUTES.has(name))
        .map(([name, value]) => (value === true ? name : `${name}="${escape(value)}"`))
        .join(' ');
      return `<evogait-player ${text}></evogait-player>`;
    })
    .join('\n');
}

createServer(async (req, res) => {
  const url = new URL(req.url ?? '/', `http://localhost:${port}`);
  const name = url.pathname === '/' ? 'index.html' : url.pathname.slice(1);
  if (!/^[a-z-]+\.(html|js|css)$/.test(name)) {
    res.writeHead(404).end();
    return;
  }
  try {
    let body = await readFile(join(here, name), 'utf8');
    // `paste`: HTML put in as it is, as a teacher pastes the app's Embed snippet (a local test server only).
    const paste = url.searchParams.get('paste');
    if (name === 'index.html') body = body.replaceAll('{{APP}}', app).replace('{{PLAYERS}}', () => paste ?? players(url.searchParams.get('players')));
    res.writeHead(200, { 'content-type': TYPES[extname(name)], 'cache-control': 'no-store' }).end(body);
  } catch (err) {
    res.writeHead(err?.code === 'ENOENT' ? 404 : 400, { 'content-type': 'text/plain' }).end(String(err?.message ?? err));
  }
}).listen(port, 'localhost', () => console.log(`embed test page on http://localhost:${port}/ (app at ${app})`));
