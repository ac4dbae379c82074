// The built page (dist/) served on 127.0.0.1, and Debian's Chromium headless to open
// it: the shared start of the scripts that measure or picture the page (wasm_bench,
// latency, map_bench, screenshot). The server refuses paths out of DIST (403) and
// answers a missing file with 404; .js goes as text/javascript, which a module worker
// needs.
// The end-to-end test serves it from a sub-path (`base`), as a deployment may. Also the
// measures two scripts share: a quantile, and the busy time after a slider move.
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

// The q-quantile of xs (the element at ⌊q n⌋ of the sorted values).
export const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };

// One step of the stiffness slider (up or down) and the main thread's busy time after
// its `input` event [ms]: the event's handler, plus the frame that runs the chain and
// redraws, up to the first task after it (setTimeout 0).
export const busyAfterSliderStep = (page, up) => page.evaluate(async (up) => {
  const el = document.querySelector('[data-testid=slider-stiffness_n_m]');
  const t0 = performance.now();
  if (up) el.stepUp(); else el.stepDown();
  el.dispatchEvent(new Event('input', { bubbles: true }));
  const handler = performance.now() - t0;
  const [frame, end] = await new Promise((r) => requestAnimationFrame((ts) => setTimeout(() => r([ts, performance.now()]), 0)));
  return handler + (end - Math.max(frame, t0 + handler));
}, up);
