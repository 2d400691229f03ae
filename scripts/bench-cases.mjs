// The sweep requests shared by scripts/bench-wasm.mjs and
// scripts/bench-page.mjs; benches/sweep.rs (json_sweeps) builds the same
// ones natively — keep the three in step. 201×201 grids at z = 0.2 m, on
// one thread natively (the wasm build has one): per core.
const deg30 = (30 * Math.PI) / 180;
const sweep = (h, mode, r) => ({
  geometry: { h },
  task: { sweep: { threads: 1, mode, fixedValue: 0.2, u: { min: -r, max: r, count: 201 }, v: { min: -r, max: r, count: 201 } } },
});

/** [name, request object] per benchmark case. */
export const sweepCases = [
  ['(a) Zαβ, h = 0', sweep(0, ['z', 'alpha', 'beta'], deg30)],
  ['(b) XYZ, h = 0', sweep(0, ['x', 'y', 'z'], 0.06)],
  ['(c) XYZ, h = 0.08 m', sweep(0.08, ['x', 'y', 'z'], 0.06)],
];

/** Cells per case. */
export const cells = 201 * 201;

/** Issue 11: the budget map of benches/sweep.rs case (h''): XYZ, h = 0,
 *  201² cells, six groups with a tolerance, a synthesis over two, no
 *  refinement and no exact checks (the page's map recomputation). */
const g = (name, tolerance) => ({ name, tolerance });
export const budgetCase = ['(h\'\') budget map XYZ h = 0, packed', {
  task: {
    sweep: {
      threads: 1, mode: ['x', 'y', 'z'], fixedValue: 0.2,
      u: { min: -0.06, max: 0.06, count: 201 }, v: { min: -0.06, max: 0.06, count: 201 },
      refineBoundary: false, refineExtremes: false, exactChecks: false, poseSpec: { x: 1e-5, y: 1e-5, z: 1e-5 },
      budget: {
        tolerances: [g('actuator', 1e-5), g('basePoint.radial', 1e-5), g('basePoint.tangential', 1e-5),
          g('basePoint.axial', 1e-5), g('branchDirection.inPlane', 1e-5), g('tool.x', 1e-5)],
        free: ['basePoint.radial', 'basePoint.tangential'],
      },
    },
  },
}];
