//! A core error's `bound` in words, in the units the page shows: the value
//! given and the range it must be in (`{value, min, max, minInclusive,
//! maxInclusive, unit}`, SI of `unit`: a kind of describe's units,
//! optionally per second or per second², or `time`, `plain`). The
//! numbers are the core's; units.js scales them.

import * as U from './units.js';

/** The base kind and the per-time suffix of a bound's unit (`length/s²` → [`length`, `/s²`]). */
function parseUnit(unit) {
  const m = /^([A-Za-z]+)(\/.*)?$/.exec(String(unit ?? ''));
  return m ? [m[1], m[2] ?? ''] : ['plain', ''];
}

/**
 * The unit {unit, factor} to show a bound in: `hint` (the units key the
 * marked field is typed in, e.g. `spec.length` for µm, or a pose
 * variable) when it is of the bound's kind, else the page's unit of that
 * kind, per second as the bound is; SI without a unit for other kinds.
 */
function shownUnit(bound, hint) {
  const [kind, perTime] = parseUnit(bound.unit);
  const hinted = hint ? U.unitOf(hint) : null;
  if (hinted && !perTime && U.baseKind(hint) === kind) return hinted;
  const u = U.unitOf(kind);
  if (!u.unit) return { unit: '', factor: 1 };
  return { unit: `${u.unit}${perTime}`, factor: u.factor };
}

/**
 * The error in display units, e.g. `-1 mm is not allowed: it must be more
 * than 0 mm and at most 1000 mm`; null when `bound` is not a bound.
 */
export function phrase(bound, hint = null) {
  if (!bound || typeof bound.value !== 'number') return null;
  const u = shownUnit(bound, hint);
  const show = (si) => `${U.showIn(u, si)}${u.unit ? ` ${u.unit}` : ''}`;
  const sides = [];
  if (typeof bound.min === 'number') sides.push(`${bound.minInclusive ? 'at least' : 'more than'} ${show(bound.min)}`);
  if (typeof bound.max === 'number') sides.push(`${bound.maxInclusive ? 'at most' : 'less than'} ${show(bound.max)}`);
  const range = sides.length ? `: it must be ${sides.join(' and ')}` : '';
  return `${show(bound.value)} is not allowed${range}`;
}
