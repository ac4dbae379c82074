// Times the page's 32 × 32 map of full runs in headless Chromium (by default the speed
// suite's map-32x32: the paper preset, μ at v_rel, the default axes, the amplitude
// reading; `brakevib suite` times it natively) with 1, 2 and 4 map workers (navigator.hardwareConcurrency set to workers + 1 before the
// page starts), and counts the main thread's long tasks (> 50 ms) while each map runs.
// Prints one JSON line per worker count.
//   node scripts/map_bench.mjs DIST [REPEAT] [WORKERS,…] [QUERY] [METRIC]
import { openDist } from './dist_browser.mjs';

const [distArg, repeatArg = '3', countsArg = '1,2,4', queryArg = 'preset=paper-cast-iron&friction_speed=relative', metric = 'amplitude'] = process.argv.slice(2);
const { origin, browser, close } = await openDist(distArg);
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
    await page.goto(`${origin}index.html?${query}`, { waitUntil: 'load' });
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
  await close();
}
