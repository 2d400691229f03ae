//! The form: reads the analysis inputs (display units → SI through
//! units.js) into a request, fills the fields back from the core's
//! answers, labels them by the mode, and lists the core's modes.

import { h, fill, byId as $, table } from './dom.js';
import { call, facts } from './core.js';
import { clearMarks, markElement } from './marks.js';
import * as U from './units.js';
import * as controls from './controls.js';

/** The page's start: mode Zαβ at z = 200 mm, a 10 N downward load. */
export const HOME = { mode: ['z', 'alpha', 'beta'], inputs: [0.2, 0, 0], wrench: [0, 0, -10, 0, 0, 0] };

const isNum = (x) => typeof x === 'number' && Number.isFinite(x);
const WRENCH_KINDS = ['force', 'force', 'force', 'moment', 'moment', 'moment'];

/** Reads form fields in display units and returns SI; collects problems. */
export class Reader {
  constructor() {
    this.problems = [];
  }

  raw(id) {
    const el = $(id);
    if (el.validity && el.validity.badInput) {
      this.problems.push({ el, message: 'not a number' });
      return NaN;
    }
    const s = el.value.trim();
    if (s === '') return null;
    const v = Number(s);
    if (!Number.isFinite(v)) this.problems.push({ el, message: 'not a number' });
    return v;
  }

  /** A required number, converted from display units of `kind` to SI. */
  need(id, kind = 'none') {
    $(id).dataset.kind = kind;
    const v = this.raw(id);
    if (v === null) {
      this.problems.push({ el: $(id), message: 'required' });
      return NaN;
    }
    return U.fromDisplay(kind, v);
  }

  /** An optional number (null when empty). */
  opt(id, kind = 'none') {
    $(id).dataset.kind = kind;
    const v = this.raw(id);
    return v === null ? null : U.fromDisplay(kind, v);
  }

  /** A group of optional fields: null when all are empty, else empty → 0. */
  group(ids, kinds) {
    const values = ids.map((id, i) => this.opt(id, kinds[i]));
    if (values.every((v) => v === null)) return null;
    return values.map((v) => (v === null ? 0 : v));
  }

  int(id) {
    const v = this.raw(id);
    if (v === null) {
      this.problems.push({ el: $(id), message: 'required' });
      return NaN;
    }
    return v;
  }

  report(scope) {
    for (const { el, message } of this.problems) markElement(el, message, scope);
  }
}

/**
 * Read a request with `read(reader)` after clearing the marks of `scope`
 * and the error look of `status`. Fields that need a number are marked and
 * `complaint` goes to `status`; then, or when `read` has no request, null.
 * When every field has its number, a `complaint` left in `status` goes:
 * a caller whose request is the last one returns without writing `status`.
 */
export function readForm(scope, read, status, complaint) {
  clearMarks(scope);
  status.classList.remove('error');
  const r = new Reader();
  const req = read(r);
  if (!r.problems.length && status.textContent === complaint) status.textContent = '';
  if (req == null || !r.problems.length) return req;
  r.report(scope);
  status.textContent = complaint;
  status.classList.add('error');
  return null;
}

/** The mode the form shows. */
export function currentMode() {
  const v = $('mode').value;
  return v ? v.split(',') : HOME.mode;
}

function readGeometry(r) {
  const g = {
    a: r.need('geo-a', 'length'),
    legAngles: [0, 1, 2].map((i) => r.need(`geo-leg-${i}`, 'angle')),
    h: r.need('geo-h', 'length'),
  };
  if (!$('geo-branch-same').checked) g.branchAngles = [0, 1, 2].map((i) => r.need(`geo-branch-${i}`, 'angle'));
  return g;
}

function readLimits(r) {
  const limits = {
    stroke: [r.need('lim-stroke-0', 'length'), r.need('lim-stroke-1', 'length')],
    branchLength: [r.need('lim-b-0', 'length'), r.opt('lim-b-1', 'length')],
  };
  const tilt = r.opt('lim-tilt', 'angle');
  if (tilt !== null) limits.maxTilt = tilt;
  return limits;
}

/** Tolerances; an all-empty group is left to the core's default. */
function readTolerances(r, mode) {
  const out = {};
  const same = $('tol-same').checked;
  const ids = same ? ['tol-q-0'] : ['tol-q-0', 'tol-q-1', 'tol-q-2'];
  const tq = ids.map((id) => r.opt(id, 'length'));
  if (tq.some((v) => v !== null)) {
    const t = ids.map((id, i) => (tq[i] === null ? r.need(id, 'length') : tq[i]));
    out.actuatorTolerance = same ? [t[0], t[0], t[0]] : t;
  }
  const tx = [0, 1, 2].map((i) => r.opt(`tol-x-${i}`, mode[i]));
  if (tx.some((v) => v !== null)) {
    out.poseTolerance = tx.map((v, i) => (v === null ? r.need(`tol-x-${i}`, mode[i]) : v));
  }
  return out;
}

/** The analysis request the form holds (SI). */
export function readAnalysisRequest(r) {
  const mode = currentMode();
  const task = {
    mode,
    inputs: [0, 1, 2].map((i) => r.need(`input-${i}`, mode[i])),
    modeMatrix: $('mode-matrix').value,
    ...readTolerances(r, mode),
  };
  if ($('branch').value) task.branch = $('branch').value;
  const wrench = r.group([0, 1, 2, 3, 4, 5].map((i) => `wrench-${i}`), WRENCH_KINDS);
  if (wrench) task.wrench = wrench;
  const rates = r.group([0, 1, 2].map((i) => `rate-${i}`), mode);
  if (rates) task.inputRates = rates;
  const acc = r.group([0, 1, 2].map((i) => `acc-${i}`), mode);
  if (acc) task.inputAccelerations = acc;
  const rank = r.opt('rank-tol');
  if (rank !== null) task.rankTolerance = rank;
  return { geometry: readGeometry(r), limits: readLimits(r), task: { analysis: task } };
}

/**
 * The analysis part of the form for a sweep or trajectory request, or
 * null while the form holds no valid analysis (the analysis marks it).
 */
export function readBase() {
  const r = new Reader();
  const req = readAnalysisRequest(r);
  return r.problems.length ? null : req;
}

/** A number for an input field: display units, 12 significant digits. */
export function fieldText(kind, si) {
  if (!isNum(si)) return '';
  return String(Number(U.toDisplay(kind, si).toPrecision(12)));
}

/** Set field `id` to the SI value `si` of unit `kind`, in display units. */
export function setField(id, kind, si) {
  $(id).dataset.kind = kind;
  $(id).value = fieldText(kind, si);
}

/** Fill the robot's fields (geometry and limits) from the core's echo of a robot (SI). */
export function fillGeometry(robot) {
  setField('geo-a', 'length', robot.a);
  setField('geo-h', 'length', robot.h);
  robot.legAngles.forEach((v, i) => setField(`geo-leg-${i}`, 'angle', v));
  robot.branchAngles.forEach((v, i) => setField(`geo-branch-${i}`, 'angle', v));
  const same = robot.branchAngles.every((v, i) => v === robot.legAngles[i]);
  $('geo-branch-same').checked = same;
  syncBranchAngles();
  setField('lim-stroke-0', 'length', robot.stroke[0]);
  setField('lim-stroke-1', 'length', robot.stroke[1]);
  setField('lim-b-0', 'length', robot.branchLength[0]);
  setField('lim-b-1', 'length', robot.branchLength[1]);
  setField('lim-tilt', 'angle', robot.maxTilt);
}

/** Enable the branch angles unless "same as the legs" is checked. */
export function syncBranchAngles() {
  const same = $('geo-branch-same').checked;
  for (let i = 0; i < 3; i++) $(`geo-branch-${i}`).disabled = same;
  $('branch-angles').classList.toggle('disabled', same);
}

/** Show the per-leg tolerances unless "one for all" is checked. */
export function syncTolSame() {
  const same = $('tol-same').checked;
  for (const el of document.querySelectorAll('.per-leg')) el.hidden = same;
}

/** Label the input, tolerance, rate and trajectory fields with the mode's variables. */
export function labelMode(mode) {
  const label = (el, text, unit) => fill(el, text, ' ', h('small', { text: unit }));
  mode.forEach((v, i) => {
    const s = U.symbol(v);
    const unit = U.unitOf(v).unit;
    label($(`input-label-${i}`), s, unit);
    label($(`tol-x-label-${i}`), `δ${s}`, unit);
    label($(`rate-label-${i}`), `${s}\u0307`, `${unit}/s`);
    label($(`acc-label-${i}`), `${s}\u0308`, `${unit}/s²`);
    for (const el of document.querySelectorAll(`.traj-var-${i}`)) label(el, s, unit);
  });
}

/** Put a mode's variables in the mode select, adding it if it is not listed. */
function selectMode(mode) {
  const value = mode.join(',');
  const sel = $('mode');
  if (![...sel.options].some((o) => o.value === value)) {
    sel.append(h('option', { value, text: mode.map(U.symbol).join('') }));
  }
  sel.value = value;
}

/** Show the tolerances the core used in fields left empty. */
export function fillEmptyTolerances(res) {
  const tq = res.sensitivity.direct?.actuatorTolerance;
  const ids = (p) => [0, 1, 2].map((i) => `${p}-${i}`);
  if (tq && ids('tol-q').every((id) => $(id).value === '')) {
    tq.forEach((v, i) => setField(`tol-q-${i}`, 'length', v));
    controls.markDefault(ids('tol-q'));
  }
  const tx = res.sensitivity.inverse.poseTolerance;
  if (ids('tol-x').every((id) => $(id).value === '')) {
    tx.forEach((v, i) => setField(`tol-x-${i}`, res.mode[i], v));
    controls.markDefault(ids('tol-x'));
  }
}

/** Fill the whole form from an analysis result (the core's echo) and its request. */
export function fillFromAnalysis(res, req) {
  const task = req.task.analysis;
  fillGeometry(res.robot);
  selectMode(res.mode);
  res.inputs.forEach((v, i) => setField(`input-${i}`, res.mode[i], v));
  $('mode-matrix').value = res.jacobians.mode.kind;
  const tq = res.sensitivity.direct?.actuatorTolerance ?? task.actuatorTolerance;
  if (Array.isArray(tq)) {
    $('tol-same').checked = tq.every((v) => v === tq[0]);
    tq.forEach((v, i) => setField(`tol-q-${i}`, 'length', v));
    syncTolSame();
  }
  res.sensitivity.inverse.poseTolerance.forEach((v, i) => setField(`tol-x-${i}`, res.mode[i], v));
  for (let i = 0; i < 6; i++) setField(`wrench-${i}`, WRENCH_KINDS[i], res.statics?.wrench?.[i]);
  for (let i = 0; i < 3; i++) {
    setField(`rate-${i}`, res.mode[i], res.velocity?.inputRates?.[i]);
    setField(`acc-${i}`, res.mode[i], res.acceleration?.inputAccelerations?.[i]);
  }
  $('rank-tol').value = isNum(task.rankTolerance) ? String(res.singularity.rankTolerance) : '';
  updateBranches(res, typeof task.branch === 'string' ? res.solutions[res.chosen]?.branch : '');
}

/** List the analysis's solutions in the branch select, keeping `keep` if listed. */
export function updateBranches(res, keep) {
  const sel = $('branch');
  const current = keep ?? sel.value;
  const chosen = res.solutions[res.chosen];
  const options = [['', `default (${chosen ? chosen.branch : '—'})`]];
  for (const s of res.solutions) options.push([s.branch, `${s.branch}${s.inWorkspace ? '' : ' (outside limits)'}`]);
  // Options are always new nodes (dom.js): only when they differ, not on every keystroke.
  const same = sel.options.length === options.length && options.every(([value, text], i) => sel.options[i].value === value && sel.options[i].text === text);
  if (!same) fill(sel, options.map(([value, text]) => h('option', { value, text })));
  sel.value = res.solutions.some((s) => s.branch === current) ? current : '';
}

/**
 * Offer branch `name` in the branch select before an analysis has listed
 * it (a link's branch): true if the core names such a branch
 * (describe.branches: a named one, or the numbered prefix and a number).
 * The analysis after it says whether the pose has that solution.
 */
export function offerBranch(name) {
  const { named, numberedPrefix } = facts().branches;
  const known = named.includes(name) || new RegExp(`^${numberedPrefix}[1-9][0-9]*$`).test(name);
  if (!known) return false;
  const sel = $('branch');
  if (![...sel.options].some((o) => o.value === name)) sel.append(h('option', { value: name, text: name }));
  return true;
}

/** Ask the core for the modes of a robot; list them in the select and the table. */
export function loadModes(geometry, limits) {
  const modes = call({ geometry, limits, task: { modes: {} } }, 'modes');
  const sel = $('mode');
  const current = sel.value;
  fill(sel, modes.modes.map((m) => h('option', {
    value: m.variables.join(','),
    text: `${m.name}${m.feasible ? '' : ' (infeasible)'}`,
    disabled: !m.feasible,
    title: m.reason,
  })));
  if (current) sel.value = current;
  fill($('modes-out'), table({
    head: ['mode', 'inputs', 'feasible', 'rank of the 9×9 system', 'why'],
    rows: modes.modes.map((m) => [{ text: m.name, th: true }, m.variables.map(U.symbol).join(', '), { text: m.feasible ? 'yes' : 'no', class: m.feasible ? 'ok' : 'bad' }, String(m.rank), m.reason]),
    className: 'grid',
  }));
  return modes;
}
