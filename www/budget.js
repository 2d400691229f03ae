//! The Error budget panel: a tolerance per source group (the groups, their
//! labels and unit kinds from the core's describe, typed in the units of
//! small errors, µm and arcsec, through units.js) → the core's `budget`
//! task at the form's pose, run in a worker of its own. Shows per pose
//! component the worst-case and statistical error beside the
//! Specification panel's spec, the dominant group, the ranked
//! contributions as a bar chart the core draws, and — with groups marked
//! free and a spec — the tolerance synthesis and its exact checks, and on
//! request a Monte-Carlo over every source on the built machine. The
//! same tolerances go with the map's sweeps (`sweepPart`).

import * as draw from './draw.js';
import { h, fill, byId as $, table } from './dom.js';
import { describe } from './errors.js';
import { facts, budgeter } from './core.js';
import { Reader, readForm, readBase, setField } from './form.js';
import { reportError, clearMarks } from './marks.js';
import * as spec from './spec.js';
import { state } from './state.js';
import * as U from './units.js';
import * as controls from './controls.js';
import { outsideLimitsNote } from './status.js';

const fmt = U.fmt;
const HINT = 'Type a tolerance to see each part\u2019s share of the pose error.';

/** The describe facts of the budget's groups. */
const groups = () => facts().budget.groups;
/** The units key of a group's tolerance (a small length or angle). */
const kindOf = (g) => U.toleranceKind(g.kind);
/** `value unit` of a small error of kind or pose variable `name` (SI in). */
const small = (name, si) => `${U.show(U.toleranceKind(name), si)} ${U.unitOf(U.toleranceKind(name)).unit}`;
const labelOf = (name) => groups().find((g) => g.name === name)?.label ?? name;

/** Build the group table from describe, and the component list. */
export function labelBudget() {
  const rows = groups().map((g, i) => [
    { text: g.label, th: true, title: g.perLeg ? 'one half-width for every leg' : 'the tool' },
    { text: '', node: h('input', { type: 'number', step: 'any', min: '0', id: `budget-tol-${i}`, placeholder: 'exact', dataset: { group: g.name }, attrs: { 'aria-label': `${g.label} tolerance` } }) },
    { text: '', node: h('span', { text: U.unitOf(kindOf(g)).unit, dataset: { unit: kindOf(g) } }) },
    { text: '', class: 'free', node: h('input', { type: 'checkbox', id: `budget-free-${i}`, dataset: { group: g.name, path: 'task.budget.free' }, attrs: { 'aria-label': `${g.label} free` } }) },
  ]);
  fill($('budget-groups'), table({ head: ['group', '±', '', 'free'], rows, className: 'grid' }));
  fill($('budget-component'), U.variableNames().map((v) => h('option', { value: v, text: `δ${U.symbol(v)}` })));
  $('budget-note').textContent = facts().budget.statistical.note;
}

/**
 * The typed tolerances (SI) in group order, `[{name, tolerance}]`, and
 * the free groups; each typed field is given the error path of its entry.
 */
function readTolerances(r) {
  const tolerances = [];
  const free = [];
  groups().forEach((g, i) => {
    const el = $(`budget-tol-${i}`);
    const t = r.opt(el.id, kindOf(g));
    if (t === null) {
      delete el.dataset.path;
    } else {
      el.dataset.path = `task.budget.tolerances[${tolerances.length}]`;
      tolerances.push({ name: g.name, tolerance: t });
    }
    if ($(`budget-free-${i}`).checked) free.push(g.name);
  });
  return { tolerances, free };
}

/** The spec of the Specification panel (SI), or null (none, or a typo there: that panel marks it). */
function poseSpec() {
  const r = new Reader();
  const part = spec.readSpecPart(r);
  return part && !r.problems.length ? part.poseSpec : null;
}

/** The budget request of the form and the panel (SI), or null while no tolerance is typed. */
function readBudgetRequest(r) {
  const base = readBase();
  if (!base) return null;
  const { tolerances, free } = readTolerances(r);
  if (!tolerances.length) return null;
  const a = base.task.analysis;
  const task = { mode: a.mode, inputs: a.inputs, tolerances };
  if (a.branch) task.branch = a.branch;
  if ($('budget-mc').checked) task.monteCarlo = {};
  const ps = poseSpec();
  if (ps) {
    task.poseSpec = ps;
    task.exact = $('budget-exact').checked;
    if (free.length) task.free = free;
  }
  return { geometry: base.geometry, limits: base.limits, task: { budget: task } };
}

/** The budget part of a sweep request (`budget`), or {} (no tolerance, or a typo). */
export function sweepPart() {
  const r = new Reader();
  const { tolerances, free } = readTolerances(r);
  if (!tolerances.length || r.problems.length) return {};
  const budget = { tolerances };
  // A synthesis over the map needs the spec the sweep carries.
  if (free.length && spec.sweepPart().poseSpec) budget.free = free;
  return { budget };
}

let budgetTimer = 0;
let budgetRuns = 0;

/** Compute the budget (debounced unless `now`) if its request changed. */
export function maybeBudget({ now = false } = {}) {
  clearTimeout(budgetTimer);
  if (now) runBudget();
  else {
    if (state.formOk) $('budget').dataset.state = 'pending';
    budgetTimer = setTimeout(runBudget, 250);
  }
}

function runBudget() {
  if (!state.formOk) return;
  const panel = $('budget');
  const status = $('budget-status');
  const req = readForm('budget', readBudgetRequest, status, 'Some tolerances need a number.');
  if (!req) {
    // A check still running is of the fields before: cancelled, so that
    // its answer does not show over this; the same request later runs anew.
    budgeter.cancel();
    state.budgetKey = '';
    if (status.classList.contains('error')) panel.dataset.state = 'error';
    else {
      clearMarks('budget');
      state.budget = null;
      status.textContent = HINT;
      panel.dataset.state = 'idle';
      for (const id of ['budget-components', 'budget-synthesis', 'budget-exact-out', 'budget-mc-out']) fill($(id));
      draw.clear($('budget-bars'));
    }
    return;
  }
  const key = JSON.stringify(req);
  if (key === state.budgetKey) {
    if (panel.dataset.state === 'pending') panel.dataset.state = budgeter.busy ? 'running' : state.budget ? 'drawn' : 'idle';
    return;
  }
  state.budgetKey = key;
  const run = ++budgetRuns;
  panel.dataset.state = 'running';
  status.classList.remove('error');
  status.textContent = 'computing the budget in the worker…';
  const t0 = performance.now();
  budgeter
    .run(req)
    .then((res) => {
      if (run !== budgetRuns) return;
      state.budget = res;
      status.textContent = `computed in ${Math.round(performance.now() - t0)} ms${outsideLimitsNote(res)}`;
      render(res);
      panel.dataset.state = 'drawn';
    })
    .catch((err) => {
      if (err && err.cancelled) return;
      if (run !== budgetRuns) return;
      state.budgetKey = '';
      panel.dataset.state = 'error';
      reportError(err, 'budget', status);
    });
}

const mark = (ok) => (ok == null ? '—' : ok ? 'yes' : 'no');

function renderComponents(res) {
  const rows = res.components.map((c) => [
    { text: `δ${U.symbol(c.name)}`, th: true },
    { text: small(c.name, c.worst), id: `budget-worst-${c.name}`, class: 'value' },
    { text: small(c.name, c.statistical), id: `budget-stat-${c.name}`, class: 'value' },
    { text: c.spec == null ? 'free' : `±${small(c.name, c.spec)}` },
    { text: c.spec == null ? '—' : `${mark(c.holds)} / ${mark(c.holdsStatistical)}`, id: `budget-holds-${c.name}`, class: c.holds === false ? 'bad' : c.holds ? 'ok' : '' },
    { text: c.dominant ? labelOf(c.dominant) : '—', id: `budget-dominant-${c.name}` },
  ]);
  const s = res.statistical;
  fill($('budget-components'), table({
    head: ['', 'worst case', `statistical (${fmt(s.coverage, { digits: 3 })}σ)`, 'spec', 'holds (worst / stat.)', 'dominant source'],
    rows,
    className: 'grid',
    caption: 'Pose error of every source together',
  }));
}

function renderSynthesis(res) {
  const syn = res.synthesis;
  if (!syn) {
    const why = res.poseSpec ? 'Mark groups free to size their tolerances to the spec.' : 'Give a spec in the Specification panel and mark groups free to size their tolerances.';
    fill($('budget-synthesis'), h('p', { class: 'hint', text: why }));
    return;
  }
  const kind = (name) => groups().find((g) => g.name === name)?.kind ?? 'none';
  const tolText = (t) => [...new Set(t.tolerance.map((x) => small(kind(t.name), x)))].join(', ');
  const scaleRows = [['worst case', syn.worstCase], ['statistical', syn.statistical]].map(([what, s], k) => [
    { text: what, th: true },
    { text: s.scale == null ? 'unbounded' : fmt(s.scale, { digits: 4 }), id: `budget-scale-${k}`, class: 'value' },
    { text: s.feasible ? (s.binding ? `δ${U.symbol(s.binding)}` : '—') : 'infeasible: the fixed groups alone exceed the spec', class: s.feasible ? '' : 'bad' },
  ]);
  const freeRows = syn.free.map((name) => {
    const t = (s) => s.tolerances.find((x) => x.name === name);
    const w = t(syn.worstCase);
    const st = t(syn.statistical);
    return [{ text: labelOf(name), th: true }, { text: w ? tolText(w) : '—', id: `budget-synth-${groups().findIndex((g) => g.name === name)}` }, st ? tolText(st) : '—'];
  });
  fill($('budget-synthesis'),
    h('h3', {}, 'Synthesis ', h('small', { text: '(the free tolerances × s fit the spec, first order)' })),
    table({ head: ['stacking', 'scale s', 'binding'], rows: scaleRows, className: 'grid' }),
    table({ head: ['free group', 'worst case', 'statistical'], rows: freeRows, className: 'grid', caption: 'Sized tolerances' }));
}

function renderExact(res) {
  const e = res.exact;
  if (!e || !e.length) {
    fill($('budget-exact-out'));
    return;
  }
  const rows = e.map((c) => [
    { text: `δ${U.symbol(c.component)}`, th: true },
    small(c.component, c.linear),
    c.exact == null ? 'did not solve' : small(c.component, c.exact),
    c.ratio == null ? '—' : fmt(c.ratio, { digits: 4 }),
    { text: mark(c.holds), id: `budget-exact-${c.component}`, class: c.holds === false ? 'bad' : c.holds ? 'ok' : '' },
  ]);
  const at = res.synthesis ? 'the worst-case synthesis\u2019s tolerances' : 'these tolerances';
  fill($('budget-exact-out'),
    h('h3', {}, 'Exact check ', h('small', { text: `(the built machine at the first-order worst vertex, ${at})` })),
    table({ head: ['', 'linear', 'exact', 'exact / linear', 'within spec'], rows, className: 'grid' }));
}

function renderMonteCarlo(res) {
  const mc = res.monteCarlo;
  if (!mc) {
    fill($('budget-mc-out'));
    return;
  }
  const rows = mc.components.map((c) => [
    { text: `δ${U.symbol(c.name)}`, th: true },
    small(c.name, c.mean), small(c.name, c.std), { text: small(c.name, c.q99), id: `budget-mc-q99-${c.name}` },
    c.outside == null ? '—' : `${fmt(100 * c.outside, { digits: 3 })} %`,
  ]);
  fill($('budget-mc-out'),
    h('h3', {}, 'Monte-Carlo ', h('small', { text: '(every source in its box, the built machine solved exactly)' })),
    table({
      head: ['', 'mean', 'std', '99 %', 'outside the spec'],
      rows,
      className: 'grid',
      caption: `${mc.samples} samples, ${mc.distribution}, seed ${mc.seed}${mc.failedSolves ? `, ${mc.failedSolves} failed solves` : ''}`,
    }));
}

let componentChosen = false; // whether the user picked the chart's component

function render(res) {
  renderComponents(res);
  renderSynthesis(res);
  renderExact(res);
  renderMonteCarlo(res);
  if (!componentChosen) {
    const first = res.components.find((c) => c.spec != null)?.name ?? res.mode[0];
    $('budget-component').value = first;
    controls.markDefault('budget-component');
  }
  drawBars();
}

/** The user chose the chart's component: keep it. */
export function chooseComponent() {
  componentChosen = true;
  controls.markChosen('budget-component');
  drawBars();
}

/** Draw the chosen component's ranked contributions of the last budget. */
export function drawBars() {
  const canvas = $('budget-bars');
  if (!state.budget) return;
  try {
    draw.budgetBars(canvas, state.budget, { component: $('budget-component').value });
    canvas.dataset.drawn = 'bars';
  } catch (err) {
    $('budget-status').textContent = `could not draw the bar chart: ${describe(err).message}`;
    $('budget-status').classList.add('error');
  }
}

/** The panel's part of a link (SI), or null while no tolerance is typed. */
export function budgetLinkPart() {
  const r = new Reader();
  const { tolerances, free } = readTolerances(r);
  if (!tolerances.length || r.problems.length) return null;
  const out = { tolerances, exact: $('budget-exact').checked, monteCarlo: $('budget-mc').checked, component: $('budget-component').value };
  if (free.length) out.free = free;
  return out;
}

/** Fill the panel from a link's part (the core validates the values when it computes). */
export function applyBudgetLink(part) {
  groups().forEach((g, i) => {
    $(`budget-tol-${i}`).value = '';
    $(`budget-free-${i}`).checked = false;
  });
  if (!part || typeof part !== 'object') {
    componentChosen = false;
    return;
  }
  const index = (name) => groups().findIndex((g) => g.name === name);
  if (Array.isArray(part.tolerances)) {
    for (const t of part.tolerances) {
      const i = index(t?.name);
      if (i >= 0 && typeof t.tolerance === 'number' && Number.isFinite(t.tolerance)) setField(`budget-tol-${i}`, kindOf(groups()[i]), t.tolerance);
    }
  }
  if (Array.isArray(part.free)) for (const name of part.free) if (index(name) >= 0) $(`budget-free-${index(name)}`).checked = true;
  if (typeof part.exact === 'boolean') $('budget-exact').checked = part.exact;
  if (typeof part.monteCarlo === 'boolean') $('budget-mc').checked = part.monteCarlo;
  if (U.variableNames().includes(part.component)) {
    $('budget-component').value = part.component;
    chooseComponent();
  }
  state.budgetKey = '';
}
