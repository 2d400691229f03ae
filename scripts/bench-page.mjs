// Page timings in headless Chromium (issue "Speed"): first load to first
// results and to the first map, and input change → recomputed and redrawn
// 201×201 map, for the Zαβ and XYZ modes. Needs www/pkg
// (scripts/build-wasm.sh) and Debian's chromium. Usage:
//   node scripts/bench-page.mjs        (serves www/ itself on a free port)
import http from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { sweepCases, cells } from './bench-cases.mjs';
import { chromium } from '../tests/page/node_modules/playwright-core/index.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', 'www');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm', '.png': 'image/png' };
const server = http.createServer(async (req, res) => {
  const url = new URL(req.url, 'http://x').pathname;
  const path = url === '/' ? 'index.html' : url.slice(1);
  try {
    const body = await readFile(join(root, path));
    res.writeHead(200, { 'content-type': types[extname(path)] ?? 'application/octet-stream' });
    res.end(body);
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const url = `http://127.0.0.1:${server.address().port}/`;
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
const t0 = Date.now();
await page.goto(url);
await page.waitForSelector('#results[data-state="ready"]');
const firstResults = Date.now() - t0;
await page.waitForSelector('#maps[data-state="drawn"]');
const firstMap = Date.now() - t0;
console.log(`first load: results after ${firstResults} ms, first map after ${firstMap} ms`);

/** Set an input's value as a user would, and time until the map is drawn again. */
async function timeChange(id, value) {
  return page.evaluate(
    ([id, value]) =>
      new Promise((resolve) => {
        const maps = document.getElementById('maps');
        const el = document.getElementById(id);
        let t = 0;
        let running = 0;
        const obs = new MutationObserver(() => {
          if (maps.dataset.state === 'running' && !running) running = performance.now();
          if (maps.dataset.state === 'drawn' && t) {
            obs.disconnect();
            const end = performance.now();
            resolve({ total: end - t, toStart: running - t, sweep: end - running });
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

async function grid(n) {
  for (const a of ['u', 'v']) {
    await page.fill(`#map-${a}-count`, String(n));
  }
  await page.waitForFunction(() => document.getElementById('maps').dataset.state === 'drawn');
  await page.waitForTimeout(300);
}

for (const [mode, values] of [
  ['Zαβ', ['1.5', '2', '1.2', '0.8', '1']],
  ['XYZ', ['1.5', '2', '1.2', '0.8', '1']],
]) {
  if (mode === 'XYZ') {
    await page.selectOption('#mode', { label: 'XYZ' });
    await page.waitForTimeout(500);
    await page.fill('#input-0', '10');
    await page.fill('#input-1', '10');
    await page.fill('#map-u-min', '-60');
    await page.fill('#map-u-max', '60');
    await page.fill('#map-v-min', '-60');
    await page.fill('#map-v-max', '60');
  }
  await grid(201);
  // The user watches the map while changing an input.
  await page.evaluate(() => document.getElementById('map-canvas').scrollIntoView({ block: 'center' }));
  const times = [];
  for (const v of values) times.push(await timeChange('tol-q-0', v));
  times.sort((a, b) => a.total - b.total);
  const m = times[2];
  console.log(
    `${mode}: actuator tolerance changed → 201×201 map recomputed and redrawn: median ${m.total.toFixed(0)} ms ` +
      `(input → sweep start ${m.toStart.toFixed(0)} ms, sweep + transfer + draw ${m.sweep.toFixed(0)} ms), ` +
      `best ${times[0].total.toFixed(0)} ms; all: ${times.map((t) => t.total.toFixed(0)).join(', ')}`,
  );
}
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
server.close();
