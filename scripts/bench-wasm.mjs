// The sweep benchmark of benches/sweep.rs ("via run_json" rows) through the
// wasm build under Node, for the wasm/native ratio on the same machine.
// Needs www/pkg (scripts/build-wasm.sh). Usage: node scripts/bench-wasm.mjs
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const pkg = await import(join(root, 'www/pkg/psp3.js'));
pkg.initSync({ module: readFileSync(join(root, 'www/pkg/psp3_bg.wasm')) });

const deg30 = (30 * Math.PI) / 180;
const sweep = (h, mode, r) =>
  JSON.stringify({
    geometry: { h },
    task: { sweep: { mode, fixedValue: 0.2, u: { min: -r, max: r, count: 201 }, v: { min: -r, max: r, count: 201 } } },
  });
const cases = [
  ['(a) Zαβ, h = 0', sweep(0, ['z', 'alpha', 'beta'], deg30)],
  ['(b) XYZ, h = 0', sweep(0, ['x', 'y', 'z'], 0.06)],
  ['(c) XYZ, h = 0.08 m', sweep(0.08, ['x', 'y', 'z'], 0.06)],
];
const cells = 201 * 201;
console.log(`wasm under Node ${process.version}: 201×201 sweeps via run_json, best of 5`);
for (const [name, req] of cases) {
  let best = Infinity;
  for (let k = 0; k < 5; k++) {
    const t = performance.now();
    pkg.run_json(req);
    best = Math.min(best, performance.now() - t);
  }
  console.log(`${name.padEnd(46)} ${best.toFixed(1).padStart(8)} ms  ${Math.round(cells / (best / 1000)).toString().padStart(12)} cells/s`);
}
