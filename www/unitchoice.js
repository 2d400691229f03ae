//! The unit choice: one select per kind that has several display units
//! (describe's `units.*.choices`: length mm, µm; angle °, ′, ″, mrad).
//! Switching rewrites every number field that holds a quantity (its
//! `data-kind`) into the new unit, with the defaults the link compares
//! against, and relabels the static unit labels (`data-unit`); the page
//! then redraws, passing the choice to every plot (draw.js).

import { h, fill, byId as $ } from './dom.js';
import { fieldText } from './form.js';
import * as controls from './controls.js';
import * as U from './units.js';

/** The id of kind `kind`'s select. */
export const selectId = (kind) => `unit-${kind}`;

/** Build the selects from describe (the default unit first, and the default). */
export function buildUnitControls() {
  fill($('unit-choices'), U.choosableKinds().map((kind) => h('label', {}, `${kind} `,
    h('select', { id: selectId(kind), dataset: { unitKind: kind } }, U.choices(kind).map((c) => h('option', { value: c.shown, text: c.shown }))))));
  for (const kind of U.choosableKinds()) controls.fixDefault(selectId(kind), U.choices(kind)[0].shown);
}

/** The ids of the unit selects. */
export function unitIds() {
  return U.choosableKinds().map(selectId);
}

/** The units the selects show: kind → unit name. */
export function selected() {
  return Object.fromEntries(U.choosableKinds().map((k) => [k, $(selectId(k)).value]));
}

/**
 * Show the kinds in `wanted` (kind → unit name; a kind left out: its
 * default) and rewrite every quantity field and its defaults into them.
 * Returns the names that are not choices (those kinds keep their unit).
 */
export function switchUnits(wanted = {}) {
  const bad = [];
  const fields = [...document.querySelectorAll('input[data-kind]')].filter((el) => U.baseKind(el.dataset.kind) !== 'none');
  // How each field's text reads in SI in the units shown until now.
  const toSi = new Map(fields.map((el) => [el.id, U.fromDisplayNow(el.dataset.kind)]));
  for (const kind of U.choosableKinds()) {
    const name = wanted[kind] ?? U.choices(kind)[0].shown;
    if (U.choose(kind, name)) $(selectId(kind)).value = name;
    else bad.push(name);
  }
  for (const el of fields) {
    const rewrite = (text) => {
      const t = String(text ?? '').trim();
      const n = Number(t);
      return t === '' || !Number.isFinite(n) ? text : fieldText(el.dataset.kind, toSi.get(el.id)(n));
    };
    el.value = rewrite(el.value);
    controls.rewriteDefaults(el.id, rewrite);
  }
  labelUnits();
  return bad;
}

/** The static unit labels (`<small data-unit="length">`): the unit chosen for their kind. */
export function labelUnits() {
  for (const el of document.querySelectorAll('[data-unit]')) el.textContent = U.unitOf(el.dataset.unit).unit;
}
