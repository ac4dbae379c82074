// The built page (dist/) served on 127.0.0.1, and Debian's Chromium headless to open
// it: the shared start of the scripts that measure or picture the page (wasm_bench,
// latency, map_bench, screenshot). The server refuses paths out of DIST (403) and
// answers a missing file with 404; .js goes as text/javascript, which a module worker
// needs.
// The end-to-end test serves it from a sub-path (`base`), as a deployment may.
//   const { origin, browser, close } = await openDist(DIST);  …  await close();
//   openDist(DIST, { base: '/some/sub/path/' }): the page at origin, `host` without it
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const here = dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(join(here, 'package.json'))('playwright-core');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.svg': 'image/svg+xml' };

export async function openDist(distArg, { base = '/' } = {}) {
  const dist = resolve(distArg ?? join(here, '../dist'));
  const server = createServer(async (req, res) => {
    const path = new URL(req.url, 'http://127.0.0.1').pathname;
    if (!path.startsWith(base)) { res.writeHead(404); res.end(); return; }
    const rel = normalize(path.slice(base.length) || 'index.html');
    if (rel.startsWith('..')) { res.writeHead(403); res.end(); return; }
    try {
      const body = await readFile(join(dist, rel));
      res.writeHead(200, { 'content-type': types[extname(rel)] ?? 'application/octet-stream' });
      res.end(body);
    } catch { res.writeHead(404); res.end(); }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--headless', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  const host = `http://127.0.0.1:${server.address().port}`;
  return {
    host,
    origin: `${host}${base}`,
    browser,
    close: async () => { await browser.close(); server.close(); },
  };
}
