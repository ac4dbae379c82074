// The README's screenshot: the built page (dist/) at 1400 × 900 in Debian's Chromium.
//
//   node scripts/screenshot.mjs [dist-dir] [out.png]      (default: dist, docs/page.png)
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { openDist } from './dist_browser.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const out = resolve(process.argv[3] ?? join(here, '../docs/page.png'));
const { origin, browser, close } = await openDist(process.argv[2]);
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 }, deviceScaleFactor: 1 });
  await page.goto(origin, { waitUntil: 'load' });
  await page.getByTestId('readout-raw-peak').filter({ hasText: '1/T' }).waitFor({ timeout: 15000 });
  await page.waitForTimeout(500);
  await page.screenshot({ path: out });
  console.log(`wrote ${out}`);
} finally {
  await close();
}
