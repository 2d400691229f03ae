// The README's design chart (docs/screenshots/design-chart.png), taken
// from the page in headless Chromium: "which base radius a and tool
// length h give the largest workspace?" — the reachable fraction of the
// Zαβ region at z = 200 mm over a 21 × 21 grid of designs, a from 120 to
// 260 mm, h from 0 to 100 mm, every design swept on 101 × 101 cells.
// Needs www/pkg (scripts/build-wasm.sh) and tests/page's node_modules
// (npm ci there). Usage: node scripts/screenshot-design.mjs [out.png]
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serveWww } from './serve-www.mjs';
import { chromium } from '../tests/page/node_modules/playwright-core/index.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] ?? join(here, '..', 'docs', 'screenshots', 'design-chart.png');
const { url, close } = await serveWww();
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu'] });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  await page.goto(url);
  await page.waitForSelector('#results[data-state="ready"]');
  await page.waitForSelector('#maps[data-state="drawn"]');
  const set = async (sel, value) => {
    await page.fill(sel, String(value));
    await page.$eval(sel, (el) => el.dispatchEvent(new Event('input', { bubbles: true })));
  };
  // The map's grid, which every design is swept on.
  await set('#map-u-count', 101);
  await set('#map-v-count', 101);
  await page.selectOption('#design-u-param', 'a');
  await page.selectOption('#design-v-param', 'h');
  await set('#design-u-min', 120);
  await set('#design-u-max', 260);
  await set('#design-u-count', 21);
  await set('#design-v-min', 0);
  await set('#design-v-max', 100);
  await set('#design-v-count', 21);
  await page.$eval('#design', (e) => e.scrollIntoView());
  await page.click('#design-run');
  await page.waitForSelector('#design[data-state="drawn"]', { timeout: 120000 });
  // Hover the best design of the top row so the readout shows a value.
  const box = await page.$eval('#design-canvas', (c) => {
    const r = c.getBoundingClientRect();
    return { x: r.x + r.width * 0.2, y: r.y + r.height * 0.5 };
  });
  await page.mouse.move(box.x, box.y);
  await page.waitForSelector('#design-hover-text');
  const clip = await page.$eval('#design', (e) => {
    const r = e.getBoundingClientRect();
    return { x: r.x, y: r.y, width: r.width, height: r.height };
  });
  await page.screenshot({ path: out, clip });
  console.log(`${out}: ${await page.textContent('#design-status')}; hover: ${await page.textContent('#design-hover-text')}`);
} finally {
  await browser.close();
  close();
}
