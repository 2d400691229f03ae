//! Units for presentation: the page shows mm and degrees, the core speaks
//! SI (m, rad). Every conversion between the two lives here, and nothing
//! here computes anything about the robot.

/** Pose variable names as the core spells them, in Table 1 order. */
export const VARIABLES = ['x', 'y', 'z', 'alpha', 'beta', 'gamma'];

const SYMBOL = { x: 'x', y: 'y', z: 'z', alpha: 'α', beta: 'β', gamma: 'γ' };

/** Display symbol of a pose variable (`alpha` → `α`). */
export function symbol(name) {
  return Object.hasOwn(SYMBOL, name) ? SYMBOL[name] : String(name);
}

/** `length` for x, y, z; `angle` for α, β, γ. */
export function kindOf(name) {
  return name === 'x' || name === 'y' || name === 'z' ? 'length' : 'angle';
}

const DEG = 180 / Math.PI;

/** Display unit and factor (display = factor × SI) per kind. */
export const UNITS = {
  length: { unit: 'mm', factor: 1000 },
  angle: { unit: '°', factor: DEG },
  force: { unit: 'N', factor: 1 },
  moment: { unit: 'N·m', factor: 1 },
  none: { unit: '', factor: 1 },
};

/** Unit kind of a pose variable, or of an actuator (`q`) or branch (`b`). */
export function unitOf(nameOrKind) {
  if (Object.hasOwn(UNITS, nameOrKind)) return UNITS[nameOrKind];
  return UNITS[kindOf(nameOrKind)];
}

/** SI → display for a kind (`length`, `angle`, …) or a variable name. */
export function toDisplay(nameOrKind, si) {
  if (si === null || si === undefined) return si;
  return si * unitOf(nameOrKind).factor;
}

/** Display → SI for a kind or a variable name. */
export function fromDisplay(nameOrKind, shown) {
  if (shown === null || shown === undefined) return shown;
  return shown / unitOf(nameOrKind).factor;
}

/** Unit label of a product of variables, e.g. `mm·°²` for (z, α, β). */
export function productUnit(names) {
  const count = { mm: 0, '°': 0 };
  for (const n of names) count[unitOf(n).unit] += 1;
  const part = (u, k) => (k === 0 ? '' : k === 1 ? u : `${u}${k === 2 ? '²' : '³'}`);
  return [part('mm', count.mm), part('°', count['°'])].filter(Boolean).join('·') || '1';
}

/** Display factor of a product of variables (the product of the factors). */
export function productFactor(names) {
  return names.reduce((f, n) => f * unitOf(n).factor, 1);
}

/**
 * A number as text: `digits` significant digits, trailing zeros dropped,
 * exponent notation outside [1e-4, 1e6), `—` for null/undefined.
 * Values below `zero` in magnitude are shown as 0 (round-off dust).
 */
export function fmt(x, { digits = 6, zero = 1e-12 } = {}) {
  if (x === null || x === undefined || typeof x !== 'number' || !Number.isFinite(x)) return '—';
  if (Math.abs(x) < zero) return '0';
  const a = Math.abs(x);
  if (a >= 1e-4 && a < 1e6) return String(Number(x.toPrecision(digits)));
  const [m, e] = x.toExponential(digits - 1).split('e');
  return `${String(Number(m))}e${Number(e)}`;
}

/** SI value shown in display units, as text (`0.2`, `length` → `200`). */
export function show(nameOrKind, si, opts) {
  return fmt(toDisplay(nameOrKind, si), opts);
}
