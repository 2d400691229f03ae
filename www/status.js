//! The status of an analysed pose, at a glance: the badge beside
//! "Results" and the status card under it — the core's `status.code` with
//! its meaning, the limits violated (which, by how much, in display
//! units), the conditioning grade with κ, and whether the rates are
//! given. Names and meanings are describe's `analysis` facts.

import { h, fill, byId as $ } from './dom.js';
import { facts } from './core.js';
import * as U from './units.js';
import { state } from './state.js';

/** describe.analysis: statuses (most severe last), conditioning grades, limits. */
const info = () => facts().analysis;

/**
 * What a panel computed at the pose `res` names (its `mode` and `inputs`:
 * a specification, a budget) adds to its status line: that the pose is
 * outside the workspace limits, when the analysis shown is of that pose
 * and says so; else ''.
 */
export function outsideLimitsNote(res) {
  const a = state.analysis;
  if (!a || a.mode.join(',') !== res.mode.join(',') || a.inputs.some((x, i) => x !== res.inputs[i])) return '';
  return a.solutions[a.chosen]?.inWorkspace === false ? ' · this pose is outside the workspace limits (the status card says which)' : '';
}

/** The meaning of status `code`, from describe. */
export function meaningOf(code) {
  return info().statuses.find((s) => s.name === code)?.meaning ?? `unknown status ${code}`;
}

/** The meaning of conditioning grade `grade`, from describe. */
export function gradeMeaning(grade) {
  return info().conditioning.find((g) => g.name === grade)?.meaning ?? `unknown grade ${grade}`;
}

/**
 * The badge's look for status `code`: `ok` for the first (best) status of
 * describe's list, `bad` for the two most severe, `warn` between.
 */
export function severity(code) {
  const list = info().statuses;
  const rank = list.findIndex((s) => s.name === code);
  if (rank === 0) return 'ok';
  return rank < 0 || rank >= list.length - 2 ? 'bad' : 'warn';
}

/** A violation's number in display units of its kind (`unit`: length or angle). */
const shown = (v, si) => `${U.show(v.unit, si)} ${U.unitOf(v.unit).unit}`;

/** The range of a violated limit, e.g. `0 … 400 mm` (an open side: `≤ 400 mm`). */
function range(v) {
  if (v.min != null && v.max != null) return `${U.show(v.unit, v.min)} … ${shown(v, v.max)}`;
  if (v.min != null) return `≥ ${shown(v, v.min)}`;
  return `≤ ${shown(v, v.max)}`;
}

/** A violation in words: `leg 3 stroke: 2000 mm, 1600 mm beyond its range 0 … 400 mm`. */
export function violationText(v) {
  return `leg ${v.leg} ${v.limit}: ${shown(v, v.value)}, ${shown(v, v.excess)} beyond its range ${range(v)}`;
}

/** The legs (1-based) a solution's violations name, in order. */
export function violatingLegs(conf) {
  return [...new Set(conf.violations.map((v) => v.leg))].sort((a, b) => a - b);
}

/** A singular set's name (`singularity.singular`, `conditioning.nearest`) in words: describe's meaning. */
export const singularText = (name) => info().singularSets.find((s) => s.name === name)?.meaning ?? name;

/** κ as text: ∞ when the core gives none (singular). */
const kappaText = (k) => (k == null ? '∞' : U.fmt(k, { digits: 3 }));

/**
 * Show the status of analysis `res`: the badge (the code, its meaning on
 * hover) and the card (the meaning, violations, conditioning, rates).
 */
export function showStatus(res) {
  const st = res.status;
  const conf = res.solutions[res.chosen];
  const badge = $('analysis-status');
  badge.textContent = st.code;
  badge.title = meaningOf(st.code);
  badge.className = `status ${severity(st.code)}`;
  badge.dataset.code = st.code;
  $('results').dataset.state = 'ready';
  const c = st.conditioning;
  const card = $('status-out');
  card.className = `status-card sev-${severity(st.code)}`;
  fill(card,
    h('p', { id: 'status-meaning' }, h('strong', { text: st.code }), `: ${meaningOf(st.code)}.`),
    conf.violations.length
      ? h('ul', { id: 'status-violations', class: 'bad' }, conf.violations.map((v) => h('li', { text: violationText(v) })))
      : null,
    h('p', { id: 'status-conditioning' },
      'Conditioning: ', h('strong', { text: c.grade }), `, κ = ${kappaText(c.kappa)} (nearest: ${singularText(c.nearest)})`,
      h('small', { class: 'meaning', text: gradeMeaning(c.grade) })),
    st.ratesUndefined ? h('p', { id: 'status-rates', class: 'bad', text: 'Velocity and acceleration: undefined at a singularity.' }) : null);
  card.hidden = false;
}

/** Hide the card (no analysis to show). */
export function hideStatus() {
  $('status-out').hidden = true;
}
