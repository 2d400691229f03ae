// Page timings in headless Chromium (issue "Speed"): first load to first
// results and to the first map, input change (a tolerance, right after
// load and in the steady state: the worker
// keeps the cells' kinematics; the fixed input z on 1 worker: it keeps
// nothing) → recomputed and redrawn
// 201×201 map for the Zαβ and XYZ modes on 1 and 2 workers (where the time
// goes, by the page's marks), and maps drawn per second while an arrow
// key is held on a field (the coarse map). Needs www/pkg
// (scripts/build-wasm.sh) and Debian's chromium. Usage:
//   node scripts/bench-page.mjs        (serves www/ itself on a free port)
import { sweepCases, cells } from './bench-cases.mjs';
import { serveWww } from './serve-www.mjs';
import { chromium } from '../tests/page/node_modules/playwright-core/index.mjs';

const { url, close } = await serveWww();
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const f0 = (x) => x.toFixed(0);
const f1 = (x) => x.toFixed(1);

/** A new page at `query` (`?workers=k`: the pool's size, held to the core's cap). */
async function open(query) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const t0 = Date.now();
  await page.goto(`${url}${query}`);
  await page.waitForSelector('#results[data-state="ready"]');
  const firstResults = Date.now() - t0;
  await page.waitForSelector('#maps[data-state="drawn"]');
  return { page, firstResults, firstMap: Date.now() - t0 };
}

/** Set an input's value as a user would, and time until the map is drawn again (the page's marks). */
async function timeChange(page, id, value) {
  return page.evaluate(
    ([id, value]) =>
      new Promise((resolve) => {
        const maps = document.getElementById('maps');
        const el = document.getElementById(id);
        let t = 0;
        const obs = new MutationObserver(() => {
          if (maps.dataset.state === 'drawn' && t) {
            obs.disconnect();
            const end = performance.now();
            const timing = JSON.parse(maps.dataset.timing);
            resolve({ total: end - t, start: t, timing });
          }
        });
        obs.observe(maps, { attributes: true, attributeFilter: ['data-state'] });
        t = performance.now();
        el.value = value;
        el.dispatchEvent(new Event('input', { bubbles: true }));
      }),
    [id, value],
  );
}

async function grid(page, n) {
  for (const a of ['u', 'v']) {
    await page.fill(`#map-${a}-count`, String(n));
  }
  await page.waitForFunction(() => document.getElementById('maps').dataset.state === 'drawn');
  await page.waitForTimeout(300);
}

/** The mode's region (XYZ: h = 0 over ±60 mm at x = y = 10 mm). */
async function setMode(page, mode) {
  if (mode !== 'XYZ') return;
  await page.selectOption('#mode', { label: 'XYZ' });
  await page.waitForTimeout(500);
  await page.fill('#input-0', '10');
  await page.fill('#input-1', '10');
  await page.fill('#map-u-min', '-60');
  await page.fill('#map-u-max', '60');
  await page.fill('#map-v-min', '-60');
  await page.fill('#map-v-max', '60');
}

/**
 * Input change → 201×201 map recomputed and redrawn, on `workers`
 * workers: the median of 9 changes (`report`); for a tolerance, the 9
 * right after load and 9 more in the steady state. Returns the last
 * median.
 */
async function changeTimes(workers, mode, what = 'tolerance') {
  const { page, firstResults, firstMap } = await open(`?workers=${workers}`);
  if (mode === 'Zαβ' && workers === 1 && what === 'tolerance') console.log(`first load: results after ${firstResults} ms, first map after ${firstMap} ms`);
  await setMode(page, mode);
  await grid(page, 201);
  // The user watches the map while changing an input.
  await page.evaluate(() => document.getElementById('map-canvas').scrollIntoView({ block: 'center' }));
  const label = `${mode}, ${workers} worker${workers > 1 ? 's' : ''}: ${what === 'tolerance' ? 'tolerance' : 'fixed input z'} changed → 201×201 map recomputed and redrawn`;
  let times = [];
  if (what === 'tolerance') {
    for (const v of ['1.5', '2', '1.2', '0.8', '1', '1.6', '2.2', '0.9', '1.1']) times.push(await timeChange(page, 'tol-q-0', v));
    report(`${label} (the first changes after load)`, times, workers);
    // The steady state: V8 compiles a module's hot functions with its
    // optimising tier in the background, for the first seconds of use
    // (10 ms of compiling per change on a thread-pool thread in a trace
    // of the changes above), so the same changes are timed again after
    // 30 more.
    for (let w = 0; w < 30; w++) await timeChange(page, 'tol-q-0', String(1.01 + w / 100));
    times = [];
    for (const v of ['1.5', '2', '1.2', '0.8', '1', '1.6', '2.2', '0.9', '1.1']) times.push(await timeChange(page, 'tol-q-0', v));
    report(`${label} (steady state, after 30 more)`, times, workers);
  } else {
    // The map's fixed input (z): every cell solved again, none kept.
    const id = mode === 'XYZ' ? 'input-2' : 'input-0';
    const z = Number(await page.inputValue(`#${id}`));
    for (const f of [1.01, 0.99, 1.02, 0.98, 1.005, 0.995, 1.015, 0.985, 1]) times.push(await timeChange(page, id, String(z * f)));
    report(label, times, workers);
  }
  await page.close();
  return median(times.map((t) => t.total));
}

/**
 * Print the median of `times` and where its time goes by the page's
 * performance.now() marks (maps.dataset.timing): input → sweep posted,
 * the core's time per part and for the assembly (on one worker: the
 * whole packed sweep), the messages (arrived − posted − slowest part −
 * assembly: structured clone, transfer, worker scheduling, the main
 * thread busy), and the draw (the sweep view, the heatmap, the extremes).
 */
function report(label, times, workers) {
  const m = (f) => median(times.map(f));
  // The page's clock of a worker's epoch start time.
  const local = (t, epoch) => epoch - t.timing.origin;
  const slowest = (t) => Math.max(0, ...t.timing.parts);
  const lastStart = (t) => Math.max(...t.timing.starts.map((s) => local(t, s) - t.timing.posted));
  const parts = workers > 1
    ? `parts ${f1(m(slowest))} ms (slowest of ${workers}; the last worker starts ${f1(m(lastStart))} ms after the post), ` +
      `assemble ${f1(m((t) => t.timing.assemble))} ms (starts ${f1(m((t) => local(t, t.timing.assembleStart) - t.timing.assemblePosted))} ms after its post)`
    : `packed sweep ${f1(m((t) => t.timing.assemble))} ms (starts ${f1(m((t) => local(t, t.timing.assembleStart) - t.timing.posted))} ms after the post)`;
  const messages = m((t) => t.timing.arrived - t.timing.posted - (workers > 1 ? slowest(t) : 0) - t.timing.assemble);
  const drawMs = m((t) => t.timing.drawn - t.timing.arrived);
  const toPost = m((t) => t.timing.posted - t.start);
  console.log(
    `${label}: median ${f0(m((t) => t.total))} ms ` +
      `(input → sweep posted ${f1(toPost)} ms; ${parts}; messages and waits ${f1(messages)} ms; draw ${f1(drawMs)} ms), ` +
      `all: ${times.map((t) => f0(t.total)).join(', ')}`,
  );
}

/**
 * Maps drawn per second while an arrow key is held on the first actuator
 * tolerance (a key event every 16 ms for 3 s, stepping the field as a held
 * key does), on the 201×201 grid: the coarse maps at once, the full one
 * after the key is released.
 */
async function dragRate(workers) {
  const { page } = await open(`?workers=${workers}`);
  await grid(page, 201);
  await page.evaluate(() => document.getElementById('map-canvas').scrollIntoView({ block: 'center' }));
  await page.fill('#tol-q-0', '1');
  await page.waitForTimeout(500);
  await page.focus('#tol-q-0');
  const before = await page.$eval('#maps', (e) => ({ drawn: Number(e.dataset.drawn), t: performance.now() }));
  let events = 0;
  const until = Date.now() + 3000;
  while (Date.now() < until) {
    await page.keyboard.down('ArrowUp');
    events += 1;
    await page.waitForTimeout(16);
  }
  const after = await page.$eval('#maps', (e) => ({ drawn: Number(e.dataset.drawn), t: performance.now(), coarse: e.dataset.coarse }));
  await page.keyboard.up('ArrowUp');
  await page.waitForFunction(() => document.getElementById('maps').dataset.coarse === 'false' && document.getElementById('maps').dataset.state === 'drawn');
  await page.close();
  const seconds = (after.t - before.t) / 1000;
  console.log(
    `drag, ${workers} worker${workers > 1 ? 's' : ''}: ${events} key steps in ${f1(seconds)} s (${f0(events / seconds)}/s): ` +
      `${after.drawn - before.drawn} maps drawn, ${f0((after.drawn - before.drawn) / seconds)} maps/s (coarse ${await coarseCount()}², on one worker); the full map after release`,
  );
}

let coarse = null;
async function coarseCount() {
  if (coarse === null) {
    const page = await browser.newPage();
    await page.goto(url);
    coarse = await page.evaluate(async () => {
      const pkg = await import('./pkg/psp3.js');
      await pkg.default();
      return pkg.run({ task: { describe: {} } }).describe.defaults.coarseCount;
    });
    await page.close();
  }
  return coarse;
}

for (const mode of ['Zαβ', 'XYZ']) {
  const one = await changeTimes(1, mode);
  const two = await changeTimes(2, mode);
  console.log(`${mode}: speed-up from 1 to 2 workers ${(one / two).toFixed(2)}×`);
  // A change that keeps nothing: every cell solved again.
  await changeTimes(1, mode, 'z');
}
for (const workers of [1, 2]) await dragRate(workers);

const page = await browser.newPage();
await page.goto(url);
// The core sweeps of scripts/bench-wasm.mjs ("packed" rows), in this
// browser's wasm engine rather than Node's.
const engine = await page.evaluate(async (cases) => {
  const pkg = await import('./pkg/psp3.js');
  await pkg.default();
  return cases.map(([name, req]) => {
    let best = Infinity;
    for (let k = 0; k < 5; k++) {
      const t = performance.now();
      pkg.run_sweep_packed(req, () => {});
      best = Math.min(best, performance.now() - t);
    }
    return [name, best];
  });
}, sweepCases);
for (const [name, ms] of engine) {
  console.log(`wasm in Chromium, ${name.padEnd(22)} packed ${ms.toFixed(1).padStart(7)} ms  ${Math.round(cells / (ms / 1000))} cells/s`);
}
await browser.close();
close();
