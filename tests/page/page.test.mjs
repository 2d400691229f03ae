//! Page test: serves www/ (with the built www/pkg) on a free localhost port,
//! drives Debian's /usr/bin/chromium headless through playwright-core, and
//! checks what a user sees: the home pose's published numbers, a drawn
//! heatmap, the tolerance → sensitivity wiring, error marking, the URL state,
//! embed mode, and that hostile links inject nothing. Saves a screenshot to
//! artifacts/page.png (PSP3_UPDATE_SCREENSHOT=1 also copies it to
//! docs/screenshot.png).
//!
//! Run: node tests/page/page.test.mjs   (after scripts/build-wasm.sh)
//! PSP3_PAGE_URL=http://localhost:8000/ tests a running server instead.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import fs from 'node:fs';
import fsp from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '..', '..');
const WWW = path.join(ROOT, 'www');
const ARTIFACTS = path.join(ROOT, 'artifacts');
const CHROMIUM = process.env.PSP3_CHROMIUM || '/usr/bin/chromium';
const FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];
const TIMEOUT = 30_000;

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.ts': 'text/plain; charset=utf-8',
};

/** A static server for www/ on a free port (127.0.0.1). */
function serve(root) {
  const server = http.createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      let file = path.normalize(path.join(root, decodeURIComponent(url.pathname)));
      if (!file.startsWith(root)) throw Object.assign(new Error('outside root'), { code: 'ENOENT' });
      if ((await fsp.stat(file)).isDirectory()) file = path.join(file, 'index.html');
      const body = await fsp.readFile(file);
      res.writeHead(200, {
        'Content-Type': MIME[path.extname(file)] ?? 'application/octet-stream',
        'Cache-Control': 'no-cache',
      });
      res.end(body);
    } catch {
      res.writeHead(404, { 'Content-Type': 'text/plain' });
      res.end('not found');
    }
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => resolve(server));
  });
}

let server;
let browser;
let base;
let profile;

before(async () => {
  if (process.env.PSP3_PAGE_URL) {
    base = process.env.PSP3_PAGE_URL;
  } else {
    assert.ok(fs.existsSync(path.join(WWW, 'pkg', 'psp3.js')), 'www/pkg/psp3.js is missing: run scripts/build-wasm.sh first');
    server = await serve(WWW);
    base = `http://127.0.0.1:${server.address().port}/`;
  }
  assert.ok(fs.existsSync(CHROMIUM), `${CHROMIUM} is missing: run scripts/setup.sh --with-browser`);
  // A fresh profile for every run; Playwright passes it as --user-data-dir.
  profile = await fsp.mkdtemp(path.join(os.tmpdir(), 'psp3-page-'));
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    args: FLAGS,
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1400, height: 1000 },
    deviceScaleFactor: 1,
  });
  await fsp.mkdir(ARTIFACTS, { recursive: true });
  console.log(`# testing ${base} in ${CHROMIUM}`);
});

after(async () => {
  await browser?.close();
  server?.close();
  if (profile) await fsp.rm(profile, { recursive: true, force: true });
});

/** A new page that records console errors, page errors and dialogs. */
/** The viewport point of the map's grid value (u, v), from the PlotFrame
 *  the wasm returned (canvas pixels ↔ axis values). */
function mapPoint(page, u, v) {
  return page.$eval('#map-canvas', (c, [u, v]) => {
    const f = JSON.parse(c.dataset.frame);
    const r = c.getBoundingClientRect();
    const px = f.left + ((u - f.uLeft) / (f.uRight - f.uLeft)) * (f.right - f.left);
    const py = f.top + ((v - f.vTop) / (f.vBottom - f.vTop)) * (f.bottom - f.top);
    return { x: r.x + (px * r.width) / c.width, y: r.y + (py * r.height) / c.height };
  }, [u, v]);
}

async function open(url) {
  const page = await browser.newPage();
  const log = { errors: [], dialogs: [] };
  page.on('console', (m) => {
    if (m.type() === 'error') log.errors.push(m.text());
  });
  page.on('pageerror', (e) => log.errors.push(`pageerror: ${e.message}`));
  page.on('dialog', async (d) => {
    log.dialogs.push(d.message());
    await d.dismiss();
  });
  await page.goto(url);
  await page.waitForSelector('#results[data-state="ready"], #results[data-state="error"]', { timeout: TIMEOUT });
  return { page, log };
}

const num = async (page, sel) => {
  const text = (await page.textContent(sel)).trim();
  const value = Number(text);
  assert.ok(Number.isFinite(value), `${sel} shows “${text}”, not a number`);
  return value;
};

/** Distinct RGBA colours drawn on a canvas (read back in the page). */
const colours = (page, sel) => page.$eval(sel, (c) => {
  const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const seen = new Set();
  for (let i = 0; i < data.length; i += 4) seen.add((data[i] << 24) | (data[i + 1] << 16) | (data[i + 2] << 8) | data[i + 3]);
  return seen.size;
});

/** The canvas's box in viewport coordinates, after scrolling it into view. */
async function canvasBox(page, sel) {
  await page.$eval(sel, (c) => c.scrollIntoView({ block: 'center' }));
  return page.$eval(sel, (c) => { const r = c.getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; });
}

/** Click `sel`, wait for the download it starts, and return its bytes. */
async function downloaded(page, sel) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: TIMEOUT }), page.click(sel)]);
  return fsp.readFile(await dl.path());
}

const injected = (page) => page.evaluate(() => ({
  img: document.querySelectorAll('img').length,
  inlineScripts: [...document.scripts].filter((s) => !s.src).length,
  iframes: document.querySelectorAll('iframe, object, embed').length,
  xss: Boolean(window.__psp3_xss),
}));

let main;

test('home pose: published numbers are shown on load', async () => {
  main = await open(base);
  const { page } = main;
  assert.equal(await page.getAttribute('#results', 'data-state'), 'ready', await page.textContent('#form-status'));
  assert.equal(await page.$eval('#mode', (s) => s.value), 'z,alpha,beta');
  // Zαβ home pose z = 200 mm, α = β = 0: every actuator at q = 0.2 m.
  for (const leg of [1, 2, 3]) {
    const q = await num(page, `#q-${leg}`);
    assert.ok(Math.abs(q - 200) < 1e-6, `q_${leg} = ${q} mm, want 200`);
  }
  assert.ok(Math.abs((await num(page, '#pose-z')) - 200) < 1e-6);
  // Published det of the Zαβ mode matrix at home: 11.75 (four digits).
  const det = await num(page, '#det-mode');
  assert.ok(Math.abs(det - 11.75) < 0.005, `det = ${det}, want 11.75`);
  // …with its unit: two angle inputs over m³ of actuators (rad²/m²).
  assert.equal(await page.$eval('#det-mode', (c) => c.nextElementSibling.textContent), 'rad²/m²');
  assert.equal(await page.isVisible('#notice'), false, 'no notice on a plain load');
  assert.equal(await page.$$eval('.field-error', (n) => n.length), 0);
  // Every Jacobian is rendered, each with a copy button holding TSV.
  const tsv = await page.$$eval('figure.matrix button.copy', (b) => b.map((x) => x.dataset.tsv));
  assert.ok(tsv.length >= 10, `only ${tsv.length} matrices shown`);
  assert.ok(tsv.every((t) => t.split('\n').length >= 3 && t.includes('\t')));
});

test('heatmap: the sweep runs in the worker and draws several colours', async () => {
  const { page } = main;
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const n = await colours(page, '#map-canvas');
  assert.ok(n >= 5, `heatmap has only ${n} distinct colours`);
  const canvas = await page.$eval('#map-canvas', (c) => ({ w: c.width, cw: c.getBoundingClientRect().width, dpr: devicePixelRatio }));
  assert.ok(Math.abs(canvas.w - Math.round(canvas.cw * canvas.dpr)) <= 1, 'canvas backing store follows devicePixelRatio');
  assert.match(await page.textContent('#map-status'), /reachable/);
  // Another field redraws.
  await page.selectOption('#map-field', 'directMax1');
  assert.ok((await colours(page, '#map-canvas')) >= 5);
  // Hover reads a value under the mouse.
  const box = await canvasBox(page, '#map-canvas');
  await page.mouse.move(box.x + box.w * 0.5, box.y + box.h * 0.45);
  assert.match(await page.textContent('#map-hover'), /=/);
});

/** The core's describe facts, asked for in the page's own wasm module. */
const facts = (page) => page.evaluate(async () => (await import('./pkg/psp3.js')).run({ task: { describe: {} } }).describe);

test('the page takes statuses, fields and limits from the core (describe)', async () => {
  const { page } = main;
  const d = await facts(page);
  // The status legend is the core's, code by code.
  const legend = await page.$$eval('#map-statuses dd', (dd) => dd.map((x) => [Number(x.dataset.code), x.textContent]));
  assert.deepEqual(legend, d.statuses.map((s) => [s.code, s.meaning]));
  // The field list is the core's packed order.
  assert.deepEqual(await page.$$eval('#map-field option', (o) => o.map((x) => x.value)), d.fields.map((f) => f.name));
  // The grid limit is the core's.
  assert.equal(await page.getAttribute('#map-u-count', 'max'), String(d.limits.maxGrid));
});

test('hovering the map reads the value the core has for the cell under the mouse', async () => {
  const { page } = main;
  await page.selectOption('#map-field', 'directMax1');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await canvasBox(page, '#map-canvas');
  // The grid point (α, β) = (−12°, 16°) of the 61-point grid over ±40°.
  const [u, v] = [(-12 * Math.PI) / 180, (16 * Math.PI) / 180];
  const target = await mapPoint(page, u, v);
  await page.mouse.move(target.x, target.y);
  assert.match(await page.textContent('#map-hover'), /α = -12 °, β = 16 °/);
  // The same sweep straight from the core's JSON API: the value of cell
  // (iu, iv) = (21, 42) and its status meaning.
  const { state: st, map: m } = await linkParts(page);
  const expected = await page.evaluate(async ([st, m, iu, iv]) => {
    const a = st.task.analysis;
    const core = await import('./pkg/psp3.js');
    const sweep = core.run({ geometry: st.geometry, limits: st.limits, task: { sweep: {
      mode: a.mode, fixedIndex: m.fixedIndex, fixedValue: a.inputs[m.fixedIndex], u: m.u, v: m.v,
      modeMatrix: a.modeMatrix, actuatorTolerance: a.actuatorTolerance, poseTolerance: a.poseTolerance,
    } } }).sweep;
    const d = core.run({ task: { describe: {} } }).describe;
    const i = iv * sweep.u.count + iu;
    return { value: sweep.directMax[1][i], meaning: d.statuses[sweep.status[i]].meaning };
  }, [st, m, 21, 42]);
  assert.equal(await page.textContent('#map-hover-status'), `(${expected.meaning})`);
  // Shown in the colour bar's unit (the plot's PlotFrame): compare in SI.
  const frame = await page.evaluate(() => JSON.parse(document.querySelector('#map-canvas').dataset.frame));
  // The core's read-out (heatmap_cell with the sweep): its value, in the frame's unit, is in its line.
  const shown = Number(await page.getAttribute('#map-hover-text', 'data-value'));
  assert.ok((await page.textContent('#map-hover-text')).includes(frame.valueUnit), await page.textContent('#map-hover-text'));
  assert.ok(expected.value > 0, `δβ at the cell is ${expected.value}`);
  const si = shown / frame.valueFactor;
  assert.ok(Math.abs(si - expected.value) <= 1e-5 * expected.value, `hover shows ${si}, the core ${expected.value} rad`);
});

test('a running sweep can be cancelled, and the map exports', async () => {
  const { page } = main;
  // The largest grid (1000 × 1000): long enough to be caught running.
  await page.fill('#map-u-count', '1000');
  await page.fill('#map-v-count', '1000');
  await page.click('#map-run');
  await page.waitForSelector('#maps[data-state="running"]', { timeout: TIMEOUT });
  // Its progress shows once it has run a while (sweep.js): the bar, Cancel, the map dimmed.
  await page.waitForSelector('#map-progress', { state: 'visible', timeout: TIMEOUT });
  await page.waitForFunction(() => /^computing 1000 × 1000 cells/.test(document.querySelector('#map-status').textContent), null, { timeout: TIMEOUT });
  assert.equal(await page.$eval('#map-canvas', (e) => getComputedStyle(e).opacity), '0.6', 'the map dimmed while it is computed');
  // A change while it runs, where maps are slow (as if the last had taken
  // a second): its sweep waits for the typing to stop, and Cancel drops
  // that start too.
  await page.evaluate(async () => { (await import('./state.js')).state.lastSweepMs = 1000; });
  const tol0 = await page.inputValue('#tol-q-0');
  await page.fill('#tol-q-0', String(Number(tol0) * 2));
  await page.waitForSelector('#maps[data-state="pending"]', { timeout: TIMEOUT });
  await page.click('#map-cancel');
  await page.waitForFunction(() => document.querySelector('#map-status').textContent === 'cancelled', null, { timeout: TIMEOUT });
  await page.waitForTimeout(800);
  assert.equal(await page.textContent('#map-status'), 'cancelled', 'the debounced sweep started after Cancel');
  assert.notEqual(await page.getAttribute('#maps', 'data-state'), 'running');
  await page.fill('#tol-q-0', tol0);
  await page.fill('#map-u-count', '61');
  await page.fill('#map-v-count', '61');
  await page.click('#map-run');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await page.isVisible('#map-progress'), false, 'the progress bar hidden once the map is drawn');
  assert.equal(await page.isDisabled('#map-cancel'), true, 'Cancel disabled once the map is drawn');
  assert.equal(await page.$eval('#map-canvas', (e) => getComputedStyle(e).opacity), '1', 'the map not dimmed once drawn');
  // A map that comes quickly (a tolerance changed: the worker keeps the
  // cells' kinematics) replaces the last one without showing a busy state.
  const tolerance = await page.inputValue('#tol-q-0');
  const flashed = await page.evaluate(() => new Promise((resolve) => {
    const maps = document.getElementById('maps');
    const seen = [];
    const watch = new MutationObserver(() => {
      if (maps.dataset.busy !== undefined) seen.push('busy');
      if (!document.getElementById('map-progress').hidden) seen.push('progress');
      if (maps.dataset.state === 'drawn') {
        watch.disconnect();
        resolve(seen);
      }
    });
    watch.observe(maps, { attributes: true, subtree: true, attributeFilter: ['data-busy', 'data-state', 'hidden'] });
    const tol = document.getElementById('tol-q-0');
    tol.value = String(Number(tol.value) * 1.5);
    tol.dispatchEvent(new Event('input', { bubbles: true }));
  }));
  assert.deepEqual(flashed, [], 'a quick map showed a busy state');
  const drawn = await page.$eval('#maps', (e) => Number(e.dataset.drawn));
  await page.fill('#tol-q-0', tolerance);
  await page.waitForFunction((n) => Number(document.querySelector('#maps').dataset.drawn) > n && document.querySelector('#maps').dataset.state === 'drawn', drawn, { timeout: TIMEOUT });

  const csv = await downloaded(page, '#map-csv');
  const lines = csv.toString('utf8').trim().split('\n');
  assert.equal(lines.length, 2 + 61 * 61, 'CSV: comment, header, one line per cell');
  // det's unit is the sweep's (its detUnit), whatever field is drawn.
  assert.match(lines[1], /^alpha \(rad\),beta \(rad\),status,det \(rad²\/m²\),/);
  // A column per field the sweep computed: without a pose spec or a budget, no s* and no budget's.
  assert.equal(lines[1].split(',').length, 3 + 10, `CSV header: ${lines[1]}`);
  assert.doesNotMatch(lines[1], /guaranteed|budget/i);
  const png = await downloaded(page, '#map-png');
  assert.deepEqual([...png.subarray(0, 4)], [0x89, 0x50, 0x4e, 0x47], 'PNG signature');
  const json = JSON.parse((await downloaded(page, '#export-json')).toString('utf8'));
  assert.deepEqual(json.request.task.analysis.mode, ['z', 'alpha', 'beta']);
  assert.ok(json.response.analysis.jacobians.jdjm, 'analysis JSON holds the Jacobians');
});

test('3D view and trajectory plots are drawn', async () => {
  const { page } = main;
  assert.ok((await colours(page, '#robot-canvas')) >= 2, 'robot view is blank');
  await page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
  assert.ok((await colours(page, '#traj-canvas')) >= 3, 'trajectory plot is blank');
  assert.match(await page.textContent('#traj-status'), /samples/);
});

test('actuator tolerance drives the direct sensitivity', async () => {
  const { page } = main;
  const before = await Promise.all([0, 1, 2].map((k) => num(page, `#direct-max-${k}`)));
  const beforePlanar = await num(page, '#direct-planar');
  const beforeVolume = await num(page, '#direct-volume');
  assert.equal(await page.inputValue('#tol-q-0'), '1', 'the core\'s default δq = 1 mm is shown');
  await page.fill('#tol-q-0', '2');
  await page.waitForFunction((old) => document.querySelector('#direct-max-1')?.textContent.trim() !== old, String(before[1]), { timeout: TIMEOUT });
  const now = await Promise.all([0, 1, 2].map((k) => num(page, `#direct-max-${k}`)));
  now.forEach((v, k) => assert.notEqual(v, before[k], `direct max error ${k} did not change`));
  // δx = J δq is linear in δq: doubling the tolerance (1 → 2 mm on every
  // leg) doubles every direct max error and the planar norm, and the box
  // volume grows by 2³, to the 6 significant digits shown.
  const near = (got, want, what) => assert.ok(Math.abs(got - want) <= 1e-5 * Math.abs(want), `${what}: ${got}, want ${want}`);
  now.forEach((v, k) => near(v, 2 * before[k], `direct max error ${k} at 2 mm`));
  near(await num(page, '#direct-planar'), 2 * beforePlanar, 'planar norm at 2 mm');
  near(await num(page, '#direct-volume'), 8 * beforeVolume, 'error-box volume at 2 mm');
  // The link now carries the new tolerance, as typed (written 250 ms
  // after the last change); the request holds 2 mm = 0.002 m for all legs.
  await page.waitForFunction(() => location.hash.includes('tol-q-0=2'), null, { timeout: TIMEOUT });
  const hash = await page.evaluate(() => location.hash);
  const { state } = await linkParts(page);
  assert.deepEqual(state.task.analysis.actuatorTolerance, [0.002, 0.002, 0.002]);
  const again = await open(base + hash);
  assert.equal(await again.page.inputValue('#tol-q-0'), '2');
  assert.equal(await again.page.isVisible('#notice'), false);
  assert.deepEqual(again.log.errors, []);
  await again.page.close();
  await page.fill('#tol-q-0', '1');
  await page.waitForFunction((old) => document.querySelector('#direct-max-1')?.textContent.trim() === old, String(before[1]), { timeout: TIMEOUT });
});

test('invalid input marks the field the core names', async () => {
  const { page } = main;
  await page.click('#geometry-box summary');
  await page.fill('#geo-a', '-5');
  await page.waitForSelector('#geo-a[aria-invalid="true"] + .field-error', { timeout: TIMEOUT });
  // In the field's unit (mm), from the error's bound: not the core's SI sentence.
  assert.match(await page.textContent('#geo-a + .field-error'), /^-5 mm is not allowed: it must be at least 1 mm and at most 100000 mm$/);
  assert.match(await page.getAttribute('#geo-a + .field-error', 'title'), /radius/);
  assert.equal(await page.getAttribute('#results', 'data-state'), 'error');
  await page.fill('#geo-a', '181');
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  assert.equal(await page.$$eval('.field-error', (n) => n.length), 0);
});

test('XYZ at the home pose is an IKS: warning and unbounded inverse sensitivity', async () => {
  const { page } = main;
  await page.selectOption('#mode', 'x,y,z');
  await page.waitForFunction(() => document.querySelector('#input-label-0')?.textContent.startsWith('x'), null, { timeout: TIMEOUT });
  await page.waitForSelector('#singular-warning:not([hidden])', { timeout: TIMEOUT });
  assert.match(await page.textContent('#singular-warning'), /singular/i);
  assert.equal((await page.textContent('#inverse-max-0')).trim(), 'unbounded');
  await page.selectOption('#mode', 'z,alpha,beta');
  await page.waitForSelector('#singular-warning', { state: 'hidden', timeout: TIMEOUT });
});

test('clicking the heatmap moves the robot to that cell', async () => {
  const { page } = main;
  await page.selectOption('#map-field', 'det');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await canvasBox(page, '#map-canvas');
  // The viewport point of the grid value (u, v) = (α, β) = (20°, −8°), grid points of the 61-point grid over ±40°, from
  // the PlotFrame the wasm returned (canvas pixels ↔ axis values).
  const target = await mapPoint(page, (20 * Math.PI) / 180, (-8 * Math.PI) / 180);
  await page.mouse.move(target.x, target.y);
  assert.match(await page.textContent('#map-hover'), /α = 20 °, β = -8 °/);
  await page.mouse.click(target.x, target.y);
  await page.waitForFunction(() => document.querySelector('#input-1').value === '20', null, { timeout: TIMEOUT });
  assert.equal(await page.inputValue('#input-2'), '-8');
  assert.equal(await page.inputValue('#input-0'), '200');
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  assert.ok(Math.abs((await num(page, '#pose-alpha')) - 20) < 1e-6);
  // The cell's summary is shown at the map, beside where the click was.
  assert.equal(await page.isVisible('#map-cell'), true);
  assert.match(await page.textContent('#map-cell'), /Robot moved to α = 20 °, β = -8 °/);
  // det in Zαβ's unit (the sweep's detUnit).
  assert.match(await page.textContent('#map-cell .cell-summary'), /det of the mode matrix\s*-?[0-9.e-]+ rad²\/m²/);
});

test('panels out of view are drawn when scrolled to, with the latest numbers', async () => {
  const { page } = main;
  const matrices = () => page.$$eval('figure.matrix button.copy', (b) => b.map((x) => x.dataset.tsv).join('|'));
  // Start from the Jacobians of the current pose: drawn once the observer
  // reports them on screen (dom.js's data-on-screen), and showing the
  // analysis's mode matrix (as its copy button holds it).
  await page.$eval('#jacobians', (e) => e.scrollIntoView());
  await page.waitForSelector('#jacobians[data-on-screen="true"]', { state: 'attached', timeout: TIMEOUT });
  const pageState = await page.evaluateHandle(async () => (await import('./state.js')).state);
  await page.waitForFunction((state) => document.querySelector('figure.matrix button[aria-label="copy mode matrix"]')?.dataset.tsv
    === state.analysis.jacobians.mode.matrix.map((r) => r.map(String).join('\t')).join('\n'), pageState, { timeout: TIMEOUT });
  const before = await matrices();
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
  const offScreen = await page.$eval('#jacobians', (e) => {
    const r = e.getBoundingClientRect();
    return r.bottom < -200 || r.top > innerHeight + 200;
  });
  assert.ok(offScreen, 'the Jacobians are still on screen at the bottom of the page');
  // The observer's report first: an input before it would render at once.
  await page.waitForSelector('#jacobians[data-on-screen="false"]', { state: 'attached', timeout: TIMEOUT });
  await page.fill('#input-0', '230');
  await page.waitForFunction(() => Math.abs(parseFloat(document.querySelector('#pose-z').textContent) - 230) < 1e-9, null, { timeout: TIMEOUT });
  assert.equal(await matrices(), before, 'off-screen matrices were rebuilt');
  await page.$eval('#jacobians', (e) => e.scrollIntoView());
  await page.waitForFunction((old) => [...document.querySelectorAll('figure.matrix button.copy')].map((x) => x.dataset.tsv).join('|') !== old, before, { timeout: TIMEOUT });
  await page.fill('#input-0', '200');
  await page.waitForFunction(() => Math.abs(parseFloat(document.querySelector('#pose-z').textContent) - 200) < 1e-9, null, { timeout: TIMEOUT });
  // Filling the input scrolled the form into view; how far below it the
  // Jacobians are depends on the page's layout: bring them back on screen.
  await page.$eval('#jacobians', (e) => e.scrollIntoView());
  await page.waitForFunction((old) => [...document.querySelectorAll('figure.matrix button.copy')].map((x) => x.dataset.tsv).join('|') === old, before, { timeout: TIMEOUT });
});

/** The page's current state as request JSON (SI): the analysis request and the map's, spec's and budget's parts (link.js). */
const linkParts = (page) => page.evaluate(async () => JSON.parse(JSON.stringify((await import('./link.js')).parts())));

/** Wait until `pred(linkParts)` holds. */
async function waitParts(page, pred, what) {
  const end = Date.now() + TIMEOUT;
  for (;;) {
    const p = await linkParts(page);
    if (pred(p)) return p;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}: ${JSON.stringify(p).slice(0, 400)}`);
    await page.waitForTimeout(100);
  }
}

/** Pixels of one exact colour on a canvas. */
const countColour = (page, sel, rgb) => page.$eval(sel, (c, rgb) => {
  const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < data.length; i += 4) if (data[i] === rgb[0] && data[i + 1] === rgb[1] && data[i + 2] === rgb[2]) n++;
  return n;
}, rgb);

/** Show lengths and angles in `length`, `angle` (names of describe's choices) on `page`. */
async function chooseUnits(page, length, angle) {
  await page.selectOption('#unit-length', length);
  await page.selectOption('#unit-angle', angle);
  await page.waitForFunction(([l, a]) => [...document.querySelectorAll('[data-unit="length"]')].every((e) => e.textContent === l)
    && [...document.querySelectorAll('[data-unit="angle"]')].every((e) => e.textContent === a), [length, angle], { timeout: TIMEOUT });
  // The analysis shown again in them: the pose table's unit column.
  await page.waitForFunction(([l, a]) => document.querySelector('#pose-x')?.nextElementSibling.textContent === l
    && document.querySelector('#pose-alpha')?.nextElementSibling.textContent === a, [length, angle], { timeout: TIMEOUT });
}

test('specification panel: the required accuracy for a typed spec is the core\'s, with the histogram drawn', async () => {
  const { page } = main;
  // Small errors: µm and arc-seconds (the spec's own default units, describe.specification.units).
  const d0 = await facts(page);
  await chooseUnits(page, d0.specification.units.length.shown, d0.specification.units.angle.shown);
  await page.$eval('#spec', (e) => e.scrollIntoView());
  await page.fill('#spec-z', '10');
  await page.fill('#spec-alpha', '5');
  // The paper's index needs a half-width on each of the mode's inputs.
  await page.fill('#spec-beta', '5');
  await page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  await page.waitForFunction(() => location.hash.includes('spec-z=10') && location.hash.includes('spec-beta=5'), null, { timeout: TIMEOUT });
  const { state: st, spec } = await waitParts(page, (p) => p.spec?.poseSpec?.z && p.spec.poseSpec.beta, 'the spec');
  const d = await facts(page);
  // ±10 µm and ±5 arcsec in SI, by describe's factors.
  assert.ok(Math.abs(spec.poseSpec.z / (10 / d.specification.units.length.factor) - 1) < 1e-12, JSON.stringify(spec));
  assert.ok(Math.abs(spec.poseSpec.alpha / (5 / d.specification.units.angle.factor) - 1) < 1e-12, JSON.stringify(spec));
  // The same spec straight through the wasm module's JSON api.
  const expected = await page.evaluate(async ([st, spec]) => {
    const a = st.task.analysis;
    const core = await import('./pkg/psp3.js');
    const text = core.run_json(JSON.stringify({ geometry: st.geometry, limits: st.limits, task: { specification: {
      mode: a.mode, inputs: a.inputs, poseSpec: spec.poseSpec, exact: true, monteCarlo: {},
    } } }));
    return JSON.parse(text).specification;
  }, [st, spec]);
  const g = expected.guaranteed;
  assert.ok(g.scale > 0, `s* = ${g.scale}`);
  for (const i of [0, 1, 2]) {
    const [value, unit] = (await page.textContent(`#spec-required-${i}`)).trim().split(' ');
    assert.equal(unit, d.specification.units.length.shown);
    const si = Number(value) / d.specification.units.length.factor;
    assert.ok(Math.abs(si - g.actuatorTolerance[i]) <= 1e-5 * g.actuatorTolerance[i], `δq${i + 1}: page ${si}, core ${g.actuatorTolerance[i]} m`);
  }
  const symbol = d.variables.find((v) => v.name === g.binding).symbol;
  assert.equal((await page.textContent('#spec-binding')).trim(), `δ${symbol}`);
  assert.match(await page.textContent('#spec-paper'), /paper/i);
  assert.match(await page.textContent('#spec-paper'), /not a guarantee/i);
  assert.match(await page.textContent('#spec-holds'), expected.exact.holds ? /holds/ : /fails/);
  // The Monte-Carlo histogram of the binding component, drawn by the core.
  assert.equal(await page.inputValue('#spec-hist-component'), g.binding);
  assert.equal(await page.getAttribute('#spec-hist', 'data-drawn'), 'histogram');
  assert.ok((await colours(page, '#spec-hist')) >= 4, 'histogram canvas is blank');
  await page.selectOption('#spec-hist-component', 'alpha');
  assert.ok((await colours(page, '#spec-hist')) >= 4, 'α histogram is blank');
  // The link brings the spec back.
  await page.waitForFunction(() => location.hash.includes('spec-hist-component=alpha'), null, { timeout: TIMEOUT });
  const again = await open(base + (await page.evaluate(() => location.hash)));
  await again.page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await again.page.inputValue('#spec-z'), '10');
  assert.equal(await again.page.textContent('#spec-required-0'), await page.textContent('#spec-required-0'));
  // No half-width left: nothing of the last check stays, the histogram neither.
  for (const id of ['#spec-z', '#spec-alpha', '#spec-beta']) await again.page.fill(id, '');
  await again.page.waitForSelector('#spec[data-state="idle"]', { timeout: TIMEOUT });
  assert.equal(await again.page.getAttribute('#spec-hist', 'data-drawn'), null);
  assert.ok((await colours(again.page, '#spec-hist')) <= 1, 'the histogram of the cleared spec is still drawn');
  assert.deepEqual(again.log.errors, []);
  await again.page.close();
});

test('a bad half-width is marked at its field by the core', async () => {
  const { page } = main;
  await page.fill('#spec-z', '-1');
  await page.waitForSelector('#spec-z[aria-invalid="true"] + .field-error', { timeout: TIMEOUT });
  // A spec is typed in µm: its error says µm.
  assert.match(await page.textContent('#spec-z + .field-error'), /^-1 µm is not allowed: it must be at least [^ ]+ µm and at most [^ ]+ µm$/);
  await page.waitForSelector('#spec[data-state="error"]', { timeout: TIMEOUT });
  await page.fill('#spec-z', '10');
  await page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await page.$$eval('#spec .field-error', (n) => n.length), 0);
});

test('the map shows pass/fail at the actuator accuracy, and the guaranteed-tolerance field', async (t) => {
  const { page } = main;
  const PASS = [120, 200, 120];
  const FAIL = [235, 110, 90];
  const d = await facts(page);
  // The paper's index as a pass/fail field: inverse max |δq1| ≥ accuracy.
  await page.selectOption('#map-field', 'inverseMax0');
  assert.equal(await page.isDisabled('#map-passfail'), true, 'pass/fail needs an accuracy');
  await page.fill('#spec-accuracy', '20');
  await page.waitForFunction(() => !document.querySelector('#map-passfail').disabled, null, { timeout: TIMEOUT });
  await page.check('#map-passfail');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await canvasBox(page, '#map-canvas');
  const pass = await countColour(page, '#map-canvas', PASS);
  const fail = await countColour(page, '#map-canvas', FAIL);
  assert.ok(pass > 100 || fail > 100, `pass/fail map: ${pass} pass, ${fail} fail pixels`);
  const field = d.fields.find((f) => f.name === 'guaranteed');
  if (!field) {
    t.diagnostic('the core lists no guaranteed field yet (the lead adds it on main): its map is not checked');
    await page.uncheck('#map-passfail');
    return;
  }
  // The sweep carries the spec, and the field of s* is drawn.
  await page.waitForFunction(() => location.hash.includes('spec-accuracy=20'), null, { timeout: TIMEOUT });
  await page.selectOption('#map-field', field.name);
  await page.click('#map-run');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const both = [await countColour(page, '#map-canvas', PASS), await countColour(page, '#map-canvas', FAIL)];
  assert.ok(both[0] + both[1] > 100, `guaranteed pass/fail map: ${both}`);
  await page.uncheck('#map-passfail');
  assert.ok((await colours(page, '#map-canvas')) >= 5, 'the guaranteed-tolerance field is blank');
  assert.match(await page.textContent('#map-extremes'), /guaranteed tolerance/);
});

test('error budget panel: the core\'s budget at this pose, its ranking drawn, a synthesis and the dominant-source map', async () => {
  const { page } = main;
  const d = await facts(page);
  const groups = d.budget.groups;
  await page.$eval('#budget', (e) => e.scrollIntoView());
  // The panel lists describe's groups, in its units of small errors.
  assert.equal(await page.$$eval('#budget-groups input[type="number"]', (n) => n.length), groups.length);
  assert.match(await page.textContent('#budget-groups'), new RegExp(groups[1].label));
  // 10 µm on every length group, 5 arcsec on every angle group.
  const typed = (g) => (g.kind === 'angle' ? 5 : 10);
  for (const [i, g] of groups.entries()) await page.fill(`#budget-tol-${i}`, String(typed(g)));
  await page.waitForSelector('#budget[data-state="drawn"]', { timeout: TIMEOUT });
  await page.waitForFunction((n) => location.hash.includes(`budget-tol-${n - 1}=`), groups.length, { timeout: TIMEOUT });
  const { state: st, spec, budget } = await waitParts(page, (p) => p.budget?.tolerances.length === groups.length, 'the budget');
  for (const t of budget.tolerances) {
    const g = groups.find((x) => x.name === t.name);
    const si = typed(g) / d.specification.units[g.kind].factor;
    assert.ok(Math.abs(t.tolerance / si - 1) < 1e-12, `${t.name}: ${t.tolerance} m/rad, want ${si}`);
  }
  // The same budget straight through the wasm module's JSON api.
  const run = (st, spec, budget, free) => page.evaluate(async ([st, spec, budget, free]) => {
    const a = st.task.analysis;
    const task = { mode: a.mode, inputs: a.inputs, tolerances: budget.tolerances };
    if (a.branch) task.branch = a.branch;
    if (spec) Object.assign(task, { poseSpec: spec.poseSpec, exact: budget.exact });
    if (free) task.free = free;
    const core = await import('./pkg/psp3.js');
    return JSON.parse(core.run_json(JSON.stringify({ geometry: st.geometry, limits: st.limits, task: { budget: task } }))).budget;
  }, [st, spec, budget, free]);
  const expected = await run(st, spec, budget, null);
  for (const c of expected.components) {
    const u = d.specification.units[d.variables.find((v) => v.name === c.name).kind];
    for (const [id, want] of [[`#budget-worst-${c.name}`, c.worst], [`#budget-stat-${c.name}`, c.statistical]]) {
      const [value, unit] = (await page.textContent(id)).trim().split(' ');
      assert.equal(unit, u.shown);
      const si = Number(value) / u.factor;
      assert.ok(Math.abs(si - want) <= 1e-5 * Math.abs(want) + 1e-15, `${id}: page ${si}, core ${want}`);
    }
    const dominant = c.dominant ? groups.find((g) => g.name === c.dominant).label : '—';
    assert.equal((await page.textContent(`#budget-dominant-${c.name}`)).trim(), dominant);
  }
  // The ranking of the first constrained component, drawn by the core.
  const first = expected.components.find((c) => c.spec != null)?.name ?? expected.mode[0];
  assert.equal(await page.inputValue('#budget-component'), first);
  assert.equal(await page.getAttribute('#budget-bars', 'data-drawn'), 'bars');
  assert.ok((await colours(page, '#budget-bars')) >= 4, 'bar chart canvas is blank');
  await page.selectOption('#budget-component', 'x');
  assert.ok((await colours(page, '#budget-bars')) >= 4, 'δx bar chart is blank');
  // Every group free: the synthesis sizes them to the spec, as the core does.
  for (const i of groups.keys()) await page.check(`#budget-free-${i}`);
  await page.waitForSelector('#budget-scale-0', { timeout: TIMEOUT });
  await page.waitForSelector('#budget[data-state="drawn"]', { timeout: TIMEOUT });
  const sized = await run(st, spec, budget, groups.map((g) => g.name));
  const s = sized.synthesis.worstCase;
  assert.ok(s.scale > 0, `s = ${s.scale}`);
  const shown = Number((await page.textContent('#budget-scale-0')).trim());
  assert.ok(Math.abs(shown / s.scale - 1) < 1e-3, `scale: page ${shown}, core ${s.scale}`);
  const k = groups.findIndex((g) => g.kind === 'length');
  const [value] = (await page.textContent(`#budget-synth-${k}`)).trim().split(' ');
  const want = s.tolerances.find((t) => t.name === groups[k].name).tolerance[0];
  assert.ok(Math.abs(Number(value) / d.specification.units.length.factor / want - 1) < 1e-5, `${groups[k].name}: ${value} vs ${want} m`);
  // The map's synthesis too, checked exactly once the map rests, as the core says.
  await page.waitForFunction(() => {
    const req = JSON.parse(document.getElementById('maps').dataset.request ?? '{}');
    return req.task?.sweep?.budget?.free?.length > 0 && document.getElementById('map-checks').dataset.state === 'done';
  }, null, { timeout: TIMEOUT });
  const mapExact = await page.evaluate(async () => {
    const req = JSON.parse(document.getElementById('maps').dataset.request);
    req.task.sweep.exactChecks = true;
    const pkg = await import('./pkg/psp3.js');
    return JSON.parse(pkg.run_json(JSON.stringify(req))).sweep.budget.exact;
  });
  assert.ok(mapExact?.length > 0, JSON.stringify(mapExact));
  assert.match(await page.textContent('#map-check-budget'), mapExact.every((c) => c.holds === true) ? /hold the spec exactly/ : /fail the spec exactly/);
  for (const i of groups.keys()) await page.uncheck(`#budget-free-${i}`);
  // A Monte-Carlo over every source, in the worker.
  await page.check('#budget-mc');
  await page.waitForSelector('#budget-mc-q99-z', { timeout: TIMEOUT });
  assert.match(await page.textContent('#budget-mc-out'), /samples/);
  await page.uncheck('#budget-mc');
  await page.waitForFunction(() => !document.querySelector('#budget-mc-q99-z'), null, { timeout: TIMEOUT });
  // The map carries the tolerances: its dominant source per cell, as
  // categories named by the core's group labels.
  const dom = d.fields.find((f) => f.unit === 'group' && f.index === 0);
  await page.selectOption('#map-field', dom.name);
  await page.click('#map-run');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  assert.ok((await colours(page, '#map-canvas')) >= 4, 'the dominant-source map is blank');
  const box = await canvasBox(page, '#map-canvas');
  const f = await page.$eval('#map-canvas', (c) => JSON.parse(c.dataset.frame));
  const ratio = box.w / (await page.$eval('#map-canvas', (c) => c.width));
  await page.mouse.move(box.x + ((f.left + f.right) / 2) * ratio, box.y + ((f.top + f.bottom) / 2) * ratio);
  const labels = groups.map((g) => g.label);
  await page.waitForFunction((labels) => labels.includes(document.querySelector('#map-hover-text')?.dataset.category), labels, { timeout: TIMEOUT });
  // The CSV has a column per field the budget map computed (the budget's 18, s* with a spec), each named once.
  const csv = (await downloaded(page, '#map-csv')).toString('utf8').trim().split('\n');
  const head = csv[1].split(',').map((c) => c.replace(/ \(.*\)$/, ''));
  assert.equal(new Set(head).size, head.length, `a CSV column named twice: ${csv[1]}`);
  assert.ok(head.includes('dominantX') && head.includes('budgetStatisticalGamma'), csv[1]);
  assert.ok([3 + 28, 3 + 29].includes(head.length), `${head.length} CSV columns: ${csv[1]}`);
  const domCol = head.indexOf('dominantX');
  const reachable = csv.slice(2).map((l) => l.split(',')).find((c) => c[2] === '0');
  assert.ok(reachable[domCol] !== '' && Number.isInteger(Number(reachable[domCol])) && Number(reachable[domCol]) < groups.length, `dominant group ${reachable[domCol]}`);
  // The first line keys the dominant-source codes to the groups.
  assert.match(csv[0], /; dominant groups: 0 [A-Za-z.]+(, \d+ [A-Za-z.]+)*$/);
  await page.selectOption('#map-field', 'det');
  // A bad tolerance is marked at its field.
  await page.fill('#budget-tol-0', '-1');
  await page.waitForSelector('#budget-tol-0[aria-invalid="true"] + .field-error', { timeout: TIMEOUT });
  await page.fill('#budget-tol-0', String(typed(groups[0])));
  await page.waitForSelector('#budget[data-state="drawn"]', { timeout: TIMEOUT });
  // The link brings the budget back.
  await page.waitForFunction(() => !location.hash.includes('budget-free'), null, { timeout: TIMEOUT });
  const again = await open(base + (await page.evaluate(() => location.hash)));
  await again.page.waitForSelector('#budget[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await again.page.textContent('#budget-worst-x'), await page.textContent('#budget-worst-x'));
  assert.equal(await again.page.inputValue('#budget-component'), 'x');
  assert.deepEqual(again.log.errors, []);
  await again.page.close();
  // Back to the page's default units for the tests after this one.
  await chooseUnits(page, d.units.length.shown, d.units.angle.shown);
});

test('a minus sign typed alone is not an error yet; the number it starts is', async () => {
  const { page } = main;
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  await page.click('#input-1');
  await page.keyboard.press('Control+A');
  await page.keyboard.type('-');
  await page.waitForTimeout(400);
  assert.equal(await page.$$eval('#inputs .field-error', (n) => n.length), 0, 'a lone minus sign is marked');
  assert.doesNotMatch(await page.textContent('#form-status'), /number/);
  assert.equal(await page.getAttribute('#results', 'data-state'), 'ready');
  assert.equal(await page.$eval('#results', (r) => r.classList.contains('stale')), false, 'the results were greyed');
  await page.keyboard.type('5');
  await page.waitForFunction(() => Math.abs(parseFloat(document.querySelector('#pose-alpha').textContent) + 5) < 1e-9, null, { timeout: TIMEOUT });
  // Left half typed, it is judged: not a number.
  await page.keyboard.press('Control+A');
  await page.keyboard.type('-');
  await page.keyboard.press('Tab');
  await page.waitForSelector('#input-1[aria-invalid="true"] + .field-error', { timeout: TIMEOUT });
  await page.fill('#input-1', '0');
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  assert.equal(await page.$$eval('#inputs .field-error', (n) => n.length), 0);
});

test('the map can be read by keyboard: arrows move a cell cursor, Enter moves the robot there', async () => {
  const { page } = main;
  await page.selectOption('#map-field', 'det');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await page.focus('#map-canvas');
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.isVisible('#map-cursor'), true, 'no visible cursor');
  // The cell the core reads out under the cursor: its grid values, shown (°), at full precision.
  const where = async () => {
    assert.match(await page.textContent('#map-hover'), /α = -?[\d.]+ °, β = -?[\d.]+ °/);
    return page.$eval('#map-hover-text', (t) => [Number(t.dataset.u), Number(t.dataset.v)]);
  };
  const first = await where();
  const box1 = await page.$eval('#map-cursor', (b) => b.getBoundingClientRect().x);
  await page.keyboard.press('ArrowRight');
  const second = await where();
  assert.ok(second[0] > first[0] && second[1] === first[1], `ArrowRight: ${first} → ${second}`);
  assert.ok((await page.$eval('#map-cursor', (b) => b.getBoundingClientRect().x)) > box1, 'the cursor did not move right');
  await page.keyboard.press('ArrowUp');
  const third = await where();
  assert.ok(third[1] > second[1] && third[0] === second[0], `ArrowUp: ${second} → ${third}`);
  assert.match(await page.textContent('#map-cell'), /Cursor/);
  // Focus elsewhere: Enter would not reach the map, so the summary does not offer it.
  await page.focus('#map-field');
  assert.doesNotMatch((await page.isVisible('#map-cell')) ? await page.textContent('#map-cell') : '', /Enter moves/);
  await page.focus('#map-canvas');
  await page.keyboard.press('Enter');
  // The field holds 12 digits, the results 6.
  await page.waitForFunction((a) => Math.abs(Number(document.querySelector('#input-1').value) - a) < 1e-9, third[0], { timeout: TIMEOUT });
  assert.ok(Math.abs(Number(await page.inputValue('#input-2')) - third[1]) < 1e-9);
  await page.waitForFunction((a) => Math.abs(parseFloat(document.querySelector('#pose-alpha').textContent) - a) < 1e-4, third[0], { timeout: TIMEOUT });
  assert.equal(await page.getAttribute('#results', 'data-state'), 'ready');
});

test('a tap on the map (touch, pointer events) reads the cell and moves the robot there', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await canvasBox(page, '#map-canvas');
  const target = await mapPoint(page, (-20 * Math.PI) / 180, (12 * Math.PI) / 180);
  const kinds = [];
  await page.$eval('#map-canvas', (c) => c.addEventListener('pointerdown', (e) => { window.__pointerKinds = [...(window.__pointerKinds ?? []), e.pointerType]; }));
  // A real touch, through the browser's input pipeline (not a mouse).
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 1 });
  const point = [{ x: target.x, y: target.y }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: point });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  kinds.push(...(await page.evaluate(() => window.__pointerKinds ?? [])));
  assert.deepEqual(kinds, ['touch']);
  await page.waitForFunction(() => document.querySelector('#input-1').value === '-20', null, { timeout: TIMEOUT });
  assert.equal(await page.inputValue('#input-2'), '12');
  assert.match(await page.textContent('#map-hover'), /α = -20 °, β = 12 °/);
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  assert.ok(Math.abs((await num(page, '#pose-alpha')) + 20) < 1e-6);
  await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: false });
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('the trajectory follows the pose until the user moves it', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await page.inputValue('#traj-center-0'), '200');
  await page.fill('#input-0', '230');
  await page.waitForFunction(() => document.querySelector('#traj-center-0').value === '230', null, { timeout: TIMEOUT });
  assert.equal(await page.inputValue('#traj-start-0'), '230');
  // The user moves the path: it stays where they put it.
  await page.fill('#traj-center-0', '240');
  await page.fill('#input-0', '250');
  await page.waitForFunction(() => Math.abs(parseFloat(document.querySelector('#pose-z').textContent) - 250) < 1e-9, null, { timeout: TIMEOUT });
  assert.equal(await page.inputValue('#traj-center-0'), '240');
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a long trajectory is computed in a worker: the page answers while it runs, and shows it when done', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
  const most = (await facts(page)).limits.maxSamples;
  await page.$eval('#trajectory', (e) => e.scrollIntoView());
  await page.fill('#traj-samples', String(most));
  await page.click('#traj-run');
  // Computed on this thread, the click would return only once it was drawn.
  assert.equal(await page.getAttribute('#trajectory', 'data-state'), 'running');
  assert.match(await page.textContent('#traj-status'), /worker/);
  await page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
  assert.match(await page.textContent('#traj-status'), new RegExp(`^${most} samples`));
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('each extreme of the map says what it is, which tolerance it assumes and over which cells', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const d = await facts(page);
  const s = await page.evaluate(async () => {
    const { state } = await import('./state.js');
    return { reachable: state.sweep.reachableCount, cells: state.sweep.status.length, mode: state.sweep.mode };
  });
  assert.ok(s.reachable > 0 && s.reachable <= s.cells);
  const over = `over ${s.reachable} reachable of ${s.cells} cells`;
  const rows = await page.$$eval('#map-extremes tr', (r) => r.map((x) => x.textContent));
  // The actuator box the sweep assumed: the core's default, in mm.
  const box = `±${Number((d.defaults.actuatorTolerance * d.units.length.factor).toPrecision(6))} ${d.units.length.shown}`;
  const maximax = rows.filter((r) => r.includes('maximax of'));
  const minimax = rows.filter((r) => r.includes('minimax of'));
  assert.equal(maximax.length, 4, rows.join('\n'));
  assert.equal(minimax.length, 3, rows.join('\n'));
  for (const r of maximax) {
    assert.ok(r.includes(over), r);
    assert.ok(r.includes(`under the actuator box ${box}`), r);
  }
  for (const [i, r] of minimax.entries()) {
    assert.ok(r.includes(`minimax of |δq${i + 1}| ${over}`), r);
    assert.match(r, /for the pose box ±\(δz [\d.e-]+ mm, δα [\d.e-]+ °, δβ [\d.e-]+ °\)/);
  }
  assert.match(await page.textContent('#map-extremes caption'), new RegExp(`${s.reachable} reachable cells of ${s.cells}`));
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('once the map rests its first-order figures are checked exactly, off the map\'s own path, and a spec\'s guaranteed box at its binding cell', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  // The map's own sweep computes no checks: no change waits for them.
  assert.equal(JSON.parse(await page.getAttribute('#maps', 'data-request')).task.sweep.exactChecks, false);
  const height = () => page.$eval('#maps', (e) => e.getBoundingClientRect().height);
  const beforeChecks = await height();
  await page.waitForSelector('#map-checks[data-state="done"]', { state: 'attached', timeout: TIMEOUT });
  const d = await facts(page);
  // The same request with exactChecks, straight through the core.
  const core = () => page.evaluate(async () => {
    const req = JSON.parse(document.getElementById('maps').dataset.request);
    req.task.sweep.exactChecks = true;
    const pkg = await import('./pkg/psp3.js');
    return JSON.parse(pkg.run_json(JSON.stringify(req))).sweep;
  });
  let s = await core();
  const maximax = s.firstOrderChecks.filter((c) => /^maximax\d$/.test(c.at));
  assert.equal(maximax.length, 3, JSON.stringify(s.firstOrderChecks));
  for (const c of maximax) {
    // A 1 mm box well inside the workspace is nearly linear: exact ≈ linear.
    const shown = await num(page, `#map-check-${c.at}`);
    assert.ok(Math.abs(shown - 1) < 0.05, `${c.at}: exact ÷ linear ${shown}`);
    assert.ok(Math.abs(shown - c.ratio) <= 1e-5, `${c.at}: page ${shown}, core ${c.ratio}`);
    const row = await page.$eval(`#map-check-${c.at}`, (td) => td.parentElement.textContent);
    // What the check is comes from the core; the components are the mode's.
    assert.ok(row.includes(d.firstOrderChecks.find((k) => k.name === c.at).meaning), row);
    assert.match(row, /reliable/);
  }
  assert.match(await page.textContent('#map-checks caption'), new RegExp(`≤ ${d.limits.firstOrderRatio}`));
  // The verdict in the closed box's summary line: the box does not grow as checks come, nothing below it moves.
  assert.equal(await page.textContent('#map-checks-verdict'), `all ${s.firstOrderChecks.length} checks reliable`);
  assert.equal(await page.getAttribute('#map-checks-verdict', 'class'), 'ok');
  assert.equal(await height(), beforeChecks, 'the map section changed height as its checks came');
  // A pose spec: the guaranteed box s*·w is checked where it binds.
  await page.fill('#spec-z', '10');
  await page.waitForFunction(() => {
    const req = JSON.parse(document.getElementById('maps').dataset.request ?? '{}');
    return req.task?.sweep?.poseSpec?.z > 0 && document.getElementById('map-checks').dataset.state === 'done';
  }, null, { timeout: TIMEOUT });
  s = await core();
  const g = s.firstOrderChecks.find((c) => c.at === 'guarantee');
  assert.ok(g && g.ratio > 0, JSON.stringify(s.firstOrderChecks));
  assert.ok(Math.abs((await num(page, '#map-check-guarantee')) - g.ratio) <= 1e-5);
  assert.match(await page.textContent('#map-check-holds'), s.guarantee.exact.holds ? /the spec holds exactly/ : /the spec fails exactly: the exact worst error goes [0-9.e-]+ % past a half-width/);
  assert.match(await page.textContent('#map-checks-verdict'), s.guarantee.exact.holds ? /the guaranteed box holds at its binding cell$/ : /the guaranteed box fails at its binding cell$/);

  // A tolerance change: the checks shown are marked as the last map's until the new ones come.
  await page.fill('#spec-z', '12');
  await page.waitForFunction(() => document.getElementById('map-checks').dataset.state !== 'done', null, { timeout: TIMEOUT });
  await page.waitForSelector('#map-checks[data-state="done"]', { state: 'attached', timeout: TIMEOUT });
  s = await core();
  assert.ok(Math.abs((await num(page, '#map-check-guarantee')) - s.firstOrderChecks.find((c) => c.at === 'guarantee').ratio) <= 1e-5);
  // A sweep started and cancelled: the map on screen is still this one, and so are its checks.
  const shown = await page.textContent('#map-checks-verdict');
  await page.fill('#map-u-count', '1000');
  await page.fill('#map-v-count', '1000');
  await page.click('#map-run');
  await page.waitForSelector('#maps[data-state="running"]', { timeout: TIMEOUT });
  assert.equal(await page.textContent('#map-checks-verdict'), 'checking…');
  await page.waitForSelector('#map-cancel:not([disabled])', { timeout: TIMEOUT });
  await page.click('#map-cancel');
  await page.waitForFunction(() => document.querySelector('#map-status').textContent === 'cancelled', null, { timeout: TIMEOUT });
  await page.waitForSelector('#map-checks[data-state="done"]', { state: 'attached', timeout: TIMEOUT });
  assert.equal(await page.textContent('#map-checks-verdict'), shown);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('the hover reads its cell again after a redraw; a map that could not be drawn says so until one is, and is not read through the last map', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const summary = await page.textContent('#map-status');
  await canvasBox(page, '#map-canvas');
  const [u, v] = [(-12 * Math.PI) / 180, (16 * Math.PI) / 180];
  const target = await mapPoint(page, u, v);
  await page.mouse.move(target.x, target.y);
  const before = await page.textContent('#map-hover-text');
  // Another field: the same cell read again, in that field.
  await page.selectOption('#map-field', 'directMax1');
  const after = await page.textContent('#map-hover-text');
  assert.notEqual(after, before);
  assert.match(after, /α = -12 °, β = 16 °/);
  const value = Number(await page.getAttribute('#map-hover-text', 'data-value'));
  const expected = await page.evaluate(async () => {
    const { state } = await import('./state.js');
    const s = state.sweep;
    const i = 42 * s.u.count + 21;
    return s.cells.directMax1[i] * JSON.parse(document.getElementById('map-canvas').dataset.frame).valueFactor;
  });
  assert.ok(Math.abs(value - expected) <= 1e-5 * expected, `hover ${value}, cell ${expected}`);
  // The pointer leaves: the hint again.
  await page.mouse.move(1, 1);
  assert.equal(await page.$('#map-hover-text'), null);
  // A sweep the core cannot draw (its packed status spoilt in the page).
  await page.evaluate(async () => {
    const { state } = await import('./state.js');
    window.__status = state.sweep.packed.status;
    state.sweep.packed.status = 'not a typed array';
  });
  await page.selectOption('#map-field', 'det');
  assert.match(await page.textContent('#map-status'), /^could not draw the map: /);
  assert.equal(await page.getAttribute('#map-status', 'class'), 'status error');
  // Not read through the last map's frame.
  await page.mouse.move(target.x, target.y);
  assert.equal(await page.$('#map-hover-text'), null, 'a cell read without a map');
  // Mended, a redraw without a new sweep: the sweep's summary is back.
  await page.evaluate(async () => {
    const { state } = await import('./state.js');
    state.sweep.packed.status = window.__status;
  });
  await page.selectOption('#map-field', 'directMax1');
  assert.equal(await page.textContent('#map-status'), summary);
  assert.equal(await page.getAttribute('#map-status', 'class'), 'status');
  const again = await mapPoint(page, u, v);
  await page.mouse.move(again.x, again.y);
  assert.match(await page.textContent('#map-hover-text'), /α = -12 °, β = 16 °/);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a planar pair of a length and an angle has no norm: not defined, in the results and over the map', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await page.selectOption('#mode', 'x,z,alpha');
  await page.waitForFunction(() => document.querySelector('#input-label-0')?.textContent.startsWith('x'), null, { timeout: TIMEOUT });
  await page.waitForFunction(() => document.querySelector('#direct-planar')?.parentElement.textContent.includes('not defined'), null, { timeout: TIMEOUT });
  await page.waitForFunction(() => JSON.parse(document.getElementById('maps').dataset.request ?? '{}').task?.sweep?.mode?.join(',') === 'x,z,alpha'
    && document.getElementById('maps').dataset.state === 'drawn', null, { timeout: TIMEOUT });
  const row = await page.$$eval('#map-extremes tr', (r) => r.map((x) => x.textContent).find((t) => t.startsWith('Largest planar error')));
  assert.match(row, /not defined/, row);
  assert.doesNotMatch(row, /SI|mixed/, row);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('each copy button is named after its matrix, and can copy the labels too', async () => {
  const { page } = main;
  await page.$eval('#jacobians', (e) => e.scrollIntoView());
  await page.waitForSelector('figure.matrix button.copy', { timeout: TIMEOUT });
  const names = await page.$$eval('figure.matrix', (f) => f.map((x) => [x.querySelector('figcaption strong').textContent, x.querySelector('button.copy')?.getAttribute('aria-label')]));
  assert.ok(names.length >= 10);
  for (const [name, label] of names) if (label !== undefined && label !== null) assert.equal(label, `copy ${name}`);
  const texts = await page.$$eval('figure.matrix button.copy', (b) => b.map((x) => [x.textContent, x.getAttribute('aria-label')]));
  for (const [text, label] of texts) assert.equal(text, label, 'a copy button\'s text is not its name');
  assert.equal(new Set(names.map(([, l]) => l)).size, names.length, 'two copy buttons share a name');
  const jfijm = await page.$('figure.matrix button[aria-label="copy JFIJM"]');
  assert.ok(jfijm, 'no button named “copy JFIJM”');
  const [plain, labelled] = await jfijm.evaluate((b) => [b.dataset.tsv, b.dataset.tsvLabelled]);
  const rows = labelled.split('\n');
  assert.equal(rows.length, plain.split('\n').length + 1, 'labelled: a header row more');
  assert.ok(rows[0].startsWith('\t') && rows[0].split('\t').length === 7, rows[0]);
  assert.equal(rows[1].split('\t')[0], 'q̇₁');
  assert.equal(rows[1].split('\t').slice(1).join('\t'), plain.split('\n')[0]);
  // What the button puts on the clipboard follows the option.
  await browser.grantPermissions(['clipboard-read', 'clipboard-write']);
  await page.check('#copy-labels');
  await jfijm.click();
  await page.waitForFunction(() => document.querySelector('figure.matrix button[aria-label="copy JFIJM"]').textContent !== 'copy JFIJM', null, { timeout: TIMEOUT });
  assert.equal(await jfijm.textContent(), 'copied');
  assert.equal(await page.evaluate(() => navigator.clipboard.readText()), labelled);
  await page.uncheck('#copy-labels');
});

test('an out-of-limits pose says which limit and by how much, in display units, and marks the legs', async () => {
  const { page, log } = await open(base);
  const d = await facts(page);
  await page.fill('#input-0', '2000');
  await page.waitForSelector('#analysis-status[data-code="outOfLimits"]', { timeout: TIMEOUT });
  assert.equal(await page.textContent('#analysis-status'), 'outOfLimits');
  const meaning = d.analysis.statuses.find((x) => x.name === 'outOfLimits').meaning;
  assert.equal(await page.getAttribute('#analysis-status', 'title'), meaning);
  assert.ok((await page.textContent('#status-meaning')).includes(meaning));
  assert.ok(await page.$eval('#analysis-status', (b) => b.classList.contains('bad')), 'the badge does not look bad');
  // The core's violations, shown in mm: stroke 0–400 mm, 1600 mm beyond.
  const { state: st } = await linkParts(page);
  const res = await page.evaluate(async (st) => (await import('./pkg/psp3.js')).run(st).analysis, st);
  const vs = res.solutions[res.chosen].violations;
  assert.ok(vs.length >= 1);
  const items = await page.$$eval('#status-violations li', (l) => l.map((x) => x.textContent));
  assert.equal(items.length, vs.length);
  const mmOf = (si) => String(Number((si * d.units.length.factor).toPrecision(6)));
  for (const [k, v] of vs.entries()) {
    assert.equal(v.unit, 'length');
    assert.equal(items[k], `leg ${v.leg} ${v.limit}: ${mmOf(v.value)} mm, ${mmOf(v.excess)} mm beyond its range ${mmOf(v.min)} … ${mmOf(v.max)} mm`);
  }
  assert.ok(items.some((t) => t.includes('2000 mm, 1600 mm beyond')), items.join('\n'));
  // The violating legs are marked in the Legs card, and named at the 3D view.
  const marked = await page.$$eval('#legs-out th.violating', (l) => l.map((x) => x.textContent));
  assert.deepEqual(marked, [...new Set(vs.map((v) => v.leg))].map((l) => `leg ${l} ⚠`));
  await page.$eval('#view', (e) => e.scrollIntoView());
  await page.waitForFunction(() => document.querySelector('#view-violations').textContent.includes('outside the limits'), null, { timeout: TIMEOUT });
  // The Specification panel, computed at this pose, says so too.
  await page.fill('#spec-z', '10');
  await page.$eval('#spec', (e) => e.scrollIntoView());
  await page.waitForFunction(() => /outside the workspace limits/.test(document.querySelector('#spec-status').textContent), null, { timeout: TIMEOUT });
  await page.fill('#spec-z', '');
  await page.fill('#input-0', '200');
  await page.waitForSelector('#analysis-status[data-code="ok"]', { timeout: TIMEOUT });
  assert.equal(await page.$$eval('#status-violations', (l) => l.length), 0);
  // The view is drawn once in view again (the spec panel was scrolled to).
  await page.$eval('#view', (e) => e.scrollIntoView());
  await page.waitForFunction(() => document.querySelector('#view-violations').textContent === '', null, { timeout: TIMEOUT });
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a pose near an inverse-kinematic singularity is ill-conditioned, with κ; at it the rates are undefined', async () => {
  const { page, log } = await open(base);
  const d = await facts(page);
  await page.selectOption('#mode', 'x,y,z');
  await page.waitForFunction(() => document.querySelector('#input-label-0')?.textContent.startsWith('x'), null, { timeout: TIMEOUT });
  assert.equal(await page.inputValue('#geo-h'), '0');
  await page.fill('#input-0', '0.01');
  await page.waitForSelector('#analysis-status[data-code="illConditioned"]', { timeout: TIMEOUT });
  const { state: st } = await linkParts(page);
  const res = await page.evaluate(async (st) => (await import('./pkg/psp3.js')).run(st).analysis, st);
  assert.equal(res.status.code, 'illConditioned');
  const text = await page.textContent('#status-conditioning');
  const grade = d.analysis.conditioning.find((g) => g.name === 'illConditioned');
  assert.ok(text.includes(`Conditioning: illConditioned, κ = ${Number(res.status.conditioning.kappa.toPrecision(3))}`), text);
  assert.ok(text.includes(grade.meaning), text);
  assert.ok((await page.textContent('#status-meaning')).includes(d.analysis.statuses.find((x) => x.name === 'illConditioned').meaning));
  assert.ok(await page.$eval('#analysis-status', (b) => b.classList.contains('warn')));
  // Rates asked for at the singularity itself (x = 0): withheld, said so.
  await page.fill('#rate-0', '1');
  await page.waitForSelector('#velocity-out table', { timeout: TIMEOUT });
  await page.fill('#input-0', '0');
  await page.waitForSelector('#analysis-status[data-code="singular"]', { timeout: TIMEOUT });
  assert.equal(await page.textContent('#rates-undefined'), 'Velocity and acceleration: undefined at a singularity (the pose is singular).');
  assert.equal(await page.$$eval('#velocity-out table, #acceleration-out table', (t) => t.length), 0);
  assert.equal(await page.isVisible('#status-rates'), true);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a trajectory through an inverse-kinematic singularity lists the failing sample and each sample\'s grade', async () => {
  const { page, log } = await open(base);
  await page.selectOption('#mode', 'x,y,z');
  await page.waitForFunction(() => document.querySelector('#input-label-0')?.textContent.startsWith('x'), null, { timeout: TIMEOUT });
  await page.selectOption('#traj-kind', 'line');
  for (const [id, v] of [['traj-start-0', -10], ['traj-start-1', 0], ['traj-start-2', 200], ['traj-end-0', 10], ['traj-end-1', 0], ['traj-end-2', 200], ['traj-samples', 11]]) await page.fill(`#${id}`, String(v));
  await page.click('#traj-run');
  await page.waitForFunction(() => /11 samples/.test(document.querySelector('#traj-status').textContent), null, { timeout: TIMEOUT });
  const { state: st } = await linkParts(page);
  const t = await page.evaluate(async () => {
    const { state } = await import('./state.js');
    return state.trajectory;
  });
  const failing = t.failures.map((f, i) => [f, i]).filter(([f]) => f != null);
  assert.equal(failing.length, 1, JSON.stringify(t.failures));
  assert.equal(t.conditioning[5], 'nearSingular');
  assert.ok(st);
  assert.match(await page.textContent('#traj-status'), /0 unsolved, 1 without rates, .*conditioning: 10 wellConditioned, 1 nearSingular/);
  assert.equal(await page.isVisible('#traj-failures'), true);
  await page.click('#traj-failures summary');
  const items = await page.$$eval('#traj-failures li', (l) => l.map((x) => x.textContent));
  assert.equal(items.length, 1);
  assert.ok(items[0].startsWith('sample 6, t = ') && items[0].includes('(nearSingular)') && items[0].endsWith(failing[0][0]), items[0]);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a range error is phrased in the unit the field is typed in', async () => {
  const { page, log } = await open(base);
  await page.fill('#tol-q-0', '-1');
  await page.waitForSelector('#tol-q-0[aria-invalid="true"] + .field-error', { timeout: TIMEOUT });
  const note = await page.textContent('#tol-q-0 + .field-error');
  assert.equal(note, '-1 mm is not allowed: it must be more than 0 mm and at most 1000 mm');
  assert.doesNotMatch(await page.textContent('#form-status'), /0\.001|\bm\b,/);
  assert.match(await page.textContent('#form-status'), /-1 mm is not allowed/);
  await page.fill('#tol-q-0', '1');
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('one unit per kind: a unit choice shows in the tables, the colour bar, the hover and the labels', async () => {
  const { page, log } = await open(base);
  const d = await facts(page);
  // The choices are describe's, the default first.
  for (const kind of ['length', 'angle']) {
    assert.deepEqual(await page.$$eval(`#unit-${kind} option`, (o) => o.map((x) => x.value)), d.units[kind].choices.map((c) => c.shown));
  }
  const [um, mrad] = [d.units.length.choices.find((c) => c.factor === 1e6).shown, d.units.angle.choices.find((c) => c.factor === 1000).shown];
  await chooseUnits(page, um, mrad);
  // The form's values are the same quantities in the new units.
  assert.equal(await page.inputValue('#input-0'), String(0.2 * 1e6));
  assert.equal(await page.inputValue('#geo-a'), String(Number((0.181 * 1e6).toPrecision(12))));
  await page.selectOption('#map-field', 'directMax0');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const frame = await page.evaluate(() => JSON.parse(document.querySelector('#map-canvas').dataset.frame));
  assert.equal(frame.valueUnit, um);
  assert.equal(frame.uUnit, mrad);
  assert.equal(frame.vUnit, mrad);
  await canvasBox(page, '#map-canvas');
  const target = await mapPoint(page, (-12 * Math.PI) / 180, (16 * Math.PI) / 180);
  await page.mouse.move(target.x, target.y);
  const hover = await page.textContent('#map-hover');
  assert.ok(hover.includes(` ${um}`) && hover.includes(` ${mrad}`), hover);
  // Nowhere on the map, in the results or the form a length in mm or an angle in degrees.
  const others = [...d.units.length.choices, ...d.units.angle.choices].map((c) => c.shown).filter((u) => u !== um && u !== mrad);
  const texts = await page.$$eval('#maps .map-side, #results, #inputs fieldset:not(.units) label, #spec, #budget, #trajectory .traj-controls', (els) => els.map((e) => [e.id || e.className, e.innerText]));
  // (innerText: what is shown; a hidden label reads empty.)
  assert.ok(texts.filter(([, t]) => t.trim()).length > 10);
  assert.ok(texts.find(([w]) => w === 'results')[1].length > 500, 'the results are not laid out');
  for (const [where, text] of texts) {
    for (const u of others) {
      const re = new RegExp(`(^|[\\s(\\d])${u.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}([\\s)/²³·,.:]|$)`, 'm');
      assert.ok(!re.test(text), `${where} shows ${u}: …${text.slice(Math.max(0, text.search(re) - 60), text.search(re) + 40)}…`);
    }
  }
  assert.ok((await page.textContent('#map-extremes')).includes(` ${um}`));
  assert.ok((await page.textContent('#pose-out')).includes(mrad));
  // The link keeps the choice; Reset keeps it too.
  await page.waitForFunction((u) => location.hash.includes(`unit-length=${encodeURIComponent(u)}`), um, { timeout: TIMEOUT });
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('the map: a robust colour range, and a constant field has no extreme location', async () => {
  const { page, log } = await open(base);
  await page.selectOption('#map-field', 'inverseMax0');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const range = () => page.evaluate(() => JSON.parse(document.querySelector('#map-canvas').dataset.frame).colourRange);
  const full = await range();
  await page.check('#map-robust');
  await page.waitForFunction((max) => JSON.parse(document.querySelector('#map-canvas').dataset.frame).colourRange.max < max, full.max, { timeout: TIMEOUT });
  const robust = await range();
  assert.ok(robust.clippedHigh || robust.clippedLow, JSON.stringify(robust));
  await page.uncheck('#map-robust');
  // XYZ: every actuator moves z one for one, δz is the same everywhere.
  await page.selectOption('#mode', 'x,y,z');
  await page.waitForFunction(() => document.querySelector('#input-label-0')?.textContent.startsWith('x'), null, { timeout: TIMEOUT });
  await page.selectOption('#map-field', 'directMax2');
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await page.waitForSelector('#map-canvas[data-constant="true"]', { timeout: TIMEOUT });
  const row = await page.$$eval('#map-extremes tr', (r) => r.map((x) => x.textContent).find((t) => t.includes('|δz|')));
  assert.ok(row.includes('constant') && !/ at x = /.test(row), row);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('no console errors on the main page', async () => {
  const { page, log } = main;
  await page.screenshot({ path: path.join(ARTIFACTS, 'page-after.png'), fullPage: true });
  assert.deepEqual(log.errors, []);
  assert.deepEqual(log.dialogs, []);
});

test('layout: no section overflows sideways at 400, 800 and 1400 px; at 1400 px the map is beside the results', async () => {
  for (const width of [400, 800, 1400]) {
    const page = await browser.newPage();
    await page.setViewportSize({ width, height: 1000 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(base);
    await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
    await page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
    // Every table scrolls inside its own box: JFIJM keeps its last column.
    await page.$eval('#jacobians', (e) => e.scrollIntoView());
    await page.waitForSelector('figure.matrix button[aria-label="copy JFIJM"]', { timeout: TIMEOUT });
    const jfijm = await page.$eval('figure.matrix:has(button[aria-label="copy JFIJM"]) .scroll', (box) => {
      const last = box.querySelector('tr:first-child > :last-child').getBoundingClientRect();
      const b = box.getBoundingClientRect();
      return { overflow: getComputedStyle(box).overflowX, scroll: box.scrollWidth, client: box.clientWidth, lastRight: last.right - b.left + box.scrollLeft };
    });
    assert.ok(['auto', 'scroll'].includes(jfijm.overflow) || jfijm.scroll <= jfijm.client, `${width} px: JFIJM's box does not scroll (${jfijm.overflow})`);
    assert.ok(jfijm.lastRight <= jfijm.scroll + 1, `${width} px: JFIJM's last column is cut off`);
    if (width === 1400) assert.ok(jfijm.scroll <= jfijm.client + 1, `1400 px: JFIJM does not fit (${jfijm.scroll} > ${jfijm.client})`);
    await page.evaluate(() => window.scrollTo(0, 0));
    if (width === 1400) {
      // The first screen holds the results' pose and the map together.
      const seen = await page.evaluate(() => ['#pose-out', '#map-canvas', '#analysis-status'].map((q) => {
        const r = document.querySelector(q).getBoundingClientRect();
        return r.top >= 0 && r.top < innerHeight && r.left >= 0 && r.right <= innerWidth;
      }));
      assert.deepEqual(seen, [true, true, true], 'at 1400 px the pose, the map and the status are not on the first screen together');
    }
    await page.screenshot({ path: path.join(ARTIFACTS, `page-${width}-top.png`) });
    // Every section laid out (as printed, content-visibility draws all).
    await page.emulateMedia({ media: 'print' });
    const over = await page.evaluate(() => {
      const out = [];
      const sel = 'header, main, footer, section, .card, fieldset, figure, form, .map-controls, .traj-controls, .spec-results, .spec-plot, .map-body, .map-side, .cards, .matrices';
      for (const el of document.querySelectorAll(sel)) {
        if (!el.getClientRects().length) continue;
        if (el.scrollWidth > el.clientWidth + 1) out.push(`${el.tagName.toLowerCase()}#${el.id}.${el.className}: ${el.scrollWidth} > ${el.clientWidth}`);
      }
      const doc = document.documentElement;
      if (doc.scrollWidth > doc.clientWidth) out.push(`page: ${doc.scrollWidth} > ${doc.clientWidth}`);
      return out;
    });
    assert.deepEqual(over, [], `${width} px: overflowing sideways`);
    await page.screenshot({ path: path.join(ARTIFACTS, `page-${width}.png`), fullPage: true });
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('embedded at 800 px (the README\'s 900 px iframe), the first screen shows results, not only the form', async () => {
  const page = await browser.newPage();
  await page.setViewportSize({ width: 800, height: 900 });
  await page.goto(`${base}#embed`);
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  const seen = await page.evaluate(() => ['#analysis-status', '#pose-out', '#input-0'].map((q) => {
    const r = document.querySelector(q).getBoundingClientRect();
    return r.top >= 0 && r.top < innerHeight - 40 && r.left >= 0 && r.right <= innerWidth;
  }));
  assert.deepEqual(seen, [true, true, true], 'at 800 px the status, the pose and the form are not on the first screen together');
  await page.screenshot({ path: path.join(ARTIFACTS, 'page-800-embed.png') });
  await page.close();
});

test('Back and Forward move through committed pose changes', async () => {
  const { page, log } = await open(base);
  await page.evaluate(() => { window.__samePage = true; });
  const commitZ = async (z) => {
    await page.fill('#input-0', String(z));
    await page.press('#input-0', 'Tab');
    await page.waitForFunction((z) => location.hash.includes(`input-0=${z}`), z, { timeout: TIMEOUT });
  };
  const shows = (z) => page.waitForFunction((z) => document.querySelector('#input-0').value === String(z)
    && Math.abs(parseFloat(document.querySelector('#pose-z').textContent) - z) < 1e-9, z, { timeout: TIMEOUT });
  await commitZ(230);
  await commitZ(250);
  await page.goBack();
  await shows(230);
  await page.goBack();
  await shows(200);
  assert.equal(await page.evaluate(() => location.hash), '', 'the home pose has an empty link');
  await page.goForward();
  await shows(230);
  assert.equal(await page.evaluate(() => window.__samePage), true, 'Back left the page');
  assert.deepEqual(log.errors, []);
  await page.close();
});

/** Every control's value (text, or checked) on a page, by id. */
const controlValues = (page) => page.evaluate(() => Object.fromEntries([...document.querySelectorAll('input[id], select[id]')]
  .map((el) => [el.id, el.type === 'checkbox' ? el.checked : el.value])));

test('the link is short and round-trips every control', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await page.evaluate(() => location.hash), '', 'the home pose has an empty link');
  await page.selectOption('#mode', 'x,y,z');
  await page.waitForFunction(() => document.querySelector('#input-label-0')?.textContent.startsWith('x'), null, { timeout: TIMEOUT });
  // Angles in arc-seconds: every angle below is typed in them.
  await page.selectOption('#unit-angle', '″');
  await page.fill('#input-0', '12');
  await page.fill('#input-2', '190');
  await page.uncheck('#tol-same');
  await page.fill('#tol-q-1', '2');
  await page.fill('#tol-x-0', '0.02');
  await page.fill('#rate-2', '5');
  await page.click('#geometry-box summary');
  await page.fill('#geo-a', '190');
  await page.fill('#lim-stroke-1', '420');
  await page.check('#map-log');
  await page.check('#map-robust');
  await page.uncheck('#map-extreme');
  await page.selectOption('#map-field', 'directMax1');
  await page.fill('#map-u-count', '41');
  await page.selectOption('#traj-kind', 'line');
  await page.selectOption('#traj-quantity', 'pose');
  await page.selectOption('#traj-timing', 'uniform');
  await page.fill('#traj-end-1', '30');
  await page.fill('#traj-samples', '51');
  await page.$eval('#view-yaw', (el) => { el.value = '-20'; el.dispatchEvent(new Event('input', { bubbles: true })); el.dispatchEvent(new Event('change', { bubbles: true })); });
  await page.fill('#spec-z', '10');
  await page.uncheck('#spec-exact');
  await page.fill('#budget-tol-0', '10');
  await page.check('#copy-labels');
  // The analysis of the typed pose is shown (x = 12 mm, z = 190 mm).
  await page.waitForFunction(() => parseFloat(document.querySelector('#pose-x').textContent) === 12
    && parseFloat(document.querySelector('#pose-z').textContent) === 190, null, { timeout: TIMEOUT });
  await page.waitForFunction(() => location.hash.includes('copy-labels=1'), null, { timeout: TIMEOUT });
  const hash = await page.evaluate(() => location.hash);
  for (const part of ['mode=x,y,z', 'map-log=1', 'map-robust=1', 'traj-kind=line', 'view-yaw=-20', 'tol-q-1=2', `unit-angle=${encodeURIComponent('″')}`]) assert.ok(hash.includes(part), `${part} is not in ${hash}`);
  assert.ok(hash.length < 400, `the link is ${hash.length} characters: ${hash}`);
  assert.ok(!/[{}"]|%7B|%22/.test(hash), `the link holds JSON: ${hash}`);
  await page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  await page.waitForSelector('#budget[data-state="drawn"]', { timeout: TIMEOUT });
  const want = await controlValues(page);
  const again = await open(base + hash);
  await again.page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  await again.page.waitForSelector('#budget[data-state="drawn"]', { timeout: TIMEOUT });
  await again.page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
  const got = await controlValues(again.page);
  for (const id of Object.keys(want)) assert.deepEqual([id, got[id]], [id, want[id]]);
  assert.equal(await again.page.evaluate(() => location.hash), hash, 'the link the page writes back differs');
  assert.equal(await again.page.isVisible('#notice'), false, await again.page.textContent('#notice-text'));
  assert.deepEqual(log.errors, []);
  assert.deepEqual(again.log.errors, []);
  await again.page.close();
  await page.close();
});

test('embed mode shows only the calculator', async () => {
  for (const suffix of ['?embed', '#embed']) {
    const { page, log } = await open(base + suffix);
    assert.equal(await page.isVisible('#calculator'), true);
    assert.equal(await page.isVisible('header.site'), false, `${suffix}: header shown`);
    assert.equal(await page.isVisible('#maps'), false, `${suffix}: maps shown`);
    assert.equal(await page.isVisible('#trajectory'), false, `${suffix}: trajectory shown`);
    assert.ok(Math.abs((await num(page, '#q-1')) - 200) < 1e-6);
    assert.deepEqual(log.errors, []);
    await page.close();
  }
});

test('hostile hashes inject nothing and say so', async () => {
  const markup = '<img src=x onerror="window.__psp3_xss=1;alert(1)">';
  const payload = { task: { analysis: { mode: [markup, 'alpha', 'beta'], inputs: [0.2, 0, 0] } } };
  const cases = [
    { hash: '#<img src=x onerror=alert(1)>', expect: /link/i },
    { hash: `#state=${encodeURIComponent(JSON.stringify(payload))}`, expect: /invalid/i },
    { hash: `#state=${encodeURIComponent('{"task": <b>bold</b>}')}&map=%E0%A4%A`, expect: /link/i },
    { hash: `#map=${encodeURIComponent(JSON.stringify({ field: markup, u: { min: markup, count: 1e9 } }))}`, expect: null },
    // Not a number in a number field: said so, and the home value stays.
    { hash: '#input-0=abc', expect: /“input-0” is not a number/ },
  ];
  for (const { hash, expect } of cases) {
    const { page, log } = await open(base + hash);
    await page.waitForTimeout(300); // let any onerror handler run
    assert.deepEqual(await injected(page), { img: 0, inlineScripts: 0, iframes: 0, xss: false }, hash);
    assert.deepEqual(log.dialogs, [], `${hash}: a dialog opened`);
    if (expect) {
      assert.equal(await page.isVisible('#notice'), true, `${hash}: no message shown`);
      assert.match(await page.textContent('#notice-text'), expect);
    }
    // The calculator still starts at the home pose.
    assert.ok(Math.abs((await num(page, '#q-1')) - 200) < 1e-6, hash);
    assert.deepEqual(log.errors, [], `${hash}: console errors`);
    await page.close();
  }
  // The payload's markup is shown as text, never parsed.
  const { page } = await open(base + cases[1].hash);
  assert.ok((await page.textContent('#notice-text')).includes('<img'), 'markup shown as text');
  await page.close();
});

/** Type `text` into field `sel` as a user would (an input event). */
async function type(page, sel, text) {
  await page.fill(sel, String(text));
  await page.$eval(sel, (el) => el.dispatchEvent(new Event('input', { bubbles: true })));
}

/** The viewport point at the centre of design (iu, iv) of the drawn chart, by the core's cell rectangle. */
function designPoint(page, iu, iv) {
  return page.$eval('#design-canvas', async (c, [iu, iv]) => {
    const wasm = await import('./pkg/psp3.js');
    const [left, top, width, height] = wasm.heatmap_cell_rect(JSON.parse(c.dataset.frame), iu, iv);
    const r = c.getBoundingClientRect();
    return { x: r.x + ((left + width / 2) * r.width) / c.width, y: r.y + ((top + height / 2) * r.height) / c.height };
  }, [iu, iv]);
}

test('design chart: the pool draws it, the hover reads the core\'s row, a click loads the design, cancel stops the pool', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  // Every design swept on the map's grid, made small: 9 × 9 cells.
  await type(page, '#map-u-count', 9);
  await type(page, '#map-v-count', 9);
  await type(page, '#design-u-count', 3);
  await type(page, '#design-v-count', 3);
  await page.$eval('#design', (e) => e.scrollIntoView());
  await page.click('#design-run');
  await page.waitForSelector('#design[data-state="drawn"]', { timeout: TIMEOUT });
  assert.ok(Number(await page.$eval('#design', (e) => e.dataset.workers)) >= 1, 'no worker ran the chart');
  assert.ok((await colours(page, '#design-canvas')) > 20, 'the chart is blank');

  // The hover over design (1, 2) reads the value the core's row has: the
  // request run again through the page's own module (run_json).
  const at = await designPoint(page, 1, 2);
  await page.mouse.move(at.x, at.y);
  await page.waitForSelector('#design-hover-text', { timeout: TIMEOUT });
  const hover = await page.$eval('#design-hover-text', (e) => ({ ...e.dataset, text: e.textContent }));
  assert.equal(hover.index, String(2 * 3 + 1));
  const core = await page.$eval('#design', async (e) => {
    const wasm = await import('./pkg/psp3.js');
    const d = JSON.parse(wasm.run_json(e.dataset.request)).design;
    const facts = wasm.run({ task: { describe: {} } }).describe.design;
    return { row: d.designs[7], index: facts.indices[0].name, a: facts.parameters[0], h: facts.parameters[1] };
  });
  const frame = JSON.parse(await page.$eval('#design-canvas', (c) => c.dataset.frame));
  assert.equal(frame.field, core.index, 'the chart shows describe\'s first index');
  assert.equal(Number(hover.value), core.row[core.index] * frame.valueFactor, `hover ${hover.text}`);
  assert.match(hover.text, /a = [\d.]+ mm, h = [\d.]+ mm: /);

  // A click loads the design (a and h of cell (2, 2): the ranges' upper ends) and re-analyses.
  const before = { a: await page.inputValue('#geo-a'), h: await page.inputValue('#geo-h'), q: await page.textContent('#q-1') };
  const corner = await designPoint(page, 2, 2);
  await page.mouse.click(corner.x, corner.y);
  await page.waitForFunction((q) => document.querySelector('#q-1').textContent !== q, before.q, { timeout: TIMEOUT });
  const after = { a: Number(await page.inputValue('#geo-a')), h: Number(await page.inputValue('#geo-h')) };
  assert.notEqual(String(after.a), before.a);
  assert.notEqual(String(after.h), before.h);
  assert.ok(Math.abs(after.a - core.a.defaultRange[1] * 1e3) < 1e-9, `a = ${after.a} mm`);
  assert.ok(Math.abs(after.h - core.h.defaultRange[1] * 1e3) < 1e-9, `h = ${after.h} mm`);
  assert.equal(await page.$eval('#results', (e) => e.dataset.state), 'ready');
  await page.$eval('#design', (e) => e.scrollIntoView());
  await page.screenshot({ path: path.join(ARTIFACTS, 'design-chart.png'), clip: await page.$eval('#design', (e) => { const r = e.getBoundingClientRect(); return { x: r.x, y: r.y, width: r.width, height: r.height }; }) });
  if (process.env.PSP3_UPDATE_SCREENSHOT === '1') await fsp.copyFile(path.join(ARTIFACTS, 'design-chart.png'), path.join(ROOT, 'docs', 'screenshots', 'design-chart.png'));

  // Cancel stops the pool: a slow chart (25 × 25 designs of 61 × 61 cells).
  await type(page, '#map-u-count', 61);
  await type(page, '#map-v-count', 61);
  await type(page, '#design-u-count', 25);
  await type(page, '#design-v-count', 25);
  await page.click('#design-run');
  await page.waitForFunction(() => Number(document.querySelector('#design').dataset.progress) > 0, null, { timeout: TIMEOUT });
  assert.ok(Number(await page.$eval('#design', (e) => e.dataset.progress)) < 1, 'the slow chart finished before it could be cancelled');
  await page.click('#design-cancel');
  const stopped = await page.$eval('#design', (e) => ({ workers: e.dataset.workers, progress: e.dataset.progress, state: e.dataset.state }));
  assert.equal(stopped.workers, '0', 'workers left running');
  assert.equal(stopped.state, 'drawn', 'the last chart stays');
  assert.equal(await page.textContent('#design-status'), 'cancelled');
  await page.waitForTimeout(1500);
  assert.equal(await page.$eval('#design', (e) => e.dataset.progress), stopped.progress, 'progress after cancel');
  // And a new chart computes.
  await type(page, '#design-u-count', 2);
  await type(page, '#design-v-count', 2);
  await page.click('#design-run');
  await page.waitForFunction(() => /^4 designs/.test(document.querySelector('#design-status').textContent), null, { timeout: TIMEOUT });
  assert.equal(await page.$eval('#design', (e) => e.dataset.state), 'drawn');
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('design chart over a leg angle: a click analyses the robot the core charted, its branch angles kept', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  // A leg angle typed while "branch angles equal the leg angles" is
  // checked: the (disabled) branch field keeps its old value.
  await page.click('#geometry-box summary');
  assert.equal(await page.isChecked('#geo-branch-same'), true);
  await type(page, '#geo-leg-1', Number(await page.inputValue('#geo-leg-1')) + 5);
  await type(page, '#map-u-count', 9);
  await type(page, '#map-v-count', 9);
  await page.selectOption('#design-u-param', 'legAngles[0]');
  await page.selectOption('#design-v-param', 'h');
  await type(page, '#design-u-count', 3);
  await type(page, '#design-v-count', 3);
  await page.$eval('#design', (e) => e.scrollIntoView());
  await page.click('#design-run');
  await page.waitForSelector('#design[data-state="drawn"]', { timeout: TIMEOUT });
  // The core's design of cell (2, 1): its row, and the chart's base robot.
  const core = await page.$eval('#design', async (e) => {
    const wasm = await import('./pkg/psp3.js');
    const req = JSON.parse(e.dataset.request);
    return { row: JSON.parse(wasm.run_json(e.dataset.request)).design.designs[1 * 3 + 2], geometry: req.geometry };
  });
  assert.equal(core.row.error, null, 'the design is not a robot');
  assert.ok(Math.abs(core.row.u - core.geometry.legAngles[0]) > 1e-3, 'the design has the base\'s leg angle');
  assert.equal(core.geometry.branchAngles, undefined, 'the chart\'s base has branch angles of its own');
  const want = {
    legAngles: [core.row.u, core.geometry.legAngles[1], core.geometry.legAngles[2]],
    branchAngles: core.geometry.legAngles,
    h: core.row.v,
  };
  // The form changed after the chart was computed (another leg angle, a
  // shorter stroke, a tilt cone): the click still loads the charted robot.
  const charted = JSON.parse(await page.$eval('#design', (e) => e.dataset.request));
  await type(page, '#geo-leg-2', Number(await page.inputValue('#geo-leg-2')) - 4);
  await type(page, '#lim-stroke-1', Number(await page.inputValue('#lim-stroke-1')) - 30);
  await type(page, '#lim-tilt', 40);
  await page.$eval('#design', (e) => e.scrollIntoView());
  const at = await designPoint(page, 2, 1);
  await page.mouse.click(at.x, at.y);
  await page.waitForFunction(() => /^loaded: /.test(document.querySelector('#design-loaded').textContent), null, { timeout: TIMEOUT });
  assert.equal(await page.$eval('#results', (e) => e.dataset.state), 'ready');
  const robot = await page.evaluate(async () => (await import('./state.js')).state.analysis.robot);
  const near = (got, wanted, what) => assert.ok(Math.abs(got - wanted) < 1e-9, `${what}: analysed ${got}, charted ${wanted}`);
  near(robot.stroke[1], charted.limits.stroke[1], 'stroke[1]');
  assert.equal(robot.maxTilt, charted.limits.maxTilt ?? null, 'the chart had no tilt cone');
  for (let i = 0; i < 3; i++) {
    near(robot.legAngles[i], want.legAngles[i], `legAngles[${i}]`);
    near(robot.branchAngles[i], want.branchAngles[i], `branchAngles[${i}]`);
  }
  near(robot.h, want.h, 'h');
  assert.equal(await page.isChecked('#geo-branch-same'), false, 'the branch angles are not fields of their own');
  assert.equal(await page.isEnabled('#geo-branch-0'), true);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a "need a number" complaint goes once the field has its number again', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const old = await page.inputValue('#map-u-min');
  await type(page, '#map-u-min', '');
  await page.waitForFunction(() => /need a number/.test(document.querySelector('#map-status').textContent), null, { timeout: TIMEOUT });
  // The old value back: the map's request is the one drawn, so no sweep runs.
  await type(page, '#map-u-min', old);
  await page.waitForFunction(() => !document.querySelector('#map-u-min').classList.contains('invalid'), null, { timeout: TIMEOUT });
  const status = await page.textContent('#map-status');
  assert.ok(!/need a number/.test(status), `the map's status still says “${status}”`);
  assert.equal(await page.$eval('#maps', (e) => e.dataset.state), 'drawn');
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a spec field made invalid while a Monte-Carlo runs: the running check is cancelled, its answer never shown', async () => {
  const { page, log } = await open(base);
  const most = (await facts(page)).specification.limits.maxSamples;
  await type(page, '#spec-mc-samples', most);
  await type(page, '#spec-z', 10);
  // How long the check takes here: the same check (another seed) is timed by it.
  await page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  const ms = Number(/checked in (\d+) ms/.exec(await page.textContent('#spec-status'))?.[1]);
  assert.ok(ms > 300, `the check took ${ms} ms: too fast to be overtaken`);
  await type(page, '#spec-mc-seed', 7);
  await page.waitForSelector('#spec[data-state="running"]', { timeout: TIMEOUT });
  // A weight the core refuses (weights are > 0): the new request fails at once.
  await type(page, '#spec-w-0', -2);
  await page.waitForSelector('#spec[data-state="error"]', { timeout: TIMEOUT });
  const complaint = await page.textContent('#spec-status');
  assert.match(complaint, /weights\[0\]|w₁|weight/i);
  await page.waitForTimeout(1.5 * ms + 1000);
  assert.equal(await page.textContent('#spec-status'), complaint, 'the check\'s answer replaced the field problem');
  assert.equal(await page.$eval('#spec', (e) => e.dataset.state), 'error');
  assert.equal(await page.evaluate(async () => (await import('./core.js')).specifier.busy), false, 'the check still runs');
  assert.deepEqual(log.errors, []);
  await page.close();
});

/** The map's drawn sweep (CSV, every cell in SI at full precision) and its extremes, after the map is drawn. */
async function drawnMap(page) {
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  return { csv: (await downloaded(page, '#map-csv')).toString('utf8'), extremes: await page.textContent('#map-extremes'), workers: await page.$eval('#maps', (e) => e.dataset.timing && JSON.parse(e.dataset.timing).workers) };
}

test('the map\'s sweep shared among 2 workers is the 1-worker map; cancel terminates every worker of it', async () => {
  const maps = [];
  for (const workers of [1, 2]) {
    const { page, log } = await open(`${base}?workers=${workers}`);
    // 61 × 61 cells with a spec: the assembly refines and checks too.
    await page.fill('#spec-alpha', '0.01');
    await page.$eval('#spec-alpha', (el) => el.dispatchEvent(new Event('input', { bubbles: true })));
    await page.waitForFunction(() => document.querySelector('#maps').dataset.request?.includes('poseSpec'), null, { timeout: TIMEOUT });
    maps.push(await drawnMap(page));
    assert.equal(maps.at(-1).workers, workers, `the map ran on ${maps.at(-1).workers} workers`);
    if (workers === 2) {
      assert.equal(await page.$eval('#maps', (e) => e.dataset.workers), '2');
      // Cancel: the largest grid, caught running, stops both workers.
      await page.fill('#map-u-count', '1000');
      await page.fill('#map-v-count', '1000');
      await page.click('#map-run');
      await page.waitForSelector('#maps[data-state="running"]', { timeout: TIMEOUT });
      await page.click('#map-cancel');
      await page.waitForFunction(() => document.querySelector('#maps').dataset.workers === '0', null, { timeout: TIMEOUT });
      assert.equal(await page.textContent('#map-status'), 'cancelled');
      // The next sweep starts fresh workers, and is the same map again.
      await page.fill('#map-u-count', '61');
      await page.fill('#map-v-count', '61');
      await page.click('#map-run');
      await page.waitForFunction(() => document.querySelector('#maps').dataset.workers === '2' && document.querySelector('#maps').dataset.state === 'drawn', null, { timeout: TIMEOUT });
      assert.equal((await drawnMap(page)).csv, maps[0].csv, 'the map after a cancel differs');
    }
    assert.deepEqual(log.errors, []);
    await page.close();
  }
  assert.ok(maps[0].csv.split('\n').length > 61 * 61, 'the CSV has every cell');
  assert.equal(maps[1].csv, maps[0].csv, 'the 2-worker map differs from the 1-worker map');
  assert.equal(maps[1].extremes, maps[0].extremes, 'the extremes differ');
  assert.match(maps[0].extremes, /guaranteed tolerance/);
});

test('while an arrow key is held on a field the map follows coarse, then full when released, and never an older value', async () => {
  const { page, log } = await open(base);
  const coarse = await page.evaluate(async () => {
    const wasm = await import('./pkg/psp3.js');
    return wasm.run({ task: { describe: {} } }).describe.defaults.coarseCount;
  });
  await type(page, '#map-u-count', 121);
  await type(page, '#map-v-count', 121);
  await page.waitForFunction(() => document.querySelector('#maps').dataset.request?.includes('"count":121'), null, { timeout: TIMEOUT });
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  // Every map drawn from now on: coarse or not, its grid and tolerance.
  await page.evaluate(() => {
    const maps = document.querySelector('#maps');
    window.__drawn = [];
    new MutationObserver(() => {
      const t = JSON.parse(maps.dataset.request).task.sweep;
      const verdict = document.getElementById('map-checks-verdict').textContent;
      window.__drawn.push({ coarse: maps.dataset.coarse, count: t.u.count, tol: t.actuatorTolerance[0], verdict });
    }).observe(maps, { attributes: true, attributeFilter: ['data-drawn'] });
  });
  await page.focus('#tol-q-0');
  for (let k = 0; k < 12; k++) {
    await page.keyboard.down('ArrowUp');
    await page.waitForTimeout(25);
  }
  await page.keyboard.up('ArrowUp');
  await page.waitForFunction(() => window.__drawn.at(-1)?.coarse === 'false', null, { timeout: TIMEOUT });
  await page.waitForTimeout(600);
  const drawn = await page.evaluate(() => window.__drawn);
  const last = drawn.at(-1);
  assert.ok(drawn.some((d) => d.coarse === 'true' && d.count === coarse), `no coarse map: ${JSON.stringify(drawn)}`);
  // After the first coarse map, one full map: the settled value's.
  const fromCoarse = drawn.slice(drawn.findIndex((d) => d.coarse === 'true'));
  assert.equal(fromCoarse.filter((d) => d.coarse === 'false').length, 1, `full maps: ${JSON.stringify(drawn)}`);
  assert.deepEqual([last.coarse, last.count], ['false', 121], 'the full map comes last');
  // The field's last value (mm) is the last map's; no map is of an older value than the one before it.
  assert.ok(Math.abs(last.tol * 1e3 - Number(await page.inputValue('#tol-q-0'))) < 1e-9, `${last.tol} m`);
  for (let k = 1; k < drawn.length; k++) assert.ok(drawn[k].tol >= drawn[k - 1].tol, `a stale map after a newer one: ${JSON.stringify(drawn)}`);
  // The exact checks wait for the full map while a coarse one is shown, then come for the settled value.
  for (const d of drawn.filter((x) => x.coarse === 'true')) assert.equal(d.verdict, 'once the full map is drawn', JSON.stringify(d));
  await page.waitForSelector('#map-checks[data-state="done"]', { state: 'attached', timeout: TIMEOUT });
  assert.match(await page.textContent('#map-checks-verdict'), /checks (not )?reliable/);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('a link keeps a chosen fixed input of the map and a branch the core names', async () => {
  // XYZ with the FUM's h = 0 has a principal and a mirror branch; z is the map's default fixed input.
  const hash = '#mode=x,y,z&input-0=12&input-2=190&branch=mirror&map-fixed=0';
  const { page, log } = await open(base + hash);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  assert.equal(await page.isVisible('#notice'), false, await page.textContent('#notice-text'));
  assert.equal(await page.inputValue('#branch'), 'mirror');
  assert.equal(await page.inputValue('#map-fixed'), '0');
  assert.equal(await page.getAttribute('#results', 'data-state'), 'ready');
  assert.match(JSON.parse(await page.getAttribute('#maps', 'data-request')).task.sweep.branch, /^mirror$/);
  // The link the page writes back holds both.
  await page.fill('#map-u-count', '31');
  await page.waitForFunction(() => location.hash.includes('map-u-count=31'), null, { timeout: TIMEOUT });
  const written = await page.evaluate(() => location.hash);
  for (const part of ['branch=mirror', 'map-fixed=0']) assert.ok(written.includes(part), `${part} is not in ${written}`);
  // A branch the core does not name is refused, saying so.
  const bad = await open(`${base}#branch=sideways`);
  assert.match(await bad.page.textContent('#notice-text'), /branch/);
  assert.deepEqual(log.errors, []);
  await bad.page.close();
  await page.close();
});

test('while the form cannot be analysed, the map, spec, budget and trajectory of the last good form are dimmed', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  const stale = () => page.evaluate(() => ['results', 'maps', 'spec', 'budget', 'trajectory'].map((id) => document.getElementById(id).classList.contains('stale')));
  assert.deepEqual(await stale(), [false, false, false, false, false]);
  const before = await page.inputValue('#input-0');
  await page.fill('#input-0', '');
  await page.waitForSelector('#results[data-state="error"]', { timeout: TIMEOUT });
  assert.deepEqual(await stale(), [true, true, true, true, true]);
  assert.equal(await page.$eval('#maps .map-body', (el) => getComputedStyle(el).opacity), '0.5');
  await page.fill('#input-0', before);
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  assert.deepEqual(await stale(), [false, false, false, false, false]);
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('the exact check says whether a given box fails to first order already, or only exactly', async () => {
  const { page, log } = await open(base);
  await page.waitForSelector('#results[data-state="ready"]', { timeout: TIMEOUT });
  // XYZ at (30, 0, 200) mm, ±1 mm in x: the guaranteed box fills x to first order, and the exact worst goes past it.
  await page.selectOption('#mode', 'x,y,z');
  for (const [i, v] of [[0, '30'], [1, '0'], [2, '200']]) await page.fill(`#input-${i}`, v);
  // In the unit the spec's lengths are shown in (the profile may keep a unit chosen earlier).
  const unit = await page.textContent('#spec-label-x small');
  const mm = { 'µm': 1000, mm: 1 }[unit];
  assert.ok(mm, `spec lengths in ${unit}`);
  await page.fill('#spec-x', String(mm));
  await page.check('#spec-exact');
  await page.waitForSelector('#spec[data-state="drawn"]', { timeout: TIMEOUT });
  const { spec: part } = await linkParts(page);
  const res = await page.evaluate(async (t) => (await import('./pkg/psp3.js')).run({ task: { specification: t } }).specification, {
    mode: ['x', 'y', 'z'], inputs: [0.03, 0, 0.2], poseSpec: part.poseSpec, exact: true,
  });
  assert.ok(res.exact, JSON.stringify({ part, checked: res.checked, why: res.uncheckedReason }));
  assert.deepEqual([res.exact.holds, res.exact.linearHolds], [false, true]);
  const by = String(Number((100 * res.exact.excess).toPrecision(3)));
  const divisor = String(Number((1 + res.exact.excess).toPrecision(4)));
  assert.equal(await page.textContent('#spec-holds'), `The spec fails exactly: the exact worst error goes ${by} % past a half-width, where first order keeps within it; the box divided by ${divisor} keeps the spec to second order.`);
  // 5 mm actuators against 1 mm in x: first order fails already.
  assert.equal(await page.textContent('#spec-accuracy-unit'), unit);
  await page.fill('#spec-accuracy', String(5 * mm));
  await page.waitForFunction(() => /first order already/.test(document.querySelector('#spec-holds')?.textContent ?? ''), null, { timeout: TIMEOUT });
  assert.equal(await page.getAttribute('#spec-holds', 'class'), 'bad');
  // The map's pass/fail on s* with weights: the sufficient test s* ≥ accuracy / min w, said in its title.
  // One weight typed: the others are the core's default, not a complaint.
  await page.fill('#spec-w-0', '0.5');
  await page.selectOption('#map-field', 'guaranteed');
  await page.click('#map-run');
  const w = (await facts(page)).specification.defaults.weight;
  await page.waitForFunction((w) => JSON.stringify(JSON.parse(document.querySelector('#maps').dataset.request ?? '{}').task?.sweep?.weights) === JSON.stringify([0.5, w, w]), w, { timeout: TIMEOUT });
  await page.waitForFunction(() => /accuracy \/ min w, weights 0\.5, /.test(document.querySelector('#map-passfail').closest('label').title), null, { timeout: TIMEOUT });
  // An actuator field keeps the control's own title.
  await page.selectOption('#map-field', 'inverseMax0');
  await page.waitForFunction(() => /^Green where the field reaches/.test(document.querySelector('#map-passfail').closest('label').title), null, { timeout: TIMEOUT });
  assert.deepEqual(log.errors, []);
  await page.close();
});

test('screenshot', async () => {
  const { page } = await open(base);
  await page.waitForSelector('#maps[data-state="drawn"]', { timeout: TIMEOUT });
  await page.waitForSelector('#trajectory[data-state="drawn"]', { timeout: TIMEOUT });
  await fsp.mkdir(ARTIFACTS, { recursive: true });
  const file = path.join(ARTIFACTS, 'page.png');
  // Sections out of view skip rendering on screen (content-visibility);
  // as printed, the whole page is drawn.
  await page.emulateMedia({ media: 'print' });
  await page.screenshot({ path: file, fullPage: true });
  await page.emulateMedia({ media: 'screen' });
  // The first screen (inputs and results), small enough for the README.
  const top = path.join(ARTIFACTS, 'page-top.png');
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: top });
  console.log(`# screenshots: ${path.relative(ROOT, file)} (whole page), ${path.relative(ROOT, top)} (first screen)`);
  if (process.env.PSP3_UPDATE_SCREENSHOT === '1') {
    await fsp.copyFile(top, path.join(ROOT, 'docs', 'screenshot.png'));
    console.log('# copied the first screen to docs/screenshot.png');
  }
  await page.close();
});
