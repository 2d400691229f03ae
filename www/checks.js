//! The exact checks of the drawn map's first-order figures: the core's
//! `firstOrderChecks` (the nonlinear kinematics over an actuator box at
//! the guaranteed tolerance's minimum, at each maximax and at cells next to
//! an IKS or a fold), the guarantee's exact worst case and the budget
//! synthesis's vertex checks. The map's own
//! sweep asks for none, so that no change waits for them: once a full map
//! has rested CHECK_AFTER_MS, the same request with `exactChecks` runs in
//! a worker of its own (its kinematics kept, so a change of a tolerance
//! costs it only the metrics and the checks), and the answer is shown
//! under the extremes while that map is the one drawn: a verdict in the
//! box's summary line, the table inside it (closed, the box's height does
//! not change as checks come and go: nothing below it moves). What each
//! check is comes from the core (describe's `firstOrderChecks`).

import { checkPool } from './pool.js';
import { facts } from './core.js';
import { h, fill, byId as $, table } from './dom.js';
import { describe } from './errors.js';
import * as U from './units.js';
import { holdsText } from './spec.js';

/** How long a full map must be the one drawn before its checks start. */
const CHECK_AFTER_MS = 300;

let timer = 0;
let runs = 0;
/** {key, meta}: the checks of the map request `key` (its sweep's meta, with `exactChecks`). */
let last = null;
/** {req, key}: the full map on screen (drawn), whose checks are shown or coming. */
let drawn = null;
/** A coarse map is coming or on screen: no checks until a full map is drawn. */
let coarseMap = false;

const box = () => $('map-checks');

/**
 * Mark the checks shown `state` (on the table and its box): `pending`,
 * `running` (the last map's, shown dimmed, the verdict saying `waiting`,
 * until they come), `done`, `error`; the attributes written only on a
 * change (each write restyles the panel).
 */
function mark(state, waiting = 'checking…') {
  if (state === 'pending' || state === 'running') showVerdict(waiting, null);
  if (box().dataset.state === state) return;
  box().dataset.state = state;
  $('map-checks-box').dataset.state = state;
}

/**
 * Stop the checks waiting or running: another map is coming (a sweep
 * started — a `coarse` one while a value moves — or waits out the
 * typing). What is shown stays, dimmed, until the next full map's checks
 * come, or `restoreChecks` when no map comes. While a coarse map is coming
 * or shown, the verdict says the checks wait for the full map, whatever
 * starts or waits after it (a debounced full map under load).
 */
export function cancelChecks({ coarse = false } = {}) {
  clearTimeout(timer);
  runs += 1;
  checkPool.cancel();
  if (coarse) coarseMap = true;
  if (box().dataset.state !== 'idle') mark('pending', coarseMap ? 'once the full map is drawn' : 'checking…');
}

/** The checks of the full map just drawn for request `req` (JSON `key`), once it has rested. */
export function scheduleChecks(req, key) {
  drawn = { req, key };
  coarseMap = false;
  cancelChecks();
  if (last?.key === key) {
    renderChecks();
    return;
  }
  const run = runs;
  mark('pending');
  timer = setTimeout(() => {
    if (run !== runs) return;
    mark('running');
    const checked = { ...req, task: { sweep: { ...req.task.sweep, exactChecks: true } } };
    checkPool
      .sweep(checked, null, { most: 1 })
      .then((s) => {
        if (run !== runs) return;
        last = { key, meta: s.packed.meta };
        checkPool.recycle(s.packed);
        renderChecks();
      })
      .catch((err) => {
        if (run !== runs || err?.cancelled) return;
        mark('error');
        showVerdict('could not be computed', false);
        fill(box(), h('p', { class: 'bad', text: `Exact checks failed: ${describe(err).message}` }));
      });
  }, CHECK_AFTER_MS);
}

/** A coarse map is on screen (a value moves; its sweep's start cancelled the checks): none until the full map is drawn. */
export function awaitFullMap() {
  drawn = null;
}

/**
 * No other map came (its sweep was cancelled or failed, its start was
 * dropped): the checks of the full map still on screen, shown again or
 * computed again.
 */
export function restoreChecks() {
  if (!drawn) return;
  coarseMap = false;
  if (last?.key === drawn.key) renderChecks();
  else scheduleChecks(drawn.req, drawn.key);
}

/** The summary line's verdict: `text`, good (true), bad (false) or neither (null). */
function showVerdict(text, good) {
  const v = $('map-checks-verdict');
  v.textContent = text;
  v.className = good === null ? '' : good ? 'ok' : 'bad';
}

/** `prefix` and `sentence` with its first letter in lower case. */
const lowerFirst = (sentence, prefix) => `${prefix}${sentence.charAt(0).toLowerCase()}${sentence.slice(1)}`;

/** Show the last checks if they are the drawn full map's (again on a unit change); else leave what is shown. */
export function renderChecks() {
  if (!last || last.key !== drawn?.key) return;
  const meta = last.meta;
  const [nu, nv] = meta.axisNames;
  const place = (c) => `${U.symbol(nu)} = ${U.show(nu, c.u)} ${U.unitOf(nu).unit}, ${U.symbol(nv)} = ${U.show(nv, c.v)} ${U.unitOf(nv).unit}`;
  const acc = U.toleranceKind('length');
  const tolBox = (t) => (t.every((x) => x === t[0])
    ? `±${U.show(acc, t[0])} ${U.unitOf(acc).unit}`
    : `±(${t.map((x) => U.show(acc, x)).join(', ')}) ${U.unitOf(acc).unit}`);
  const limit = facts().limits.firstOrderRatio;
  // No ratio: no linear bound to compare (reliable), else unbounded (at an IKS) or not solved.
  const ratio = (c) => (c.ratio == null ? (c.reliable ? '—' : 'unbounded or not solved') : U.fmt(c.ratio, { digits: 5 }));
  const g = meta.guarantee?.exact;
  // The guaranteed box's row says whether it holds the spec exactly there, the others whether first order may be trusted.
  const verdict = (c) => (c.at === 'guarantee' && g
    ? { text: g.holds ? 'holds the spec' : 'fails the spec', class: g.holds ? 'ok' : 'bad' }
    : { text: c.reliable ? 'reliable' : 'not reliable', class: c.reliable ? 'ok' : 'bad' });
  const meaning = new Map(facts().firstOrderChecks.map((k) => [k.name, k.meaning]));
  const comps = (c) => `(${c.components.map((n) => `δ${U.symbol(n)}`).join(', ')})`;
  const rows = [];
  const point = meta.firstOrderChecks.filter((c) => c.at !== 'nearSingular' && c.at !== 'nearFold');
  for (const c of point) {
    rows.push([
      { text: '', th: true, node: h('span', {}, `${meaning.get(c.at) ?? c.at} ${comps(c)}`, h('small', { class: 'where', text: `at ${place(c)}, box ${tolBox(c.actuatorTolerance)}` })) },
      { text: ratio(c), id: `map-check-${c.at}` },
      verdict(c),
    ]);
  }
  // The cells next to an IKS or a fold: one row per kind, its worst cell.
  for (const at of ['nearSingular', 'nearFold']) {
    const cells = meta.firstOrderChecks.filter((c) => c.at === at);
    if (!cells.length) continue;
    const bad = cells.filter((c) => !c.reliable).length;
    // An unbounded ratio is the worst, a vanishing linear bound the least.
    const rank = (c) => c.ratio ?? (c.reliable ? -Infinity : Infinity);
    const worst = cells.reduce((w, c) => (rank(c) > rank(w) ? c : w));
    rows.push([
      { text: '', th: true, node: h('span', {}, `${meaning.get(at) ?? at} ${comps(cells[0])}`, h('small', { class: 'where', text: `${cells.length} cells checked, ${bad} not reliable; the worst at ${place(worst)}` })) },
      { text: ratio(worst), id: `map-check-${at}` },
      { text: bad ? `${bad} not reliable` : 'reliable', class: bad ? 'bad' : 'ok' },
    ]);
  }
  const holds = g
    ? h('p', { id: 'map-check-holds', class: g.holds ? 'ok' : 'bad', text: lowerFirst(holdsText(g), 'The guaranteed box at its binding cell: ') })
    : null;
  // The budget's synthesis over the map, its machine built at the worst vertex of each constrained component.
  const v = meta.budget?.exact;
  const named = (cs) => cs.map((c) => `δ${U.symbol(c.component)}`).join(', ');
  const fails = v?.filter((c) => c.holds === false) ?? [];
  // null: the built machine did not solve there.
  const unsolved = v?.filter((c) => c.holds == null) ?? [];
  const budgetText = fails.length
    ? `The budget's synthesised tolerances fail the spec exactly at their binding cell (${named(fails)}: built at the first-order worst vertex).`
    : unsolved.length
      ? `The budget's synthesised tolerances could not be checked exactly at their binding cell for ${named(unsolved)} (the built machine did not solve).`
      : 'The budget\u2019s synthesised tolerances hold the spec exactly at their binding cell (each constrained component\u2019s machine built at its first-order worst vertex).';
  const budgetHolds = v?.length
    ? h('p', { id: 'map-check-budget', class: fails.length || unsolved.length ? 'bad' : 'ok', text: budgetText })
    : null;
  mark('done');
  const checked = meta.firstOrderChecks;
  const unreliable = checked.filter((c) => !c.reliable).length;
  const failed = (g && !g.holds) || fails.length > 0 || unsolved.length > 0;
  const parts = [
    checked.length ? (unreliable ? `${unreliable} of ${checked.length} checks not reliable` : `all ${checked.length} checks reliable`) : 'nothing to check',
    g ? `the guaranteed box ${g.holds ? 'holds' : 'fails'} at its binding cell` : null,
    v?.length ? `the budget ${fails.length ? 'fails' : unsolved.length ? 'could not be checked' : 'holds'} at its binding cell` : null,
  ].filter(Boolean);
  showVerdict(parts.join('; '), unreliable || failed ? false : checked.length ? true : null);
  fill(box(),
    rows.length
      ? table({
        head: ['', 'exact ÷ linear', 'first order'],
        rows,
        className: 'kv checks',
        caption: `Exact checks of the map (the nonlinear kinematics over the actuator box; reliable where exact ÷ linear ≤ ${U.fmt(limit, { digits: 3 })})`,
      })
      : h('p', { class: 'hint', text: 'Exact checks: no reachable cell to check.' }),
    holds,
    budgetHolds);
}
