//! Units for presentation: the page shows one unit per kind (mm or µm; °,
//! ′, ″ or mrad: describe's choices, the user's pick), the core speaks SI
//! (m, rad). Every conversion between the two in the page lives here,
//! with the factors, labels and variable kinds the core's `describe` task
//! gives (`configure` at boot); nothing here computes anything about the
//! robot, and nothing here re-types a factor.

let base = null; // describe.units as the core gives them: kind → {si, shown, factor, choices}
let units = null; // the units shown: kind → {si, shown, factor}, as chosen
let variables = []; // describe.variables: {name, symbol, kind}

/** Take the units and variables of the core's describe result; every kind in its default unit. */
export function configure(describe) {
  base = describe.units;
  units = {};
  variables = describe.variables;
  for (const kind of Object.keys(base)) choose(kind, base[kind].shown);
}

/** The units kind `kind` may be shown in: describe's choices `[{shown, factor}]`, the default first. */
export function choices(kind) {
  return base?.[kind]?.choices ?? [];
}

/** The kinds the user may choose a unit for (more than one choice), in describe's order. */
export function choosableKinds() {
  return Object.keys(base ?? {}).filter((k) => choices(k).length > 1);
}

/**
 * Show every quantity of kind `kind` in unit `shown` (a choice's name):
 * coordinates and small errors alike (the keys `kind` and `spec.kind`),
 * so a kind has one unit on the whole page. False if there is no such
 * choice (nothing changes).
 */
export function choose(kind, shown) {
  const b = base?.[kind];
  if (!b) return false;
  const c = choices(kind).find((x) => x.shown === shown) ?? (shown === b.shown ? { shown: b.shown, factor: b.factor } : null);
  if (!c) return false;
  units[kind] = { si: b.si, shown: c.shown, factor: c.factor };
  units[`spec.${kind}`] = units[kind];
  return true;
}

/** The chosen unit's name of each choosable kind: the draw exports' `units` option. */
export function displayUnits() {
  return Object.fromEntries(choosableKinds().map((k) => [k, table()[k].shown]));
}

/**
 * A number in a kind's default display unit (describe's `shown`, e.g. mm,
 * °) as SI: for the page's own starting values (map extents, a
 * trajectory's radius), whatever unit is chosen.
 */
export function fromDefaultUnit(nameOrKind, shown) {
  return shown / (base?.[baseKind(nameOrKind)]?.factor ?? 1);
}

function table() {
  if (!units) throw new Error('units.js: configure(describe) was not called');
  return units;
}

/** Pose variable names as the core spells them, in pose-vector order. */
export function variableNames() {
  return variables.map((v) => v.name);
}

const variable = (name) => variables.find((v) => v.name === name);

/** Display symbol of a pose variable (`alpha` → `α`). */
export function symbol(name) {
  return variable(name)?.symbol ?? String(name);
}

/** `length` or `angle` for a pose variable; `none` for anything else. */
export function kindOf(name) {
  return variable(name)?.kind ?? 'none';
}

const NONE = { unit: '', si: '', factor: 1 };

/**
 * Display unit `{unit, si, factor}` (display = factor × SI) of a kind
 * (`length`, `angle`, `force`, `moment`, `none`) or a pose variable name.
 */
export function unitOf(nameOrKind) {
  const t = table();
  const kind = Object.hasOwn(t, nameOrKind) ? nameOrKind : kindOf(nameOrKind);
  const u = t[kind];
  return u ? { unit: u.shown, si: u.si, factor: u.factor } : NONE;
}

/**
 * The units key of small errors of a kind or a pose variable (`z` →
 * `spec.length`; `alpha` → `spec.angle`), for specs, accuracies and error
 * statistics; every function here takes it as a kind. It is shown in the
 * unit chosen for its kind (one unit per kind on the page).
 */
export function toleranceKind(nameOrKind) {
  const kind = Object.hasOwn(table(), nameOrKind) ? nameOrKind : kindOf(nameOrKind);
  return `spec.${kind}`;
}

/**
 * The kind (`length`, `angle`, …) of a units key: a kind itself, a pose
 * variable's kind, the kind of a tolerance key (`spec.length` → `length`).
 */
export function baseKind(nameOrKind) {
  const key = String(nameOrKind);
  if (key.startsWith('spec.')) return key.slice(5);
  return Object.hasOwn(table(), key) ? key : kindOf(key);
}

/** SI → display for a kind or a variable name. */
export function toDisplay(nameOrKind, si) {
  if (si === null || si === undefined) return si;
  return si * unitOf(nameOrKind).factor;
}

/**
 * Display → SI for a kind or a variable name in the unit it is shown in
 * now, kept when the unit changes (to rewrite what was typed before).
 */
export function fromDisplayNow(nameOrKind) {
  const factor = unitOf(nameOrKind).factor;
  return (shown) => shown / factor;
}

/** Display → SI for a kind or a variable name. */
export function fromDisplay(nameOrKind, shown) {
  if (shown === null || shown === undefined) return shown;
  return shown / unitOf(nameOrKind).factor;
}

/** The product of units, e.g. `mm·°²` for (z, α, β); labels `shown` or `si`. */
function product(names, label = 'unit') {
  const count = new Map();
  let factor = 1;
  for (const n of names) {
    const u = unitOf(n);
    factor *= u.factor;
    if (u[label]) count.set(u[label], (count.get(u[label]) ?? 0) + 1);
  }
  const power = (k) => (k === 1 ? '' : k === 2 ? '²' : k === 3 ? '³' : `^${k}`);
  const text = [...count].map(([u, k]) => `${u}${power(k)}`).join('·') || '1';
  return { unit: label === 'unit' ? text : '', si: label === 'si' ? text : '', factor };
}

/** Display unit of a product of variables or kinds. */
export function productOf(names) {
  return { ...product(names, 'unit'), si: product(names, 'si').si };
}

/** Display unit of a ratio a / b of two kinds (`angle`, `length` → °/mm). */
export function ratioOf(a, b) {
  const ua = unitOf(a);
  const ub = unitOf(b);
  return { unit: `${ua.unit}/${ub.unit}`, si: `${ua.si}/${ub.si}`, factor: ua.factor / ub.factor };
}

/**
 * The unit of the planar norm: that of the core's `planarKind` (the kind
 * the planar pair shares); null where the core says there is none (a
 * length and an angle, which no norm adds).
 */
export function planarUnit(planarKind) {
  return planarKind ? unitOf(planarKind) : null;
}

/**
 * The unit of a sweep field (a describe `fields` entry) in sweep `s` (its
 * `mode`, the `planarKind` its planar pair shares and its `detUnit`, the
 * core's), by the field's unit kind. det is shown in SI; a plain number's
 * `1` names it in the CSV, not after a value (as the core's read-outs).
 */
export function fieldUnit(field, { mode, planarKind, detUnit }) {
  switch (field.unit) {
    case 'modeDet':
      return { unit: detUnit === '1' ? '' : detUnit, si: detUnit, factor: 1 };
    case 'input':
      return unitOf(mode[field.index]);
    case 'planarPair':
      return planarUnit(planarKind) ?? NONE;
    case 'inputProduct':
      return productOf(mode);
    case 'actuator':
      return unitOf('length');
    case 'actuatorProduct':
      return productOf(['length', 'length', 'length']);
    case 'component':
      return unitOf(toleranceKind(variableNames()[field.index]));
    default:
      return NONE;
  }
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

/** SI value shown in a unit `{factor}` (from productOf, ratioOf, a PlotFrame…). */
export function showIn(unit, si, opts) {
  if (si === null || si === undefined) return fmt(si, opts);
  return fmt(si * unit.factor, opts);
}
