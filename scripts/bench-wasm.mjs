// The sweep benchmark of benches/sweep.rs ("via run_json" rows) through the
// wasm build under Node, for the wasm/native ratio on the same machine.
// Needs www/pkg (scripts/build-wasm.sh). Usage: node scripts/bench-wasm.mjs
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { sweepCases, cells, budgetCase } from './bench-cases.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const pkg = await import(join(root, 'www/pkg/psp3.js'));
pkg.initSync({ module: readFileSync(join(root, 'www/pkg/psp3_bg.wasm')) });

const cases = sweepCases.map(([name, req]) => [name, JSON.stringify(req)]);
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
  // As the page does it: the last answer's arrays handed back and filled (`spare`).
  let last = pkg.run_sweep_packed(obj, () => {});
  row(name, 'packed, arrays reused', time(() => { last = pkg.run_sweep_packed(obj, () => {}, last); }));
  // As the page's worker answers a change of the actuator tolerance: the
  // kinematics kept from the sweep before (`keep`), arrays reused.
  const tolerance = (t) => ({ ...obj, task: { sweep: { ...obj.task.sweep, actuatorTolerance: [t, 1e-3, 1e-3] } } });
  const [one, two] = [tolerance(1e-3), tolerance(2e-3)];
  let flip = false;
  row(name, 'packed, tolerance changed', time(() => {
    flip = !flip;
    last = pkg.run_sweep_packed(flip ? one : two, () => {}, last, true);
  }));
}

// Issue 10: the specification task of benches/sweep.rs case (f) (Zαβ home,
// exact check + a 10 000-sample Monte-Carlo), as the page's spec worker runs it.
const spec = JSON.stringify({
  task: {
    specification: {
      mode: ['z', 'alpha', 'beta'], inputs: [0.2, 0, 0],
      poseSpec: { z: 1e-5, alpha: 1e-5, beta: 1e-5 }, monteCarlo: { samples: 10000 },
    },
  },
});
console.log(`(f) specification, exact + Monte-Carlo 10 000, run_json ${time(() => pkg.run_json(spec)).toFixed(2).padStart(8)} ms`);

// Issue 11: the budget map (benches/sweep.rs case (h'')), as the page's worker runs it.
{
  const [name, req] = budgetCase;
  row(name, 'packed', time(() => pkg.run_sweep_packed(req, () => {})));
}
