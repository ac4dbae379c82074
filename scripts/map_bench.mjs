// Times the page's 32 × 32 map of full runs in headless Chromium (by default the speed
// suite's map-32x32: the paper preset, μ at v_rel, the default axes, the amplitude
// reading; `brakevib suite` times it natively) with 1, 2 and 4 map workers
// (navigator.hardwareConcurrency set before the page starts to the smallest count that
// starts them; 0: the machine's own count), and counts the main thread's long tasks
// (> 50 ms) and the gaps between its animation frames while each map runs. Prints one
// JSON line per worker count, with the workers the page started (`new Worker` calls,
// the diagram's own worker included where the view starts it).
//   [MOVES=n] node scripts/map_bench.mjs DIST [REPEAT] [WORKERS,…] [QUERY] [METRIC]
import { openDist, quantile, busyAfterSliderStep } from './dist_browser.mjs';

const [distArg, repeatArg = '3', countsArg = '1,2,4', queryArg = 'preset=paper-cast-iron&friction_speed=relative', metric = 'amplitude'] = process.argv.slice(2);
const { origin, browser, close } = await openDist(distArg);
const cellsDone = () => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0);
// The smallest core count for which the page starts `workers` workers
// (numerics::grid::workers_for: cores − 1, and two on two cores).
const cores = (workers) => (workers <= 1 ? workers : workers + 1);
// The frame gaps' median, 95th percentile and largest [ms].
const frameGaps = (gaps) => {
  const g = [...gaps].sort((a, b) => a - b);
  const at = (q) => (g.length ? Math.round(g[Math.min(g.length - 1, Math.floor(q * g.length))]) : null);
  return { frames: g.length, frame_gap_median_ms: at(0.5), frame_gap_p95_ms: at(0.95), frame_gap_max_ms: g.length ? Math.round(g[g.length - 1]) : null };
};
try {
  for (const workers of countsArg.split(',').map(Number)) {
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    await page.addInitScript((n) => {
      if (n > 0) Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => n });
      window.__workers = 0;
      const Native = window.Worker;
      window.Worker = class extends Native { constructor(...a) { super(...a); window.__workers += 1; } };
      window.__long = [];
      // The gaps between animation frames: how smoothly the page draws and answers while
      // the workers take the cores.
      window.__gaps = [];
      let last = 0;
      const frame = (t) => { if (last) window.__gaps.push(t - last); last = t; requestAnimationFrame(frame); };
      requestAnimationFrame(frame);
      new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(e.duration); })
        .observe({ type: 'longtask', buffered: true });
    }, cores(workers));
    const query = `${queryArg}&view=friction`;
    await page.goto(`${origin}index.html?${query}`, { waitUntil: 'load' });
    await page.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) >= 1024, null, { timeout: 60000 });
    const runs = [];
    let long = [];
    let gaps = [];
    let place = '';
    for (let r = 0; r < Number(repeatArg); r++) {
      // The full-run map, then the instant growth map in between, so every run starts afresh.
      await page.evaluate(() => { window.__long = []; window.__gaps = []; });
      const t0 = await page.evaluate(() => performance.now());
      await page.getByTestId('map-metric').selectOption(metric);
      await page.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) < 1024, null, { timeout: 10000 }).catch(() => {});
      await page.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) >= 1024, null, { timeout: 120000, polling: 5 });
      runs.push(Math.round((await page.evaluate(() => performance.now())) - t0));
      long = long.concat(await page.evaluate(() => window.__long));
      gaps = gaps.concat(await page.evaluate(() => window.__gaps));
      place = await page.getByTestId('canvas-stability-map').getAttribute('data-computed-on');
      await page.getByTestId('map-metric').selectOption('growth');
      await page.waitForFunction(cellsDone, null, { timeout: 10000 });
    }
    // With MOVES=n, n moves of the stiffness slider while a map runs (each starts the
    // map anew): the main thread's busy time after each, as scripts/latency.mjs takes it.
    const busy = [];
    for (let i = 0; i < Number(process.env.MOVES ?? 0); i++) {
      if (i === 0) {
        await page.getByTestId('map-metric').selectOption(metric);
        await page.waitForTimeout(300);
      }
      busy.push(await busyAfterSliderStep(page, i % 2 === 0));
      await page.waitForTimeout(100);
    }
    const moved = busy.length ? { moves_busy_ms: { median: Math.round(quantile(busy, 0.5)), p90: Math.round(quantile(busy, 0.9)), max: Math.round(Math.max(...busy)) } } : {};
    const started = await page.evaluate(() => ({ workers_started: window.__workers, hardware_concurrency: navigator.hardwareConcurrency }));
    console.log(JSON.stringify({ ...moved, workers, ...started, metric, computed_on: place, map_ms: runs, long_tasks: long.length, longest_task_ms: Math.round(Math.max(0, ...long)), ...frameGaps(gaps) }));
    await page.close();
  }
} finally {
  await close();
}
