// End-to-end: the trunk-built dist/ served from a sub-path on 127.0.0.1, driven in
// Debian's Chromium through playwright-core (no browser download).
//
//   node tests/e2e/e2e.mjs [dist-dir]     (scripts/test.sh runs it after `trunk build`)
import { mkdir } from 'node:fs/promises';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { openDist } from '../../scripts/dist_browser.mjs';

const here = dirname(fileURLToPath(import.meta.url));

const dist = resolve(process.argv[2] ?? join(here, '../../dist'));
const outDir = join(here, 'out');
const base = '/some/sub/path/';
const { host: origin, browser, close } = await openDist(dist, { base });

let passed = 0, failed = 0;
const check = (name, cond, detail = '') => {
  if (cond) { passed++; console.log(`ok   ${name}`); } else { failed++; console.log(`FAIL ${name} ${detail}`); }
};

try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 2 });
  const problems = [];
  const warnings = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
    else if (m.type() === 'warning') warnings.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  const offsite = [];
  page.on('request', (r) => { if (!r.url().startsWith(origin) && !r.url().startsWith('data:') && !r.url().startsWith('blob:')) offsite.push(r.url()); });

  const t0 = Date.now();
  await page.goto(origin + base, { waitUntil: 'load' });
  const raw = page.getByTestId('readout-raw-peak');
  await raw.filter({ hasText: '0.3531 Hz = 1/T' }).waitFor({ timeout: 15000 });
  const firstResultMs = Date.now() - t0;
  check('raw reading 0.3531 Hz = 1/T shown', true);
  check('analysed reading ≈ 112.6 Hz shown', (await page.getByTestId('readout-peak').textContent()).startsWith('112.6'));
  for (const id of ['velocity', 'friction', 'spectrum', 'resonance', 'friction-law', 'convergence']) {
    // A canvas draws when it comes on screen.
    const c = page.getByTestId(`canvas-${id}`);
    await c.scrollIntoViewIfNeeded();
    await page.waitForFunction((id) => Number(document.querySelector(`[data-testid=canvas-${id}]`)?.dataset.draws ?? 0) >= 1, id, { timeout: 5000 }).catch(() => {});
    const [draws, w, cw] = await c.evaluate((el) => [Number(el.dataset.draws), el.width, el.clientWidth]);
    check(`plot ${id} drawn at device-pixel resolution`, draws >= 1 && w >= 2 * cw - 2, `draws=${draws} width=${w} css=${cw}`);
  }
  // Reported, not asserted: timings belong in benchmarks (scripts/bench.sh), not tests.
  console.log(`note: first result ${firstResultMs} ms after load`);
  const computeMs = await page.getByTestId('compute-ms').textContent();
  check('compute time shown', /\d+(\.\d+)? ms/.test(computeMs), computeMs);
  check('the explanation of 1/T is on the page', (await page.getByTestId('note-raw-peak').textContent()).includes('1/T'));

  // Drag the stiffness slider: readouts and plots follow while dragging.
  const slider = page.getByTestId('slider-stiffness_n_m');
  await page.getByTestId('canvas-velocity').scrollIntoViewIfNeeded();
  await slider.scrollIntoViewIfNeeded();
  const box = await slider.boundingBox();
  const fnBefore = await page.getByTestId('readout-natural-hz').textContent();
  // A plot on screen beside the slider follows it.
  const drawsBefore = Number(await page.getByTestId('canvas-velocity').getAttribute('data-draws'));
  await page.mouse.move(box.x + box.width * 0.55, box.y + box.height / 2);
  await page.mouse.down();
  const seen = new Set();
  for (let i = 1; i <= 6; i++) {
    await page.mouse.move(box.x + box.width * (0.55 + i * 0.04), box.y + box.height / 2);
    await page.waitForTimeout(80);
    seen.add(await page.getByTestId('readout-natural-hz').textContent());
  }
  await page.mouse.up();
  check('natural frequency follows the drag', seen.size >= 3 && !seen.has(fnBefore), [...seen].join(' | '));
  const drawsAfter = Number(await page.getByTestId('canvas-velocity').getAttribute('data-draws'));
  check('the velocities redrawn while dragging', drawsAfter >= drawsBefore + 3, `${drawsBefore} → ${drawsAfter}`);
  const url = page.url();
  check('URL carries the scenario', url.includes('stiffness_n_m=') && url.includes('material=cast-iron'), url);

  // Keyboard: the damping slider moves with the arrow keys.
  const zBefore = await page.getByTestId('input-damping_ratio').inputValue();
  await page.getByTestId('slider-damping_ratio').focus();
  for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
  await page.waitForTimeout(100);
  check('keyboard moves a slider', (await page.getByTestId('input-damping_ratio').inputValue()) !== zBefore);

  // Invalid entry: message at the field, last good plots stay, no error in the console.
  const fnGood = await page.getByTestId('readout-natural-hz').textContent();
  await page.getByTestId('input-block_mass_kg').fill('-1');
  await page.getByTestId('input-block_mass_kg').press('Enter');
  await page.waitForTimeout(100);
  const msg = await page.getByTestId('error-block_mass_kg').textContent();
  check('invalid entry explained at the field', msg.includes('block_mass_kg') && msg.includes('kg'), msg);
  check('last good result kept', (await page.getByTestId('readout-natural-hz').textContent()) === fnGood);

  // The link reproduces the state in a fresh page.
  const shared = page.url();
  const page2 = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page2.on('pageerror', (e) => problems.push(`pageerror (2): ${e.message}`));
  await page2.goto(shared, { waitUntil: 'load' });
  await page2.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 15000 });
  check('a copied link reproduces the readouts', (await page2.getByTestId('readout-natural-hz').textContent()) === fnGood);

  // The views: each tab shows its own plots, drawn.
  const drawn = async (p, id) => {
    // A canvas draws when it comes on screen.
    await p.getByTestId(`canvas-${id}`).scrollIntoViewIfNeeded().catch(() => {});
    await p.waitForFunction((id) => Number(document.querySelector(`[data-testid=canvas-${id}]`)?.dataset.draws ?? 0) >= 1, id, { timeout: 10000 }).catch(() => {});
    return Number((await p.getByTestId(`canvas-${id}`).getAttribute('data-draws').catch(() => '0')) ?? 0) >= 1;
  };
  const page3 = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page3.on('pageerror', (e) => problems.push(`pageerror (3): ${e.message}`));
  // The main thread's long tasks (> 50 ms), to report those while a map runs.
  await page3.addInitScript(() => {
    window.__long = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(e.duration); })
      .observe({ type: 'longtask', buffered: true });
  });
  await page3.goto(`${origin}${base}index.html?preset=negative-damping`, { waitUntil: 'load' });
  await page3.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 15000 });
  await page3.getByTestId('view-friction').click();
  for (const id of ['stability', 'spectrogram', 'phase-portrait', 'stability-map']) {
    check(`the friction view draws ${id}`, await drawn(page3, id));
  }
  // The steady-state diagram: computed in its worker, it ends with the Hopf point, the
  // grazing fold and the hysteresis named, and no error.
  {
    const d = page3.getByTestId('canvas-bifurcation');
    await d.scrollIntoViewIfNeeded().catch(() => {});
    await page3.waitForFunction(() => document.querySelector('[data-testid=canvas-bifurcation]')?.dataset.done === 'true', null, { timeout: 60000 }).catch(() => {});
    const points = Number(await d.getAttribute('data-points'));
    const words = (await page3.getByTestId('diagram-words').textContent()) ?? '';
    const derr = (await page3.getByTestId('diagram-error').textContent()) ?? '';
    check('the steady-state diagram follows the branch from the Hopf point', points > 50 && await drawn(page3, 'bifurcation'), `${points} points`);
    check('the diagram names the Hopf point and the hysteresis', /Hopf point 87\.\d+ km\/h/.test(words) && words.includes('coexist') && derr === '', `${words.slice(0, 160)} | ${derr}`);
    const diagramOn = await d.getAttribute('data-computed-on');
    check('the diagram\'s worker followed the branch, not the page', diagramOn === 'workers', `computed on ${diagramOn}`);
    // A click on a stick–slip orbit runs the block on it: the belt at that speed, the
    // block started on the orbit's section point.
    const pick = (await d.getAttribute('data-pick')) ?? '';
    if (pick) {
      const [x, y] = pick.split(',').map(Number);
      await d.click({ position: { x, y } });
      await page3.waitForFunction(() => location.search.includes('wheel_motion=constant'), null, { timeout: 10000 }).catch(() => {});
    }
    const u = new URL(page3.url());
    check('a click on the branch loads that orbit', pick !== '' && u.searchParams.get('wheel_motion') === 'constant' && Number(u.searchParams.get('initial_displacement_m')) > 0, `${pick} wheel_motion=${u.searchParams.get('wheel_motion')} y0=${u.searchParams.get('initial_displacement_m')}`);
    await page3.goto(`${origin}${base}index.html?preset=negative-damping&view=friction`, { waitUntil: 'load' });
    await page3.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 15000 });
  }

  check('the view is in the URL', page3.url().includes('view=friction'), page3.url());
  await mkdir(outDir, { recursive: true });
  await page3.screenshot({ path: join(outDir, 'friction-view.png'), fullPage: true });
  // Every plot has a text alternative, and its data as a table on request.
  check('a plot has a one-line text alternative', /m\/s/.test(await page3.getByTestId('alt-velocity').textContent()));
  await page3.getByTestId('data-velocity').click();
  await page3.getByTestId('table-velocity').locator('tbody tr').first().waitFor({ timeout: 10000 }).catch(() => {});
  const tableRows = await page3.getByTestId('table-velocity').locator('tbody tr').count().catch(() => 0);
  check('its data opens as a table', tableRows >= 10, `${tableRows} rows`);

  // Every control is reachable with Tab and shows where the focus is.
  const kbd = await page3.evaluate(() => {
    const sel = 'button, select, input, summary, a[href], canvas[tabindex], [tabindex="0"]';
    // Visible ones: a folded <details>'s content (the keys a scenario does not use) is not.
    const all = [...document.querySelectorAll(sel)].filter((e) => e.checkVisibility() && !e.disabled && e.tabIndex >= 0);
    all.forEach((e, i) => { e.dataset.kbd = String(i); });
    document.activeElement?.blur();
    return all.length;
  });
  const reached = new Set(); const unmarked = [];
  for (let i = 0; i < kbd + 10; i++) {
    await page3.keyboard.press('Tab');
    const f = await page3.evaluate(() => {
      const e = document.activeElement; if (!e || e === document.body) return null;
      const cs = getComputedStyle(e);
      return { id: e.dataset.kbd ?? null, what: e.dataset.testid ?? e.tagName, ring: cs.outlineStyle !== 'none' && parseFloat(cs.outlineWidth) > 0 };
    });
    if (!f) continue;
    if (f.id !== null) reached.add(f.id);
    if (!f.ring) unmarked.push(f.what);
  }
  check('every control is reachable with Tab and shows a focus ring', kbd > 20 && reached.size === kbd && unmarked.length === 0,
    `${reached.size} of ${kbd} reached; no ring on ${[...new Set(unmarked)].slice(0, 8).join(', ')}`);
  console.log(`note: Tab reached ${reached.size} of ${kbd} controls`);
  await page3.evaluate(() => document.activeElement?.blur());

  // Zoom: a drag across one time plot sets the window of all of them (and the link);
  // the keys zoom and pan a focused plot; a double-click shows the whole record.
  const timeIds = [];
  for (const id of ['velocity', 'friction', 'stability', 'spectrogram']) {
    if (await page3.getByTestId(`canvas-${id}`).count()) timeIds.push(id);
  }
  // Each plot as the user sees it: scrolled on screen, where it draws.
  const windows = async () => {
    const out = [];
    for (const id of timeIds) {
      const c = page3.getByTestId(`canvas-${id}`);
      const draws = Number(await c.getAttribute('data-draws'));
      await c.scrollIntoViewIfNeeded();
      await page3.waitForFunction(([id, d]) => Number(document.querySelector(`[data-testid=canvas-${id}]`).dataset.draws) > d, [id, draws], { timeout: 1500 }).catch(() => {});
      out.push(await c.getAttribute('data-time-s'));
    }
    return out;
  };
  const zoomOf = () => new URL(page3.url()).searchParams.get('zoom_s');
  const whole = await windows();
  await page3.getByTestId('canvas-velocity').scrollIntoViewIfNeeded();
  const vBox = await page3.getByTestId('canvas-velocity').boundingBox();
  await page3.mouse.move(vBox.x + vBox.width * 0.25, vBox.y + vBox.height * 0.4);
  await page3.mouse.down();
  await page3.mouse.move(vBox.x + vBox.width * 0.35, vBox.y + vBox.height * 0.4, { steps: 5 });
  await page3.mouse.move(vBox.x + vBox.width * 0.45, vBox.y + vBox.height * 0.4, { steps: 5 });
  await page3.mouse.up();
  await page3.waitForFunction(() => location.search.includes('zoom_s='), null, { timeout: 5000 }).catch(() => {});
  const zoomed = await windows();
  const [za, zb] = (zoomOf() ?? '').split(',').map(Number);
  check('a drag on one time plot zooms every time plot to the same window',
    timeIds.length >= 3 && zb > za && za > 0 && new Set(zoomed).size === 1 && zoomed[0] === zoomOf(),
    `${timeIds.join(',')}: ${zoomed.join(' | ')} (was ${whole.join(' | ')}), link ${zoomOf()}`);
  await page3.getByTestId('canvas-friction').focus();
  await page3.keyboard.press('+');
  await page3.waitForFunction((z) => new URL(location.href).searchParams.get('zoom_s') !== z, zoomOf(), { timeout: 5000 }).catch(() => {});
  const [ka, kb] = (zoomOf() ?? '').split(',').map(Number);
  await page3.keyboard.press('ArrowRight');
  await page3.waitForFunction((z) => new URL(location.href).searchParams.get('zoom_s') !== z, zoomOf(), { timeout: 5000 }).catch(() => {});
  const [pa, pb] = (zoomOf() ?? '').split(',').map(Number);
  check('+ halves the window and → pans it on a focused time plot',
    Math.abs((kb - ka) - (zb - za) / 2) < 1e-5 && pa > ka && Math.abs((pb - pa) - (kb - ka)) < 1e-5,
    `${za},${zb} → ${ka},${kb} → ${pa},${pb}`);
  await page3.getByTestId('zoom-later-friction').click();
  await page3.waitForFunction((z) => new URL(location.href).searchParams.get('zoom_s') !== z, zoomOf(), { timeout: 5000 }).catch(() => {});
  const [la, lb] = (zoomOf() ?? '').split(',').map(Number);
  check('▶ in the caption pans the window on by half its width',
    Math.abs((la - pa) - (pb - pa) / 2) < 1e-5 && Math.abs((lb - la) - (pb - pa)) < 1e-5, `${pa},${pb} → ${la},${lb}`);
  await page3.screenshot({ path: join(outDir, 'friction-zoomed.png'), fullPage: true });
  await page3.getByTestId('canvas-stability').dblclick({ position: { x: 200, y: 100 } });
  await page3.waitForFunction(() => !location.search.includes('zoom_s='), null, { timeout: 5000 }).catch(() => {});
  await page3.waitForTimeout(300);
  // A window past the end of the record is dropped once the results are in.
  const pz = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  pz.on('pageerror', (e) => problems.push(`pageerror (zoom): ${e.message}`));
  await pz.goto(`${origin}${base}index.html?zoom_s=5,6`, { waitUntil: 'load' });
  await pz.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 15000 });
  await pz.waitForFunction(() => !location.search.includes('zoom_s='), null, { timeout: 5000 }).catch(() => {});
  check('a window past the record is dropped', !pz.url().includes('zoom_s='), pz.url());
  // One that runs past a shorter record is trimmed to it, and the caption says so.
  await pz.goto(`${origin}${base}index.html?zoom_s=1,2&duration_s=1.5`, { waitUntil: 'load' });
  await pz.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 15000 });
  await pz.waitForFunction(() => !location.search.includes('zoom_s=1,2'), null, { timeout: 5000 }).catch(() => {});
  const cap = await pz.getByTestId('zoom-state-velocity').textContent();
  // The record's last sample is at 1.5 s − 1/f_s.
  const [ta, tb] = (new URL(pz.url()).searchParams.get('zoom_s') ?? '').split(',').map(Number);
  check('a window past a shorter record is trimmed to it', ta === 1 && Math.abs(tb - 1.5) < 2e-4 && /t 1\.0000–1\.49\d\d s/.test(cap), `zoom_s=${ta},${tb} "${cap}"`);
  await pz.close();
  check('a double-click shows the whole record again', zoomOf() === null && (await windows()).join() === whole.join(),
    `${zoomOf()}; ${(await windows()).join(' | ')}`);

  // The moving picture: playing changes the frames and moves the scrubber; the time
  // plots follow with a cursor.
  const drawsOf = async (p, id) => Number(await p.getByTestId(`canvas-${id}`).getAttribute('data-draws'));
  check('the friction view draws the moving schematic', await drawn(page3, 'schematic'));
  const [d0, v0, f0] = [await drawsOf(page3, 'schematic'), await page3.getByTestId('scrub-schematic').inputValue(), await drawsOf(page3, 'friction')];
  await page3.getByTestId('slow-schematic').selectOption({ label: '×1/10' });
  await page3.getByTestId('play-schematic').click();
  await page3.waitForTimeout(1200);
  await page3.getByTestId('play-schematic').click();
  const [d1, v1, f1] = [await drawsOf(page3, 'schematic'), await page3.getByTestId('scrub-schematic').inputValue(), await drawsOf(page3, 'friction')];
  check('playing draws new frames and moves the scrubber', d1 > d0 + 5 && Number(v1) > Number(v0), `draws ${d0}→${d1}, t ${v0}→${v1}`);
  check('the time plots redraw with the cursor', f1 > f0, `friction draws ${f0}→${f1}`);

  // The stability map: the instant growth reading has every cell; a full-run reading
  // fills in the background with a progress bar while the page stays live; a click
  // sets the two keys.
  const cells = async (p) => Number(await p.getByTestId('canvas-stability-map').getAttribute('data-cells'));
  await page3.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) >= 1024, null, { timeout: 10000 }).catch(() => {});
  check('the instant map has all 32 × 32 cells', (await cells(page3)) === 1024, String(await cells(page3)));
  await page3.getByTestId('map-x').selectOption('stiffness_n_m');
  await page3.getByTestId('map-y').selectOption('mu_static_ratio');
  await page3.waitForFunction(() => location.search.includes('map_x=stiffness_n_m') && location.search.includes('map_y=mu_static_ratio'), null, { timeout: 5000 }).catch(() => {});
  check('the map axes are in the URL', page3.url().includes('map_x=stiffness_n_m') && page3.url().includes('map_y=mu_static_ratio'), page3.url());
  const tMap = Date.now();
  await page3.evaluate(() => { window.__long = []; });
  await page3.getByTestId('map-metric').selectOption('stick');
  await page3.getByTestId('map-progress').waitFor({ state: 'visible', timeout: 5000 }).catch(() => {});
  const midway = await cells(page3);
  // The page answers while the map runs: a view switch and back is served at once.
  const tTab = Date.now();
  await page3.getByTestId('view-paper').click();
  await page3.getByTestId('view-friction').click();
  const tabMs = Date.now() - tTab;
  await page3.waitForFunction(() => Number(document.querySelector('[data-testid=canvas-stability-map]')?.dataset.cells ?? 0) >= 1024, null, { timeout: 60000 }).catch(() => {});
  const mapMs = Date.now() - tMap;
  check('the full-run map fills in the background', midway < 1024 && (await cells(page3)) === 1024, `midway ${midway}, end ${await cells(page3)}`);
  const longDuringMap = await page3.evaluate(() => window.__long);
  const mapOn = await page3.getByTestId('canvas-stability-map').getAttribute('data-computed-on');
  check('the map workers computed the cells, not the page', mapOn === 'workers', `computed on ${mapOn}`);
  // The map's text alternative tells the map shown: its reading, its axes, its cells.
  const mapAlt = await page3.getByTestId('alt-stability-map').textContent();
  check('the map\'s text names its reading and its axes',
    /^Share of the record in stick over Stiffness k \(stiffness_n_m\) \[N\/m\] × Static friction ratio μ_s\/μ\(0\) \(mu_static_ratio\), 32 × 32 cells: from /.test(mapAlt), mapAlt);
  console.log(`note: 32 × 32 stick-fraction map of full runs in ${mapMs} ms on the workers (includes a view switch of ${tabMs} ms); main-thread long tasks meanwhile: ${longDuringMap.length} (longest ${Math.round(Math.max(0, ...longDuringMap))} ms, the view switch included); see scripts/map_bench.mjs for the benchmark`);
  const mapBox = await page3.getByTestId('canvas-stability-map').boundingBox();
  const kBefore = new URL(page3.url()).searchParams.get('stiffness_n_m');
  await page3.getByTestId('canvas-stability-map').click({ position: { x: mapBox.width * 0.3, y: mapBox.height * 0.5 } });
  await page3.waitForFunction((k) => new URL(location.href).searchParams.get('stiffness_n_m') !== k, kBefore, { timeout: 10000 }).catch(() => {});
  const q = new URL(page3.url()).searchParams;
  check('a click on the map sets both keys', q.get('stiffness_n_m') !== kBefore && q.get('mu_static_ratio') !== '1', `${kBefore} → ${q.get('stiffness_n_m')}, ratio ${q.get('mu_static_ratio')}`);
  // From the keyboard: focus the map, move its cell, read it, set it with Enter.
  const mapCanvas = page3.getByTestId('canvas-stability-map');
  await mapCanvas.focus();
  const focus0 = await mapCanvas.getAttribute('data-focus');
  const [fx0, fy0] = focus0.split(',').map(Number);
  const dx = fx0 >= 2 ? -2 : 2;
  for (let i = 0; i < 2; i++) await page3.keyboard.press(dx < 0 ? 'ArrowLeft' : 'ArrowRight');
  await page3.keyboard.press(fy0 >= 1 ? 'ArrowDown' : 'ArrowUp');
  const focus1 = await mapCanvas.getAttribute('data-focus');
  const cellText = await page3.getByTestId('map-cell').textContent();
  const before = new URL(page3.url()).searchParams.get('stiffness_n_m');
  await page3.keyboard.press('Enter');
  await page3.waitForFunction((k) => new URL(location.href).searchParams.get('stiffness_n_m') !== k, before, { timeout: 10000 }).catch(() => {});
  const after = new URL(page3.url()).searchParams;
  check('the map is reachable by keyboard: arrows move a cell, its text says what it holds, Enter sets it',
    focus1 === `${fx0 + dx},${fy0 >= 1 ? fy0 - 1 : fy0 + 1}` && /Stiffness|stiffness/.test(cellText) && /N\/m/.test(cellText)
      && after.get('stiffness_n_m') !== before,
    `${focus0} → ${focus1}; "${cellText}"; k ${before} → ${after.get('stiffness_n_m')}`);
  await page3.screenshot({ path: join(outDir, 'friction-map.png'), fullPage: true });

  await page3.goto(`${origin}${base}index.html?preset=mode-coupling&view=mode-coupling`, { waitUntil: 'load' });
  for (const id of ['coupling-schematic', 'root-locus', 'coupling-modes', 'coupling-response', 'stability-map']) {
    check(`the mode-coupling view draws ${id}`, await drawn(page3, id));
  }
  // The compensator's solid model: its convergence and mode-shape plots draw.
  await page3.goto(`${origin}${base}index.html?view=compensator&compensator_model=solid`, { waitUntil: 'load' });
  await page3.getByTestId('readout-f1').filter({ hasText: 'Hz' }).waitFor({ timeout: 20000 });
  for (const id of ['solid-convergence', 'solid-mode']) {
    check(`the compensator view draws ${id} with the solid model`, await drawn(page3, id));
  }
  check('the solid model is named in its plot text', /degrees of freedom/.test(await page3.getByTestId('alt-solid-mode').textContent()));
  await page3.goto(`${origin}${base}index.html?preset=mode-coupling&view=mode-coupling`, { waitUntil: 'load' });
  check('the mode-coupling map defaults to μ × c_y', (await page3.getByTestId('map-x').inputValue()) === 'mu_constant' && (await page3.getByTestId('map-y').inputValue()) === 'mc_damping_y_ns_m');
  await page3.screenshot({ path: join(outDir, 'mode-coupling-view.png'), fullPage: true });

  // The guided tour: every step loads from its link or from Next (the arrow key for
  // some), sets its view, draws the plots it highlights and dims the others; leaving it
  // keeps the state.
  {
    const steps = 14;
    const t = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    t.on('pageerror', (e) => problems.push(`pageerror (tour): ${e.message}`));
    await t.goto(`${origin}${base}index.html?tour=1`, { waitUntil: 'load' });
    await t.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 20000 });
    let walked = 0;
    const litOffScreen = [];
    for (let n = 1; n <= steps; n++) {
      await t.getByTestId('tour-step').filter({ hasText: `Step ${n} of ${steps}` }).waitFor({ timeout: 10000 }).catch(() => {});
      const ok = (await t.getByTestId('tour-step').textContent()) === `Step ${n} of ${steps}` && t.url().includes(`tour=${n}`);
      // The step brings a plot it lights into view (before anything else scrolls).
      await t.waitForTimeout(300);
      const litOnScreen = await t.evaluate(() => [...document.querySelectorAll('figure.plot.lit')].some((f) => {
        const r = f.getBoundingClientRect(); return r.bottom > 40 && r.top < innerHeight - 40; }));
      if (!litOnScreen && (await t.locator('figure.plot.lit').count()) > 0) litOffScreen.push(n);
      const lit = await t.locator('figure.plot.lit').evaluateAll((fs) => fs.map((f) => f.dataset.testid.replace('plot-', '')));
      let drawnAll = true;
      for (const id of lit) drawnAll = drawnAll && await drawn(t, id);
      const dimmed = await t.locator('figure.plot.dim').count();
      if (ok && drawnAll && (lit.length === 0 || dimmed > 0)) walked++;
      else console.log(`note: tour step ${n}: ok=${ok} lit=${lit.join(',')} drawn=${drawnAll} dimmed=${dimmed}`);
      if (n < steps) {
        if (n % 2 === 0) { await t.locator('body').click({ position: { x: 5, y: 5 } }); await t.keyboard.press('ArrowRight'); }
        else await t.getByTestId('tour-next').click();
      }
    }
    check('the tour walks all 14 steps, each drawing its highlighted plots', walked === steps, `${walked} of ${steps}`);
    check('every tour step brings a plot it lights into view', litOffScreen.length === 0, `off screen at steps ${litOffScreen.join(', ')}`);
    await t.getByTestId('tour-question').click();
    check('a step reveals its answer', (await t.getByTestId('tour-answer').isVisible()));
    const viewBefore = t.url().includes('view=compensator');
    await t.getByTestId('tour-close').click();
    await t.waitForFunction(() => !location.search.includes('tour='), null, { timeout: 5000 }).catch(() => {});
    check('leaving the tour keeps the state', viewBefore && t.url().includes('view=compensator') && !t.url().includes('tour=')
      && (await t.getByTestId('tour').getAttribute('class')).includes('hidden'), t.url());
    await t.close();
  }

  // The page a teacher opens: every view's first screen, on a desktop and a phone,
  // shows its own model drawn, and never asks to "set … to see" it.
  for (const [vpName, vp] of [['desktop', { width: 1400, height: 900 }], ['phone', { width: 390, height: 844 }]]) {
    const p = await browser.newPage({ viewport: vp, isMobile: vpName === 'phone', hasTouch: vpName === 'phone' });
    p.on('pageerror', (e) => problems.push(`pageerror (${vpName} views): ${e.message}`));
    for (const v of ['paper', 'friction', 'compensator', 'mode-coupling']) {
      await p.goto(`${origin}${base}index.html?view=${v}`, { waitUntil: 'load' });
      await p.getByTestId('compute-ms').filter({ hasText: 'ms' }).waitFor({ timeout: 20000 });
      await p.waitForFunction(() => [...document.querySelectorAll('canvas[data-draws]')].some((c) => {
        const r = c.getBoundingClientRect(); return Number(c.dataset.draws) >= 1 && r.top < innerHeight && r.bottom > 0 && r.height > 50; }), null, { timeout: 10000 }).catch(() => {});
      const [onScreen, setToSee] = await p.evaluate(() => [
        [...document.querySelectorAll('canvas[data-draws]')].some((c) => {
          const r = c.getBoundingClientRect(); return Number(c.dataset.draws) >= 1 && r.top < innerHeight && r.bottom > 0 && r.height > 50; }),
        /\bset [a-z_]+ = [^.]*to see\b/i.test(document.body.innerText)]);
      check(`${vpName}, ${v} view: the first screen shows a drawn plot and no "set … to see"`, onScreen && !setToSee, `plot ${onScreen}, set-to-see ${setToSee}`);
      if (v === 'mode-coupling') {
        const mu = await p.getByTestId('readout-mu-critical').textContent();
        check(`${vpName}: the mode-coupling tab shows its model: μ_crit in the readouts, the root locus drawn`, /μ_crit = 0\.\d+/.test(mu) && await drawn(p, 'root-locus'), mu);
      }
    }
    await p.close();
  }
  // Presentation mode on a projector (1280 × 720): no sticky header, the key sliders
  // beside the readouts and a drawn plot on the first screen, no control cut off.
  {
    const p = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    await p.goto(`${origin}${base}index.html`, { waitUntil: 'load' });
    await p.getByTestId('compute-ms').filter({ hasText: 'ms' }).waitFor({ timeout: 20000 });
    await p.getByTestId('present').click();
    await p.waitForTimeout(500);
    const r = await p.evaluate(() => {
      const header = getComputedStyle(document.querySelector('.top')).position;
      const group = document.querySelector('[data-testid=key-group]').getBoundingClientRect();
      const cut = [...document.querySelectorAll('[data-testid=key-group] *, .readouts *')].filter((e) => {
        if (!e.checkVisibility()) return false;
        const b = e.getBoundingClientRect(), q = e.parentElement.getBoundingClientRect();
        return e.scrollWidth > e.clientWidth + 1 || b.right > q.right + 1;
      }).map((e) => e.dataset.testid ?? e.className ?? e.tagName).slice(0, 4);
      const plot = [...document.querySelectorAll('canvas[data-draws]')].some((c) => {
        const b = c.getBoundingClientRect(); return Number(c.dataset.draws) >= 1 && b.top < innerHeight - 100; });
      return { header, beside: group.top < innerHeight / 2, cut, plot };
    });
    check('presentation mode at 1280 × 720: no sticky header, key sliders beside a drawn plot, nothing cut off',
      r.header !== 'sticky' && r.beside && r.plot && r.cut.length === 0, JSON.stringify(r));
    await p.screenshot({ path: join(outDir, 'present.png') });
    await p.close();
  }
  // A belt is not the paper's braking record: nothing of its 0.353 Hz on the page.
  {
    const p = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    for (const v of ['paper', 'friction']) {
      await p.goto(`${origin}${base}index.html?preset=belt-stick-slip&view=${v}`, { waitUntil: 'load' });
      await p.getByTestId('compute-ms').filter({ hasText: 'ms' }).waitFor({ timeout: 20000 });
      const text = await p.evaluate(() => document.body.innerText);
      check(`the belt preset's ${v} view says nothing of the paper's 0.353 Hz`, !/0\.353/.test(text));
    }
    // Its speed is a belt speed in m/s, on a slider that reaches 0.1 m/s.
    const label = await p.locator('label[for=key-initial_speed_kmh]').textContent();
    const value = await p.getByTestId('input-initial_speed_kmh').inputValue();
    check('a belt\'s speed is shown as a belt speed in m/s', /Belt speed/.test(label) && /m\/s/.test(label) && value === '0.1', `${label}: ${value}`);
    // The printed report of a preset: its head names the preset, link and date; it
    // fits six A4 pages.
    await p.goto(`${origin}${base}index.html`, { waitUntil: 'load' });
    await p.getByTestId('readout-raw-peak').filter({ hasText: '1/T' }).waitFor({ timeout: 20000 });
    for (const c of await p.locator('canvas[data-draws]').all()) await c.scrollIntoViewIfNeeded();
    await p.waitForTimeout(300);
    const pdf = (await p.pdf({ format: 'A4' })).toString('latin1');
    const pages = (pdf.match(/\/Type\s*\/Page(?![a-z])/g) ?? []).length;
    const head = await p.getByTestId('print-head').textContent();
    check('the printed report of a preset fits six A4 pages and opens with the preset, link and date',
      pages >= 1 && pages <= 6 && head.includes('paper-cast-iron') && head.includes('Link') && /20\d\d/.test(head), `${pages} pages; head: ${head.slice(0, 160)}`);
    await p.close();
  }

  // A phone and a tablet: no horizontal scrolling, plots drawn, a slider still works;
  // presentation mode enlarges the type.
  for (const [name, vp] of [['phone', { width: 390, height: 844 }], ['tablet', { width: 768, height: 1024 }]]) {
    const p = await browser.newPage({ viewport: vp, deviceScaleFactor: 2, isMobile: name === 'phone', hasTouch: name === 'phone' });
    p.on('pageerror', (e) => problems.push(`pageerror (${name}): ${e.message}`));
    // Zoomed, so that the time plots' captions carry their window and reset button.
    await p.goto(`${origin}${base}index.html?view=friction&zoom_s=0.0123,0.2987`, { waitUntil: 'load' });
    await p.getByTestId('readout-natural-hz').filter({ hasText: 'Hz' }).waitFor({ timeout: 20000 });
    for (const id of ['schematic', 'velocity', 'friction-law']) {
      check(`${name}: ${id} drawn`, await drawn(p, id));
    }
    // Nothing wider than the screen: neither the page nor any element of it (a hidden
    // overflow would pass the first test and still cut controls off).
    const [sw, iw, wide] = await p.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth,
      [...document.querySelectorAll('body *')].filter((e) => {
        const r = e.getBoundingClientRect();
        if (!(r.width > 0 && r.right > window.innerWidth + 1)) return false;
        // Inside its own scrolling box (a wide table) it is reachable, not cut off.
        for (let a = e.parentElement; a; a = a.parentElement) {
          if (getComputedStyle(a).overflowX === 'auto' && a.getBoundingClientRect().right <= window.innerWidth + 1) return false;
        }
        return true;
      })
        .slice(0, 3).map((e) => `${e.tagName.toLowerCase()}.${e.className}`)]);
    check(`${name}: no horizontal scrolling`, sw <= iw && wide.length === 0, `scrollWidth ${sw} vs ${iw}; too wide: ${wide.join(', ')}`);
    const fBefore = await p.getByTestId('readout-natural-hz').textContent();
    // On a phone the controls open from their sticky button.
    if (name === 'phone') await p.getByTestId('params-toggle').click();
    await p.getByTestId('slider-stiffness_n_m').focus();
    for (let i = 0; i < 5; i++) await p.keyboard.press('ArrowRight');
    await p.waitForFunction((f) => document.querySelector('[data-testid=readout-natural-hz]')?.textContent !== f, fBefore, { timeout: 10000 }).catch(() => {});
    check(`${name}: a slider moves the readout`, (await p.getByTestId('readout-natural-hz').textContent()) !== fBefore);
    const fs0 = await p.evaluate(() => parseFloat(getComputedStyle(document.body).fontSize));
    if (name === 'phone') {
      await p.getByTestId('params-toggle').click();
      await p.getByTestId('menu-toggle').click();
    }
    await p.getByTestId('present').click();
    const fs1 = await p.evaluate(() => parseFloat(getComputedStyle(document.body).fontSize));
    check(`${name}: presentation mode enlarges the type`, fs1 > fs0, `${fs0} → ${fs1}`);
    await p.screenshot({ path: join(outDir, `${name}.png`), fullPage: false });
    await p.close();
  }

  await mkdir(outDir, { recursive: true });
  await page.screenshot({ path: join(outDir, 'page.png'), fullPage: true });
  for (const w of new Set(warnings)) console.log(`note: console warning: ${w.slice(0, 200)}`);
  check('no console errors, page errors or failed requests', problems.length === 0,
    `${problems.length} problem(s), first: ${problems.slice(0, 3).map((p) => p.slice(0, 240)).join(' | ')}`);
  check('no request left 127.0.0.1', offsite.length === 0, offsite.join(' '));
} catch (e) {
  failed++;
  console.log(`FAIL e2e aborted: ${e.stack ?? e}`);
} finally {
  await close();
}
console.log(`e2e: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
