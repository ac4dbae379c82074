// How the page answers a slider, as a user feels it: the release page (dist/) in
// headless Chromium at a desktop viewport (1400 × 900). Prints (asserts nothing):
//   first result   time from navigation to the first readout [ms]
//   per view       the main thread's busy time after one `input` event of the
//                  stiffness slider: the event's handler, plus the frame that runs the
//                  chain and redraws, up to the first task after it (setTimeout 0) [ms],
//                  median / 90th percentile / max of N moves; long tasks (> 50 ms)
//                  seen by a PerformanceObserver during the moves
//   node scripts/latency.mjs [DIST] [MOVES]
import { openDist, quantile, busyAfterSliderStep } from './dist_browser.mjs';

const [distArg, movesArg = '40'] = process.argv.slice(2);
const moves = Number(movesArg);
const { origin, browser, close } = await openDist(distArg);
try {
  for (const view of ['paper', 'friction']) {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    await page.addInitScript(() => {
      window.__long = [];
      new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(e.duration); }).observe({ type: 'longtask', buffered: true });
      // The first readout: when the chain's first result reaches the page.
      new MutationObserver((_, obs) => {
        const el = document.querySelector('[data-testid=compute-ms]');
        if (el && el.textContent.trim() !== '' && window.__first === undefined) { window.__first = performance.now(); obs.disconnect(); }
      }).observe(document, { subtree: true, childList: true, characterData: true });
    });
    await page.goto(`${origin}?view=${view}`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__first !== undefined, null, { timeout: 20000 });
    const first = await page.evaluate(() => window.__first);
    await page.waitForTimeout(1500);
    await page.evaluate(() => { window.__long = []; });
    const busy = [];
    for (let i = 0; i < moves; i++) {
      busy.push(await busyAfterSliderStep(page, i % 2 === 0));
      await page.waitForTimeout(30);
    }
    const long = await page.evaluate(() => window.__long);
    console.log(JSON.stringify({
      view, first_result_ms: Math.round(first), moves,
      busy_ms: { median: quantile(busy, 0.5), p90: quantile(busy, 0.9), max: Math.max(...busy) },
      long_tasks: long.length, longest_task_ms: long.length ? Math.max(...long) : 0,
    }));
    await page.close();
  }
} finally {
  await close();
}
