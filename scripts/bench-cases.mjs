// The sweep requests shared by scripts/bench-wasm.mjs and
// scripts/bench-page.mjs; benches/sweep.rs (json_sweeps) builds the same
// ones natively — keep the three in step. 201×201 grids at z = 0.2 m.
const deg30 = (30 * Math.PI) / 180;
const sweep = (h, mode, r) => ({
  geometry: { h },
  task: { sweep: { mode, fixedValue: 0.2, u: { min: -r, max: r, count: 201 }, v: { min: -r, max: r, count: 201 } } },
});

/** [name, request object] per benchmark case. */
export const sweepCases = [
  ['(a) Zαβ, h = 0', sweep(0, ['z', 'alpha', 'beta'], deg30)],
  ['(b) XYZ, h = 0', sweep(0, ['x', 'y', 'z'], 0.06)],
  ['(c) XYZ, h = 0.08 m', sweep(0.08, ['x', 'y', 'z'], 0.06)],
];

/** Cells per case. */
export const cells = 201 * 201;
