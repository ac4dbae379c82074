// Times the page's 32 × 32 map of full runs in headless Chromium (by default the speed
// suite's map-32x32: the paper preset, μ at v_rel, the default axes, the amplitude
// reading; `brakevib suite` times it natively) with 1, 2 and 4 map workers (navigator.hardwareConcurrency set to workers + 1 before the
// page starts), and counts the main thread's long tasks (> 50 ms) while each map runs.
// Prints one JSON line per worker count.
//   node scripts/map_bench.mjs DIST [REPEAT] [WORKERS,…] [QUERY] [METRIC]
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const here = dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(join(here, 'package.json'))('playwright-core');
const [distArg, repeatArg = '3', countsArg = '1,2,4', queryArg = 'preset=paper-cast-iron&friction_speed=relative', metric = 'amplitude'] = process.argv.slice(2);
const dist = resolve(distArg ?? join(here, '../dist'));
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.svg': 'image/svg+xml' };
const server = createServer(async (req, res) => {
  const rel = normalize(new URL(req.url, 'http://127.0.0.1').pathname.slice(1) || 'index.html');
  try {
    res.writeHead(200, { 'content-type': types[extname(rel)] ?? 'application/octet-stream' });
    res.end(await readFile(join(dist, rel)));
  } catch { res.writeHead(404); res.end(); }
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--headless', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
});
const cellsDone = () => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0);
try {
  for (const workers of countsArg.split(',').map(Number)) {
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    await page.addInitScript((n) => {
      Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => n });
      window.__long = [];
      new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(e.duration); })
        .observe({ type: 'longtask', buffered: true });
    }, workers + 1);
    const query = `${queryArg}&view=friction`;
    await page.goto(`http://127.0.0.1:${server.address().port}/index.html?${query}`, { waitUntil: 'load' });
    await page.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) >= 1024, null, { timeout: 60000 });
    const runs = [];
    let long = [];
    let place = '';
    for (let r = 0; r < Number(repeatArg); r++) {
      // The full-run map, then the instant growth map in between, so every run starts afresh.
      await page.evaluate(() => { window.__long = []; });
      const t0 = await page.evaluate(() => performance.now());
      await page.getByTestId('map-metric').selectOption(metric);
      await page.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) < 1024, null, { timeout: 10000 }).catch(() => {});
      await page.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) >= 1024, null, { timeout: 120000, polling: 5 });
      runs.push(Math.round((await page.evaluate(() => performance.now())) - t0));
      long = long.concat(await page.evaluate(() => window.__long));
      place = await page.getByTestId('canvas-stability-map').getAttribute('data-computed-on');
      await page.getByTestId('map-metric').selectOption('growth');
      await page.waitForFunction(cellsDone, null, { timeout: 10000 });
    }
    console.log(JSON.stringify({ workers, metric, computed_on: place, map_ms: runs, long_tasks: long.length, longest_task_ms: Math.round(Math.max(0, ...long)) }));
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}
