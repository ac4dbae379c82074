// Times the chain inside the trunk-built page in headless Chromium, through the
// exported `bench_chain` (performance.now; median of many runs), or with BENCH_SUITE=1
// the speed suite `bench_suite` (src/bench.rs). Prints its JSON.
//   node scripts/wasm_bench.mjs DIST QUERY REPEAT
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const here = dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(join(here, 'package.json'))('playwright-core');
const [distArg, query = 'preset=paper-cast-iron', repeat = '300'] = process.argv.slice(2);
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
try {
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${server.address().port}/`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.wasmBindings && window.wasmBindings.bench_chain, null, { timeout: 20000 });
  const suite = process.env.BENCH_SUITE === '1';
  const out = suite
    ? await page.evaluate((n) => window.wasmBindings.bench_suite(n), Number(repeat))
    : await page.evaluate(([q, n]) => window.wasmBindings.bench_chain(q, n), [query, Number(repeat)]);
  console.log(out);
} finally {
  await browser.close();
  server.close();
}
