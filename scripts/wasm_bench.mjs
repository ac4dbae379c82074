// Times the chain inside the trunk-built page in headless Chromium, through the
// exported `bench_chain` (performance.now; median of many runs), or with BENCH_SUITE=1
// the speed suite `bench_suite` (src/bench.rs). Prints its JSON.
//   node scripts/wasm_bench.mjs DIST QUERY REPEAT
import { openDist } from './dist_browser.mjs';

const [distArg, query = 'preset=paper-cast-iron', repeat = '300'] = process.argv.slice(2);
const { origin, browser, close } = await openDist(distArg);
try {
  const page = await browser.newPage();
  await page.goto(origin, { waitUntil: 'load' });
  await page.waitForFunction(() => window.wasmBindings && window.wasmBindings.bench_chain, null, { timeout: 20000 });
  const suite = process.env.BENCH_SUITE === '1';
  const out = suite
    ? await page.evaluate((n) => window.wasmBindings.bench_suite(n), Number(repeat))
    : await page.evaluate(([q, n]) => window.wasmBindings.bench_chain(q, n), [query, Number(repeat)]);
  console.log(out);
} finally {
  await close();
}
