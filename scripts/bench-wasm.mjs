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
console.log(`wasm under Node ${process.version}: 201×201 sweeps, best of 5`);
const time = (f) => {
  let best = Infinity;
  for (let k = 0; k < 5; k++) {
    const t = performance.now();
    f();
    best = Math.min(best, performance.now() - t);
  }
  return best;
};
const row = (name, how, ms) =>
  console.log(`${name.padEnd(46)} ${how.padEnd(22)}${ms.toFixed(1).padStart(8)} ms  ${Math.round(cells / (ms / 1000)).toString().padStart(12)} cells/s`);
for (const [name, req] of cases) {
  row(name, 'via run_json', time(() => pkg.run_json(req)));
  // What the page's worker does (request as an object, typed arrays out).
  const obj = JSON.parse(req);
  row(name, 'packed', time(() => pkg.run_sweep_packed(obj, () => {})));
}
