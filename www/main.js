//! The page: reads the form, sends requests to the wasm core, shows the
//! results, and keeps the state in the URL hash. No numerics live here:
//! every number shown comes from the core, converted to mm and degrees by
//! units.js; drawing goes through draw.js.

import init, * as wasm from './pkg/psp3.js';
import * as draw from './draw.js';
import { h, fill, byId as $, table, download, copyText, whenVisible } from './dom.js';
import { CoreError, describe } from './errors.js';
import * as U from './units.js';

// ---------------------------------------------------------------- state --

const state = {
  modes: null, // ModesResult
  analysis: null, // last AnalysisResult
  analysisRequest: null,
  sweep: null, // last SweepResult
  sweepKey: '', // JSON of the request the sweep (running or done) answers
  sweepFrame: null,
  lastSweepMs: null, // how long the last sweep took, for the typing debounce
  trajectory: null,
  trajectoryKey: '',
  embed: false,
  booted: false,
};

const HOME = { mode: ['z', 'alpha', 'beta'], inputs: [0.2, 0, 0], wrench: [0, 0, -10, 0, 0, 0] };
const MAP_FIELDS = [
  'det', 'directMax0', 'directMax1', 'directMax2', 'planarNorm', 'directVolume',
  'inverseMax0', 'inverseMax1', 'inverseMax2', 'inverseVolume',
];
const STATUS_TEXT = [
  'reachable',
  'reachable, at a singularity of the mode (IKS)',
  'no inverse-position solution',
  'outside the actuator stroke',
  'outside the branch-length range',
  'outside the spherical-joint cone',
  'reachable, at a direct singularity',
];

// ------------------------------------------------------------ core calls --


function plain(value) {
  return value instanceof Map ? Object.fromEntries(value) : value;
}

/** Run one request through the core and return the `kind` part of the answer. */
function call(request, kind) {
  let response;
  try {
    response = plain(wasm.run(request));
  } catch (err) {
    throw new CoreError(describe(err));
  }
  if (!response || typeof response !== 'object' || !(kind in response)) {
    throw new CoreError({ field: '', message: `the core answered without a “${kind}” result` });
  }
  return response[kind];
}

const isNum = (x) => typeof x === 'number' && Number.isFinite(x);

// ---------------------------------------------------------- field errors --

const marks = []; // {scope, el, note}

function clearMarks(scope) {
  for (let i = marks.length - 1; i >= 0; i--) {
    const m = marks[i];
    if (scope && m.scope !== scope) continue;
    m.el.removeAttribute('aria-invalid');
    m.el.classList.remove('invalid');
    m.note.remove();
    marks.splice(i, 1);
  }
}

function normalizePath(path) {
  return String(path || '').replace(/\.(\d+)(?=\.|\[|$)/g, '[$1]');
}

/** Map paths of sweep and trajectory requests onto the analysis form. */
function translatePath(path, scope) {
  const shared = /^task\.(sweep|trajectory)\.(mode|branch|modeMatrix|actuatorTolerance|poseTolerance)(.*)$/;
  const m = path.match(shared);
  if (m) return `task.analysis.${m[2]}${m[3]}`;
  if (scope === 'sweep' && path.startsWith('task.sweep.fixedValue')) {
    return `task.analysis.inputs[${Number($('map-fixed').value) || 0}]`;
  }
  return path;
}

function pathMatches(pattern, path) {
  const a = pattern.split('.');
  const b = path.split('.');
  return a.length === b.length && a.every((seg, i) => seg === b[i] || (seg.startsWith('*') && seg.slice(1) === b[i].replace(/^[^[]*/, '')));
}

/** The form elements a core error path names (exact, wildcard, then prefix). */
function elementsFor(path) {
  const all = [...document.querySelectorAll('[data-path]')];
  // Never widen to a whole section ("task.analysis", "geometry"): that would
  // mark every field.
  const depth = (q) => q.split(/\.|\[/).length;
  const minDepth = path.startsWith('task.') ? 3 : 2;
  let p = path;
  for (let tries = 0; p && depth(p) >= minDepth && tries < 4; tries++) {
    let found = all.filter((el) => pathMatches(el.dataset.path, p));
    if (!found.length) found = all.filter((el) => el.dataset.path.startsWith(`${p}[`) || el.dataset.path.startsWith(`${p}.`));
    if (found.length) return found;
    p = p.replace(/(\[\d+\]|\.[^.[]*)$/, '');
  }
  return [];
}

/** Show `message` at the field(s) `path` names; returns whether any was found. */
function markField(path, message, scope) {
  const els = elementsFor(translatePath(normalizePath(path), scope)).map((el) => {
    // A per-leg tolerance hidden behind "one for all" reports on the shared field.
    if (el.closest('[hidden]') && el.id.startsWith('tol-q-')) return $('tol-q-0');
    return el;
  });
  const unique = [...new Set(els)];
  for (const el of unique) {
    const details = el.closest('details');
    if (details) details.open = true;
    el.setAttribute('aria-invalid', 'true');
    el.classList.add('invalid');
    const note = h('span', { class: 'field-error', text: message });
    el.after(note);
    marks.push({ scope, el, note });
  }
  return unique.length > 0;
}

/** Report a core error: at its field, and in words in `statusEl`. */
function reportError(err, scope, statusEl) {
  const { field, message } = describe(err);
  clearMarks(scope);
  markField(field, message, scope);
  statusEl.textContent = field ? `${field}: ${message}` : message;
  statusEl.classList.add('error');
}

function showNotice(text) {
  $('notice-text').textContent = text;
  $('notice').hidden = false;
}

// ------------------------------------------------------------ form: read --

/** Reads form fields in display units and returns SI; collects problems. */
class Reader {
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
    const v = this.raw(id);
    if (v === null) {
      this.problems.push({ el: $(id), message: 'required' });
      return NaN;
    }
    return U.fromDisplay(kind, v);
  }

  /** An optional number (null when empty). */
  opt(id, kind = 'none') {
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
    for (const { el, message } of this.problems) {
      el.setAttribute('aria-invalid', 'true');
      el.classList.add('invalid');
      const note = h('span', { class: 'field-error', text: message });
      el.after(note);
      marks.push({ scope, el, note });
    }
  }
}

/**
 * Read a request with `read(reader)` after clearing the marks of `scope`
 * and the error look of `status`. Fields that need a number are marked and
 * `complaint` goes to `status`; then, or when `read` has no request, null.
 */
function readForm(scope, read, status, complaint) {
  clearMarks(scope);
  status.classList.remove('error');
  const r = new Reader();
  const req = read(r);
  if (req == null || !r.problems.length) return req;
  r.report(scope);
  status.textContent = complaint;
  status.classList.add('error');
  return null;
}

function currentMode() {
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

/** Show the tolerances the core used in fields left empty. */
function fillEmptyTolerances(res) {
  const tq = res.sensitivity.direct?.actuatorTolerance;
  if (tq && [0, 1, 2].every((i) => $(`tol-q-${i}`).value === '')) tq.forEach((v, i) => setField(`tol-q-${i}`, 'length', v));
  const tx = res.sensitivity.inverse.poseTolerance;
  if ([0, 1, 2].every((i) => $(`tol-x-${i}`).value === '')) tx.forEach((v, i) => setField(`tol-x-${i}`, res.mode[i], v));
}

function readAnalysisRequest(r) {
  const mode = currentMode();
  const task = {
    mode,
    inputs: [0, 1, 2].map((i) => r.need(`input-${i}`, mode[i])),
    modeMatrix: $('mode-matrix').value,
    ...readTolerances(r, mode),
  };
  if ($('branch').value) task.branch = $('branch').value;
  const wrench = r.group([0, 1, 2, 3, 4, 5].map((i) => `wrench-${i}`), ['force', 'force', 'force', 'moment', 'moment', 'moment']);
  if (wrench) task.wrench = wrench;
  const rates = r.group([0, 1, 2].map((i) => `rate-${i}`), mode);
  if (rates) task.inputRates = rates;
  const acc = r.group([0, 1, 2].map((i) => `acc-${i}`), mode);
  if (acc) task.inputAccelerations = acc;
  const rank = r.opt('rank-tol');
  if (rank !== null) task.rankTolerance = rank;
  return { geometry: readGeometry(r), limits: readLimits(r), task: { analysis: task } };
}

// ------------------------------------------------------------ form: fill --

/** A number for an input field: display units, 12 significant digits. */
function fieldText(kind, si) {
  if (!isNum(si)) return '';
  return String(Number(U.toDisplay(kind, si).toPrecision(12)));
}

function setField(id, kind, si) {
  $(id).value = fieldText(kind, si);
}

function fillGeometry(robot) {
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

function syncBranchAngles() {
  const same = $('geo-branch-same').checked;
  for (let i = 0; i < 3; i++) $(`geo-branch-${i}`).disabled = same;
  $('branch-angles').classList.toggle('disabled', same);
}

function syncTolSame() {
  const same = $('tol-same').checked;
  for (const el of document.querySelectorAll('.per-leg')) el.hidden = same;
}

/** Label the input, tolerance and rate fields with the mode's variables. */
function labelMode(mode) {
  const label = (id, text, unit) => fill($(id), text, ' ', h('small', { text: unit }));
  mode.forEach((v, i) => {
    const s = U.symbol(v);
    const unit = U.unitOf(v).unit;
    label(`input-label-${i}`, s, unit);
    label(`tol-x-label-${i}`, `δ${s}`, unit);
    label(`rate-label-${i}`, `${s}\u0307`, `${unit}/s`);
    label(`acc-label-${i}`, `${s}\u0308`, `${unit}/s²`);
    for (const el of document.querySelectorAll(`.traj-var-${i}`)) label2(el, s, unit);
  });
  function label2(el, s, unit) {
    fill(el, s, ' ', h('small', { text: unit }));
  }
  const opts = [...$('map-field').options];
  opts.forEach((o) => {
    const k = Number(o.value.slice(-1));
    if (o.value.startsWith('directMax')) o.textContent = `direct max error δ${U.symbol(mode[k])}`;
    if (o.value.startsWith('inverseMax')) o.textContent = `inverse max error δq${k + 1}`;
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
  labelMode(mode);
}

/** Fill the whole form from an analysis result (the core's echo) and its request. */
function fillFromAnalysis(res, req) {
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
  const kinds = ['force', 'force', 'force', 'moment', 'moment', 'moment'];
  for (let i = 0; i < 6; i++) setField(`wrench-${i}`, kinds[i], res.statics?.wrench?.[i]);
  for (let i = 0; i < 3; i++) {
    setField(`rate-${i}`, res.mode[i], res.velocity?.inputRates?.[i]);
    setField(`acc-${i}`, res.mode[i], res.acceleration?.inputAccelerations?.[i]);
  }
  $('rank-tol').value = isNum(task.rankTolerance) ? String(res.singularity.rankTolerance) : '';
  updateBranches(res, typeof task.branch === 'string' ? res.solutions[res.chosen]?.branch : '');
}

function updateBranches(res, keep) {
  const sel = $('branch');
  const current = keep ?? sel.value;
  const chosen = res.solutions[res.chosen];
  const options = [h('option', { value: '', text: `default (${chosen ? chosen.branch : '—'})` })];
  for (const s of res.solutions) {
    options.push(h('option', { value: s.branch, text: `${s.branch}${s.inWorkspace ? '' : ' (outside limits)'}` }));
  }
  fill(sel, options);
  sel.value = res.solutions.some((s) => s.branch === current) ? current : '';
}

// --------------------------------------------------------------- results --

const fmt = U.fmt;
const TWIST = ['vx', 'vy', 'vz', 'ωx', 'ωy', 'ωz'];
const TWIST_KIND = ['length', 'length', 'length', 'angle', 'angle', 'angle'];
const QDOT = ['q̇₁', 'q̇₂', 'q̇₃'];

function cell(text, extra = {}) {
  return { text, ...extra };
}

function kv(rows, className = 'kv') {
  return table({ rows: rows.map(([k, v, unit, extra]) => [cell(k, { th: true }), cell(v, extra), cell(unit ?? '', { class: 'unit' })]), className });
}

function renderPose(res) {
  const conf = res.solutions[res.chosen];
  const rows = U.VARIABLES.map((v) => {
    const parasitic = !res.mode.includes(v);
    return [
      cell(U.symbol(v), { th: true, class: parasitic ? 'parasitic' : '' }),
      cell(U.show(v, conf.pose[v], { zero: 1e-9 }), { id: `pose-${v}`, class: parasitic ? 'parasitic' : '' }),
      cell(U.unitOf(v).unit, { class: 'unit' }),
      cell(parasitic ? 'parasitic' : 'input', { class: 'role' }),
    ];
  });
  fill($('pose-out'), table({ rows, className: 'kv' }));
}

function renderLegs(res) {
  const conf = res.solutions[res.chosen];
  const rows = [0, 1, 2].map((i) => [
    cell(`leg ${i + 1}`, { th: true }),
    cell(U.show('length', conf.q[i]), { id: `q-${i + 1}` }),
    cell(U.show('length', conf.b[i]), { id: `b-${i + 1}` }),
  ]);
  fill($('legs-out'), table({ head: ['', 'q (mm)', 'b (mm)'], rows, className: 'grid' }));
  const info = [
    h('p', { class: conf.inWorkspace ? 'ok' : 'bad', text: conf.inWorkspace ? 'Inside the workspace limits.' : 'Outside the workspace limits:' }),
  ];
  if (conf.violations.length) {
    info.push(h('ul', {}, conf.violations.map((v) => h('li', {
      text: `${v.limit} of leg ${v.leg}: ${U.show(v.limit === 'tilt' ? 'angle' : 'length', v.value)} (allowed ${U.show(v.limit === 'tilt' ? 'angle' : 'length', v.min)} … ${U.show(v.limit === 'tilt' ? 'angle' : 'length', v.max)})`,
    }))));
  }
  info.push(h('p', { class: 'hint', text: `branch ${conf.branch}, loop residual ${fmt(conf.residual, { digits: 3, zero: 0 })} m, ${conf.iterations} Newton iterations` }));
  fill($('workspace-out'), info);
}

const SINGULAR_TEXT = {
  inverseKinematic: 'inverse-kinematic (det Jac = 0)',
  direct: 'direct (rank JMS < 3)',
  constraint: 'constraint (rank Jc < 3)',
  modeIks: 'inverse-kinematic singularity of the mode (det of the mode matrix = 0)',
};

function renderSingularity(res) {
  const s = res.singularity;
  fill($('singularity-out'), kv([
    ['det of the mode matrix', fmt(s.detMode), '', { id: 'det-mode' }],
    ['cond of the mode matrix', s.condMode == null ? '∞ (singular)' : fmt(s.condMode), ''],
    ['σ_min of the mode matrix', fmt(s.sigmaMinMode), ''],
    ['det Jac', fmt(s.detJac), ''],
    ['rank JMS', String(s.rankJms), ''],
    ['rank Jc', String(s.rankJc), ''],
    ['det JFIJM', fmt(s.detJfijm), ''],
    ['cond JFIJM', s.condJfijm == null ? '∞ (singular)' : fmt(s.condJfijm), ''],
    ['σ_min JFIJM', fmt(s.sigmaMinJfijm), ''],
    ['rank tolerance', fmt(s.rankTolerance), 'relative'],
  ]));
  const warn = $('singular-warning');
  warn.className = 'warning';
  if (s.singular.length) {
    warn.classList.add('danger');
    fill(warn, h('strong', { text: 'Singular configuration: ' }), s.singular.map((k) => SINGULAR_TEXT[k] ?? k).join('; '), '.');
    warn.hidden = false;
  } else if (s.nearSingular) {
    fill(warn, h('strong', { text: 'Near a singularity: ' }),
      `the mode matrix is close to singular (cond ${s.condMode == null ? '∞' : fmt(s.condMode, { digits: 3 })}, σ_min ${fmt(s.sigmaMinMode, { digits: 3 })}); small actuator errors cause large pose errors.`);
    warn.hidden = false;
  } else {
    warn.hidden = true;
    warn.replaceChildren();
  }
}

/** Unit and factor of the planar norm of `pair` (the core's planarPair: the two inputs other than z). */
function planarUnit(pair) {
  const k0 = U.kindOf(pair[0]);
  return k0 === U.kindOf(pair[1]) ? { kind: k0, unit: U.UNITS[k0].unit } : { kind: 'none', unit: 'SI (mixed m, rad)' };
}

function vertexTable(vertices, kinds, head) {
  const rows = vertices.map((p, i) => [cell(String(i + 1), { th: true }), ...p.map((x, k) => cell(U.show(kinds[k], x)))]);
  return h('details', { class: 'vertices' }, h('summary', { text: 'the 8 vertices of the error box' }), table({ head: ['', ...head], rows, className: 'grid' }));
}

function renderDirect(res) {
  const d = res.sensitivity.direct;
  const mode = res.mode;
  const out = $('direct-out');
  if (!d) {
    fill(out, h('p', { class: 'bad', id: 'direct-undefined', text: 'Undefined: the robot is at a direct singularity (the pose is not determined by the actuators).' }));
    return;
  }
  const pu = planarUnit(d.planarPair);
  const rows = [
    ['given δq₁, δq₂, δq₃', d.actuatorTolerance.map((t) => U.show('length', t)).join(', '), 'mm', { class: 'wrap' }],
    ...d.maxError.map((e, k) => [`max |δ${U.symbol(mode[k])}|`, U.show(mode[k], e), U.unitOf(mode[k]).unit, { id: `direct-max-${k}` }]),
    [`max planar norm (${U.symbol(d.planarPair[0])}, ${U.symbol(d.planarPair[1])})`, U.show(pu.kind, d.planarNorm), pu.unit, { id: 'direct-planar' }],
    ['error-box volume', fmt(d.volume * U.productFactor(mode)), U.productUnit(mode), { id: 'direct-volume' }],
    ['worst position error per unit ‖δq‖', fmt(d.ballPosition), 'mm/mm'],
    ['worst rotation error per unit ‖δq‖', fmt(d.ballRotation == null ? null : (d.ballRotation * U.UNITS.angle.factor) / U.UNITS.length.factor), '°/mm'],
  ];
  fill(out, kv(rows), vertexTable(d.vertices, mode, mode.map((v) => `δ${U.symbol(v)} (${U.unitOf(v).unit})`)));
}

function renderInverse(res) {
  const inv = res.sensitivity.inverse;
  const mode = res.mode;
  const rows = [[`given ${mode.map((v) => `δ${U.symbol(v)}`).join(', ')}`, inv.poseTolerance.map((t, k) => U.show(mode[k], t)).join(', '), mode.map((v) => U.unitOf(v).unit).join(', '), { class: 'wrap' }]];
  if (!inv.bounded) {
    rows.push(
      ...[0, 1, 2].map((i) => [`max |δq${i + 1}|`, 'unbounded', '', { id: `inverse-max-${i}`, class: 'bad' }]),
      ['error-box volume', 'unbounded', '', { class: 'bad' }],
    );
    fill($('inverse-out'), kv(rows), h('p', { class: 'bad', text: 'Unbounded: at an inverse-kinematic singularity of the mode the actuator errors are not bounded by the pose errors.' }));
    return;
  }
  rows.push(
    ...inv.maxActuatorError.map((e, i) => [`max |δq${i + 1}|`, U.show('length', e), 'mm', { id: `inverse-max-${i}` }]),
    ['error-box volume', fmt(inv.volume * U.UNITS.length.factor ** 3), 'mm³', { id: 'inverse-volume' }],
    ['worst ‖δq‖ per unit position error', fmt(inv.ballPosition), 'mm/mm'],
    ['worst ‖δq‖ per unit rotation error', fmt(inv.ballRotation == null ? null : (inv.ballRotation * U.UNITS.length.factor) / U.UNITS.angle.factor), 'mm/°'],
  );
  fill($('inverse-out'), kv(rows), inv.vertices ? vertexTable(inv.vertices, ['length', 'length', 'length'], ['δq₁ (mm)', 'δq₂ (mm)', 'δq₃ (mm)']) : null);
}

function renderMotion(res) {
  const st = res.statics;
  fill($('statics-out'), st
    ? table({
      head: ['statics', 'leg 1', 'leg 2', 'leg 3'],
      rows: [[cell('actuator force (N)', { th: true }), ...st.forces.map((f, i) => cell(fmt(f), { id: `force-${i + 1}` }))]],
      className: 'grid',
    })
    : h('p', { class: 'hint', text: 'Enter a wrench to get the actuator forces.' }));

  const series = (label, values, kinds, ids) => [cell(label, { th: true }), ...values.map((x, i) => cell(U.show(kinds[i], x), ids ? { id: `${ids}-${i}` } : {}))];
  const v = res.velocity;
  fill($('velocity-out'), v
    ? [
      table({ head: ['velocity', '1', '2', '3'], rows: [series('q̇ (mm/s)', v.qDot, ['length', 'length', 'length'], 'qdot'), series('ḃ (mm/s)', v.bDot, ['length', 'length', 'length'])], className: 'grid' }),
      table({ head: ['', ...TWIST], rows: [series('twist', v.twist, TWIST_KIND), series('pose rates', v.poseRates, U.VARIABLES)], className: 'grid' }),
      h('p', { class: 'hint', text: 'linear parts in mm/s, angular parts in °/s; pose rates are (ẋ, ẏ, ż, α̇, β̇, γ̇).' }),
    ]
    : h('p', { class: 'hint', text: 'Enter input rates to get the velocities.' }));
  const a = res.acceleration;
  fill($('acceleration-out'), a
    ? [
      table({ head: ['acceleration', '1', '2', '3'], rows: [series('q̈ (mm/s²)', a.qDdot, ['length', 'length', 'length']), series('b̈ (mm/s²)', a.bDdot, ['length', 'length', 'length'])], className: 'grid' }),
      table({ head: ['', 'ax', 'ay', 'az', 'ω̇x', 'ω̇y', 'ω̇z'], rows: [series('twist rate', a.twistDot, TWIST_KIND), series('pose acc.', a.poseAccelerations, U.VARIABLES)], className: 'grid' }),
    ]
    : null);
}

function renderSolutions(res) {
  const head = ['branch', ...U.VARIABLES.map((v) => `${U.symbol(v)} (${U.unitOf(v).unit})`), 'q₁', 'q₂', 'q₃', 'b₁', 'b₂', 'b₃', 'limits'];
  const rows = res.solutions.map((s, i) => [
    cell(`${s.branch}${i === res.chosen ? ' ◀' : ''}`, { th: true, class: i === res.chosen ? 'chosen' : '' }),
    ...U.VARIABLES.map((v) => cell(U.show(v, s.pose[v], { zero: 1e-9 }))),
    ...s.q.map((x) => cell(U.show('length', x))),
    ...s.b.map((x) => cell(U.show('length', x))),
    cell(s.inWorkspace ? 'ok' : s.violations.map((v) => `${v.limit} ${v.leg}`).join(', '), { class: s.inWorkspace ? 'ok' : 'bad' }),
  ]);
  fill($('solutions-out'), h('div', { class: 'scroll' }, table({ head, rows, className: 'grid' })), h('p', { class: 'hint', text: 'q and b in mm. ◀ marks the solution analysed; pick another in “Branch”.' }));
}

/** One matrix as a table with row/column labels and a copy button. */
function matrixFigure(name, description, m, rowNames, colNames) {
  const fig = h('figure', { class: 'matrix' });
  const caption = h('figcaption', {}, h('strong', { text: name }), ' ', h('span', { class: 'hint', text: description }));
  if (!m) {
    fill(fig, caption, h('p', { class: 'bad', text: 'undefined here (singular)' }));
    return fig;
  }
  const rows = m.map((r, i) => [cell(rowNames?.[i] ?? String(i + 1), { th: true }), ...r.map((x) => cell(fmt(x, { digits: 5, zero: 1e-12 }), { title: String(x) }))]);
  const tsv = m.map((r) => r.map((x) => String(x)).join('\t')).join('\n');
  const button = h('button', {
    type: 'button',
    class: 'copy secondary',
    text: 'copy',
    title: 'copy as tab-separated text (full precision, SI)',
    on: {
      click: async () => {
        const ok = await copyText(tsv);
        button.textContent = ok ? 'copied' : 'copy failed';
        setTimeout(() => (button.textContent = 'copy'), 1500);
      },
    },
  });
  button.dataset.tsv = tsv;
  fill(fig, h('div', { class: 'matrix-head' }, caption, button), h('div', { class: 'scroll' }, table({ head: ['', ...(colNames ?? m[0].map((_, j) => String(j + 1)))], rows, className: 'grid numbers' })));
  return fig;
}

function renderMatrices(res) {
  const j = res.jacobians;
  const legs = ['leg 1', 'leg 2', 'leg 3'];
  const b = ['ḃ₁', 'ḃ₂', 'ḃ₃'];
  const eq9 = ['1x', '1y', '1z', '2x', '2y', '2z', '3x', '3y', '3z'];
  fill($('matrices-out'),
    matrixFigure('mode matrix', `${j.mode.kind}: q̇ → input rates`, j.mode.matrix, j.mode.rows, QDOT),
    matrixFigure('mode matrix inverse', 'input rates → q̇', j.mode.inverse, QDOT, j.mode.rows),
    matrixFigure('mode matrix (other kind)', j.mode.kind === 'poseRates' ? 'twist rows of JDJM' : 'pose rates', j.mode.other, j.mode.rows.map((_, i) => String(i + 1)), QDOT),
    matrixFigure('Jac', '3×3 diag(z_B·m): scales q̇', j.jac, legs, QDOT),
    matrixFigure('JMS', '3×6: twist → Jac q̇', j.jms, legs, TWIST),
    matrixFigure('JIJM', '3×6 inverse Jacobian: twist → q̇', j.jijm, QDOT, TWIST),
    matrixFigure('Jc', '3×6 constraints: Jc t = 0', j.jc, legs, TWIST),
    matrixFigure('JFIJM', '6×6 [JIJM; Jc]: twist → [q̇; 0]', j.jfijm, [...QDOT, 'c₁', 'c₂', 'c₃'], TWIST),
    matrixFigure('JDJM', '6×3 direct Jacobian: q̇ → twist', j.jdjm, TWIST, QDOT),
    matrixFigure('Jac,overall', '9×3', j.jacOverall, eq9, QDOT),
    matrixFigure('JOIJM', '9×9: [twist; ḃ] → Jac,overall q̇', j.joijm, eq9, [...TWIST, ...b]),
    matrixFigure('JODJM', '9×3: q̇ → [twist; ḃ]', j.jodjm, [...TWIST, ...b], QDOT),
  );
}

function renderAnalysis(res) {
  renderPose(res);
  renderLegs(res);
  renderSingularity(res);
  renderDirect(res);
  renderInverse(res);
  renderMotion(res);
  renderSolutions(res);
  // Off screen until scrolled to: drawn when they come into view.
  whenVisible($('jacobians'), () => renderMatrices(res));
  whenVisible($('view'), drawRobot);
}

// -------------------------------------------------------------- analysis --

let analysisTimer = 0;

function scheduleAnalysis(delay = 150) {
  clearTimeout(analysisTimer);
  analysisTimer = setTimeout(() => runAnalysis(), delay);
}

function setAnalysisStatus(text, kind) {
  const el = $('analysis-status');
  el.textContent = text;
  el.className = `status ${kind ?? ''}`;
  $('results').dataset.state = kind === 'error' ? 'error' : 'ready';
}

/** Read the form, run the analysis, show it; false on invalid input. */
function runAnalysis() {
  clearTimeout(analysisTimer);
  const formStatus = $('form-status');
  formStatus.textContent = '';
  const req = readForm('analysis', readAnalysisRequest, formStatus, 'Some fields need a number.');
  if (!req) {
    setAnalysisStatus('invalid input', 'error');
    $('results').classList.add('stale');
    return false;
  }
  let res;
  try {
    res = call(req, 'analysis');
  } catch (err) {
    reportError(err, 'analysis', formStatus);
    setAnalysisStatus('error — see the marked field', 'error');
    $('results').classList.add('stale');
    return false;
  }
  showAnalysis(res, req);
  return true;
}

function showAnalysis(res, req) {
  state.analysis = res;
  state.analysisRequest = req;
  $('results').classList.remove('stale');
  fillEmptyTolerances(res);
  updateBranches(res);
  // Start the map first: the worker computes it while this thread renders.
  maybeSweep();
  renderAnalysis(res);
  const s = res.singularity;
  setAnalysisStatus(s.singular.length ? 'singular' : s.nearSingular ? 'near-singular' : 'ok', s.singular.length || s.nearSingular ? 'warn' : 'ok');
  writeHash();
  maybeTrajectory();
}

// -------------------------------------------------------------- 3D view --

function viewOptions() {
  return {
    yaw: U.fromDisplay('angle', Number($('view-yaw').value)),
    pitch: U.fromDisplay('angle', Number($('view-pitch').value)),
    // 0 on the slider: let the plot pick the magnification.
    errorScale: Number($('view-error').value) || null,
  };
}

function drawRobot() {
  $('view-yaw-out').textContent = `${$('view-yaw').value}°`;
  $('view-pitch-out').textContent = `${$('view-pitch').value}°`;
  $('view-error-out').textContent = Number($('view-error').value) ? `×${$('view-error').value}` : 'auto';
  if (!state.analysis) return;
  const status = $('view-status');
  try {
    draw.robot($('robot-canvas'), state.analysis, viewOptions());
    status.textContent = '';
  } catch (err) {
    status.textContent = `could not draw the robot: ${describe(err).message}`;
  }
}

// ----------------------------------------------------------------- sweep --

/** The sweep worker: one request at a time; cancel = terminate. */
class SweepRunner {
  constructor() {
    this.worker = null;
    this.nextId = 1;
    this.pending = null; // {id, resolve, reject, onProgress}
  }

  spawn() {
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      const p = this.pending;
      this.pending = null;
      this.worker?.terminate();
      this.worker = null;
      p?.reject(new CoreError({ field: '', message: `the sweep worker failed: ${e.message || 'could not start (is www/pkg built?)'}` }));
    };
  }

  receive(msg) {
    const p = this.pending;
    if (!p || !msg || msg.id !== p.id) return;
    if (msg.progress) p.onProgress?.(msg.progress);
    else if (msg.error) {
      this.pending = null;
      p.reject(new CoreError(msg.error));
    } else if ('packed' in msg) {
      this.pending = null;
      p.resolve({ sweep: sweepView(msg.packed) });
    } else if ('response' in msg) {
      this.pending = null;
      p.resolve(plain(msg.response));
    }
  }

  run(request, onProgress) {
    this.cancel();
    if (!this.worker) this.spawn();
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending = { id, resolve, reject, onProgress };
      this.worker.postMessage({ id, request });
    });
  }

  get busy() {
    return this.pending !== null;
  }

  cancel() {
    if (!this.pending) return;
    const p = this.pending;
    this.pending = null;
    this.worker?.terminate();
    this.worker = null;
    const err = new Error('cancelled');
    err.cancelled = true;
    p.reject(err);
  }
}

const sweeper = new SweepRunner();
let sweepTimer = 0;

/** Indices of the two swept inputs: the ones that are not fixed. */
function sweptIndices() {
  const fixed = Number($('map-fixed').value) || 0;
  return [0, 1, 2].filter((i) => i !== fixed);
}

function defaultFixedIndex(mode) {
  const z = mode.indexOf('z');
  return z >= 0 ? z : 2;
}

/** Default extents for a swept variable, in display units. */
function defaultExtent(name) {
  if (name === 'z') return [50, 350];
  return U.kindOf(name) === 'length' ? [-150, 150] : [-40, 40];
}

function setupMapAxes(mode, { fixed = defaultFixedIndex(mode), keepCounts = true } = {}) {
  const sel = $('map-fixed');
  fill(sel, mode.map((v, i) => h('option', { value: String(i), text: U.symbol(v) })));
  sel.value = String(fixed);
  const [iu, iv] = sweptIndices();
  ['u', 'v'].forEach((axis, k) => {
    const name = mode[k === 0 ? iu : iv];
    const [lo, hi] = defaultExtent(name);
    fill($(`map-${axis}-name`), U.symbol(name), ' ', h('small', { text: U.unitOf(name).unit }));
    $(`map-${axis}-min`).value = String(lo);
    $(`map-${axis}-max`).value = String(hi);
    if (!keepCounts || !$(`map-${axis}-count`).value) $(`map-${axis}-count`).value = '61';
  });
}

function readSweepRequest(r) {
  const base = state.analysisRequest;
  if (!base) return null;
  const a = base.task.analysis;
  const mode = a.mode;
  const fixedIndex = Number($('map-fixed').value) || 0;
  const [iu, iv] = sweptIndices();
  const axis = (name, k) => ({
    min: r.need(`map-${name}-min`, mode[k]),
    max: r.need(`map-${name}-max`, mode[k]),
    count: r.int(`map-${name}-count`),
  });
  const task = {
    mode,
    fixedIndex,
    fixedValue: a.inputs[fixedIndex],
    u: axis('u', iu),
    v: axis('v', iv),
    modeMatrix: a.modeMatrix,
    actuatorTolerance: a.actuatorTolerance,
    poseTolerance: a.poseTolerance,
  };
  if (a.branch) task.branch = a.branch;
  return { geometry: base.geometry, limits: base.limits, task: { sweep: task } };
}

/** Start a sweep if its request differs from the last one; else redraw. */
function maybeSweep({ now = false } = {}) {
  clearTimeout(sweepTimer);
  const req = readForm('sweep', readSweepRequest, $('map-status'), 'Some map fields need a number.');
  if (!req) return;
  const key = JSON.stringify(req);
  if (key === state.sweepKey && !now) {
    if (!sweeper.busy) drawMap();
    return;
  }
  // Typing debounce only for sweeps slow enough to matter: a map that
  // computes in a blink follows every keystroke.
  const delay = state.lastSweepMs != null && state.lastSweepMs < 150 ? 0 : 400;
  if (now || delay === 0) startSweep(req, key);
  else sweepTimer = setTimeout(() => startSweep(req, key), delay);
}

let sweepRuns = 0;

function startSweep(req, key) {
  const maps = $('maps');
  const status = $('map-status');
  const { u, v } = req.task.sweep;
  state.sweepKey = key;
  // Which start this is: a cancelled earlier start (even of the same
  // request) must not touch the page any more.
  const run = ++sweepRuns;
  maps.dataset.state = 'running';
  $('map-progress').hidden = false;
  $('map-cancel').disabled = false;
  status.classList.remove('error');
  status.textContent = `computing ${u.count} × ${v.count} cells…`;
  const t0 = performance.now();
  sweeper
    .run(req, (progress) => {
      const bar = $('map-progress');
      if (typeof progress.fraction === 'number') {
        bar.max = 1;
        bar.value = progress.fraction;
        status.textContent = `computing ${u.count} × ${v.count} cells in the worker… ${Math.round(100 * progress.fraction)} %`;
      } else {
        bar.removeAttribute('value');
        status.textContent = `computing ${u.count} × ${v.count} cells in the worker…`;
      }
    })
    .then((response) => {
      if (!response || !response.sweep) throw new CoreError({ field: '', message: 'the core answered without a “sweep” result' });
      state.sweep = response.sweep;
      const s = response.sweep;
      const ms = Math.round(performance.now() - t0);
      state.lastSweepMs = ms;
      status.textContent = `${s.reachableCount} of ${s.status.length} cells reachable, ${s.singularCount} at a mode singularity · ${ms} ms`;
      drawMap();
      maps.dataset.state = 'drawn';
    })
    .catch((err) => {
      if (err && err.cancelled) {
        if (run === sweepRuns) {
          status.textContent = 'cancelled';
          state.sweepKey = '';
          maps.dataset.state = state.sweep ? 'drawn' : 'idle';
        }
        return;
      }
      state.sweepKey = '';
      maps.dataset.state = 'error';
      reportError(err, 'sweep', status);
    })
    .finally(() => {
      if (!sweeper.busy) {
        $('map-progress').hidden = true;
        $('map-cancel').disabled = true;
      }
    });
}

/**
 * A packed sweep (run_sweep_packed) as a SweepResult-shaped object whose
 * per-cell fields are views into the one Float64Array (NaN = no value);
 * `packed` keeps the arrays for drawing.
 */
function sweepView(packed) {
  const meta = plain(packed.meta);
  const n = packed.status.length;
  const field = (k) => packed.values.subarray(k * n, (k + 1) * n);
  return {
    ...meta,
    status: packed.status,
    det: field(0),
    directMax: [field(1), field(2), field(3)],
    planarNorm: field(4),
    directVolume: field(5),
    inverseMax: [field(6), field(7), field(8)],
    inverseVolume: field(9),
    packed,
  };
}

/** A per-cell value, or null where the sweep has none (null or NaN). */
const cellValue = (x) => (typeof x === 'number' && Number.isFinite(x) ? x : null);

/** The per-cell array of a map field. */
function fieldArray(sweep, field) {
  const k = Number(field.slice(-1));
  if (field.startsWith('directMax')) return sweep.directMax[k];
  if (field.startsWith('inverseMax')) return sweep.inverseMax[k];
  return sweep[field];
}

/** Display unit kind/label and factor of a map field's values. */
function fieldUnit(sweep, field) {
  const mode = sweep.mode;
  const k = Number(field.slice(-1));
  if (field.startsWith('directMax')) return { factor: U.unitOf(mode[k]).factor, unit: U.unitOf(mode[k]).unit };
  if (field.startsWith('inverseMax')) return { factor: U.UNITS.length.factor, unit: 'mm' };
  if (field === 'planarNorm') {
    const pu = planarUnit(sweep.planarPair);
    return { factor: U.UNITS[pu.kind].factor, unit: pu.unit };
  }
  if (field === 'directVolume') return { factor: U.productFactor(mode), unit: U.productUnit(mode) };
  if (field === 'inverseVolume') return { factor: U.UNITS.length.factor ** 3, unit: 'mm³' };
  return { factor: 1, unit: '' };
}


function drawMap() {
  const s = state.sweep;
  if (!s) return;
  const a = state.analysis;
  let current = null;
  if (a && a.mode.join(',') === s.mode.join(',') && a.inputs[s.fixedIndex] === s.fixedValue) {
    const idx = [0, 1, 2].filter((i) => i !== s.fixedIndex);
    current = [a.inputs[idx[0]], a.inputs[idx[1]]];
  }
  try {
    state.sweepFrame = draw.heatmap($('map-canvas'), s, {
      field: $('map-field').value,
      extreme: $('map-extreme').checked,
      current,
      logScale: $('map-log').checked && $('map-field').value !== 'det',
    });
    // For tests and tools: where the plot area is (canvas pixels, axis values).
    const f = state.sweepFrame;
    $('map-canvas').dataset.frame = JSON.stringify({ left: f.left, right: f.right, top: f.top, bottom: f.bottom, uLeft: f.uLeft, uRight: f.uRight, vTop: f.vTop, vBottom: f.vBottom });
    $('map-png').disabled = false;
    $('map-csv').disabled = false;
  } catch (err) {
    $('map-status').textContent = `could not draw the map: ${describe(err).message}`;
    $('map-status').classList.add('error');
  }
  renderExtremes(s);
}

function renderExtremes(s) {
  const [nu, nv] = s.axisNames;
  const at = (e) => (e ? `at ${U.symbol(nu)} = ${U.show(nu, e.u)} ${U.unitOf(nu).unit}, ${U.symbol(nv)} = ${U.show(nv, e.v)} ${U.unitOf(nv).unit}` : '');
  const rows = [];
  s.maximax.forEach((e, k) => rows.push([`maximax δ${U.symbol(s.mode[k])}`, e ? `${U.show(s.mode[k], e.value)} ${U.unitOf(s.mode[k]).unit}` : '—', at(e)]));
  const pu = planarUnit(s.planarPair);
  const pn = s.maximaxPlanarNorm;
  rows.push(['maximax planar norm', pn ? `${U.show(pu.kind, pn.value)} ${pu.unit}` : '—', at(pn)]);
  s.minimax.forEach((e, i) => rows.push([`minimax δq${i + 1}`, e ? `${U.show('length', e.value)} mm` : '—', at(e)]));
  fill($('map-extremes'), table({
    rows: rows.map(([a, b, c]) => [cell(a, { th: true }), cell('', { node: h('span', {}, h('span', { class: 'value', text: b }), c ? h('small', { class: 'where', text: c }) : null) })]),
    className: 'kv extremes',
    caption: `Over the map (${U.symbol(s.mode[s.fixedIndex])} = ${U.show(s.mode[s.fixedIndex], s.fixedValue)} ${U.unitOf(s.mode[s.fixedIndex]).unit})`,
  }));
}

function mapHover(event) {
  const s = state.sweep;
  const frame = state.sweepFrame;
  const out = $('map-hover');
  if (!s || !frame) return;
  const c = draw.cellAt(frame, s, $('map-canvas'), event);
  if (!c) {
    out.textContent = 'Hover over the map to read a value; click to move the robot there.';
    return;
  }
  const [nu, nv] = s.axisNames;
  const field = $('map-field').value;
  const value = cellValue(fieldArray(s, field)[c.index]);
  const unit = fieldUnit(s, field);
  // The plot labels its colour bar in these units; read the value the same way.
  if (isNum(frame.valueFactor) && typeof frame.valueUnit === 'string') {
    unit.factor = frame.valueFactor;
    unit.unit = frame.valueUnit;
  }
  const label = $('map-field').selectedOptions[0]?.textContent ?? field;
  fill(out,
    `${U.symbol(nu)} = ${U.show(nu, s.uValues[c.iu])} ${U.unitOf(nu).unit}, ${U.symbol(nv)} = ${U.show(nv, s.vValues[c.iv])} ${U.unitOf(nv).unit}`,
    h('br'),
    h('strong', { text: `${label}: ` }),
    value == null ? '— ' : `${fmt(value * unit.factor)} ${unit.unit} `,
    h('span', { class: 'hint', text: `(${STATUS_TEXT[s.status[c.index]] ?? 'unknown status'})` }));
}

function mapClick(event) {
  const s = state.sweep;
  if (!s || !state.sweepFrame) return;
  const c = draw.cellAt(state.sweepFrame, s, $('map-canvas'), event);
  if (!c) return;
  const idx = [0, 1, 2].filter((i) => i !== s.fixedIndex);
  if (currentMode().join(',') !== s.mode.join(',')) return;
  setField(`input-${idx[0]}`, s.mode[idx[0]], s.uValues[c.iu]);
  setField(`input-${idx[1]}`, s.mode[idx[1]], s.vValues[c.iv]);
  setField(`input-${s.fixedIndex}`, s.mode[s.fixedIndex], s.fixedValue);
  runAnalysis();
}

function exportCsv() {
  const s = state.sweep;
  if (!s) return;
  const [nu, nv] = s.axisNames;
  const unit = (v) => (U.kindOf(v) === 'length' ? 'm' : 'rad');
  const head = [
    `${nu} (${unit(nu)})`, `${nv} (${unit(nv)})`, 'status', 'det',
    ...s.mode.map((v) => `directMax ${v} (${unit(v)})`), 'planarNorm', 'directVolume',
    'inverseMax q1 (m)', 'inverseMax q2 (m)', 'inverseMax q3 (m)', 'inverseVolume (m^3)',
  ];
  const cols = [s.det, ...s.directMax, s.planarNorm, s.directVolume, ...s.inverseMax, s.inverseVolume];
  const lines = [`# psp3 sweep: ${s.mode.join(' ')}, ${s.mode[s.fixedIndex]} = ${s.fixedValue}; status: ${STATUS_TEXT.map((t, i) => `${i} ${t}`).join('; ')}`, head.join(',')];
  for (let iv = 0; iv < s.v.count; iv++) {
    for (let iu = 0; iu < s.u.count; iu++) {
      const i = iv * s.u.count + iu;
      lines.push([s.uValues[iu], s.vValues[iv], s.status[i], ...cols.map((c) => cellValue(c[i]) ?? '')].join(','));
    }
  }
  download(`psp3-sweep-${s.mode.join('')}-${$('map-field').value}.csv`, new Blob([`${lines.join('\n')}\n`], { type: 'text/csv' }));
}

function exportPng() {
  $('map-canvas').toBlob((blob) => blob && download(`psp3-map-${$('map-field').value}.png`, blob), 'image/png');
}

function exportJson() {
  const req = state.analysisRequest;
  if (!req) return;
  let body;
  if (typeof wasm.run_json === 'function') {
    try {
      body = wasm.run_json(JSON.stringify(req));
    } catch {
      body = null;
    }
  }
  if (!body) body = JSON.stringify({ analysis: state.analysis }, null, 2);
  const text = `{"request": ${JSON.stringify(req)},\n "response": ${body}}\n`;
  download('psp3-analysis.json', new Blob([text], { type: 'application/json' }));
}

// ------------------------------------------------------------ trajectory --

let trajTimer = 0;

function trajectoryAxes() {
  const [a, b] = $('traj-axes').value.split(',').map(Number);
  return [a, b];
}

function syncTrajectoryKind() {
  const kind = $('traj-kind').value;
  for (const el of document.querySelectorAll('#trajectory [data-kinds]')) {
    el.hidden = !el.dataset.kinds.split(' ').includes(kind);
  }
  syncTrajectoryUnits();
}

function syncTrajectoryUnits() {
  const mode = currentMode();
  const [a0, a1] = trajectoryAxes();
  const third = [0, 1, 2].find((i) => i !== a0 && i !== a1);
  fill($('traj-radius-unit'), h('small', { text: U.unitOf(mode[a0]).unit }));
  fill($('traj-pitch-unit'), h('small', { text: `${U.unitOf(mode[third]).unit}/turn` }));
}

/** Trajectory defaults around the current inputs (display units). */
function setupTrajectory(mode, inputs) {
  const pairs = [[0, 1], [0, 2], [1, 2]];
  fill($('traj-axes'), pairs.map(([a, b]) => h('option', { value: `${a},${b}`, text: `${U.symbol(mode[a])}, ${U.symbol(mode[b])}` })));
  const fixed = defaultFixedIndex(mode);
  const axes = pairs.find((p) => !p.includes(fixed));
  $('traj-axes').value = axes.join(',');
  const radius = U.kindOf(mode[axes[0]]) === 'length' ? 20 : 10;
  const third = [0, 1, 2].find((i) => !axes.includes(i));
  for (let i = 0; i < 3; i++) {
    setField(`traj-center-${i}`, mode[i], inputs[i]);
    setField(`traj-start-${i}`, mode[i], inputs[i]);
    $(`traj-end-${i}`).value = String(Number((U.toDisplay(mode[i], inputs[i]) + (axes.includes(i) ? radius : 0)).toPrecision(12)));
  }
  $('traj-radius').value = String(radius);
  $('traj-turns').value = '1';
  $('traj-pitch').value = U.kindOf(mode[third]) === 'length' ? '20' : '5';
  if (!$('traj-duration').value) $('traj-duration').value = '2';
  if (!$('traj-samples').value) $('traj-samples').value = '101';
  syncTrajectoryKind();
}

function readTrajectoryRequest(r) {
  const base = state.analysisRequest;
  if (!base) return null;
  const mode = base.task.analysis.mode;
  const kind = $('traj-kind').value;
  const triple = (prefix) => [0, 1, 2].map((i) => r.need(`${prefix}-${i}`, mode[i]));
  let path;
  if (kind === 'line') {
    path = { line: { start: triple('traj-start'), end: triple('traj-end') } };
  } else {
    const axes = trajectoryAxes();
    const third = [0, 1, 2].find((i) => !axes.includes(i));
    const p = { center: triple('traj-center'), radius: r.need('traj-radius', mode[axes[0]]), axes, turns: r.need('traj-turns') };
    if (kind === 'helix') p.pitch = r.need('traj-pitch', mode[third]);
    path = { [kind]: p };
  }
  const task = { mode, path, duration: r.need('traj-duration'), samples: r.int('traj-samples'), timing: $('traj-timing').value };
  if (base.task.analysis.branch) task.branch = base.task.analysis.branch;
  return { geometry: base.geometry, limits: base.limits, task: { trajectory: task } };
}

function maybeTrajectory({ now = false } = {}) {
  clearTimeout(trajTimer);
  const run = () => runTrajectory(now);
  if (now) run();
  else trajTimer = setTimeout(run, 300);
}

function runTrajectory(force) {
  const status = $('traj-status');
  const req = readForm('trajectory', readTrajectoryRequest, status, 'Some trajectory fields need a number.');
  if (!req) return;
  const key = JSON.stringify(req);
  if (key === state.trajectoryKey && !force) {
    drawTrajectory();
    return;
  }
  try {
    state.trajectory = call(req, 'trajectory');
    state.trajectoryKey = key;
  } catch (err) {
    state.trajectoryKey = '';
    $('trajectory').dataset.state = 'error';
    reportError(err, 'trajectory', status);
    return;
  }
  const t = state.trajectory;
  const failed = t.failures.filter((f) => f != null).length;
  const outside = t.inWorkspace.filter((x) => !x).length;
  const firstFailure = t.failures.find((f) => f != null);
  status.textContent = `${t.times.length} samples; ${failed} unsolved, ${outside} outside the limits${firstFailure ? ` (first: ${firstFailure})` : ''}`;
  drawTrajectory();
  $('trajectory').dataset.state = 'drawn';
}

function drawTrajectory() {
  if (!state.trajectory) return;
  try {
    draw.series($('traj-canvas'), state.trajectory, { quantity: $('traj-quantity').value });
  } catch (err) {
    $('traj-status').textContent = `could not draw the trajectory: ${describe(err).message}`;
    $('traj-status').classList.add('error');
  }
}

// ----------------------------------------------------------------- modes --

function loadModes(geometry, limits) {
  const modes = call({ geometry, limits, task: { modes: {} } }, 'modes');
  state.modes = modes;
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
    rows: modes.modes.map((m) => [cell(m.name, { th: true }), m.variables.map(U.symbol).join(', '), cell(m.feasible ? 'yes' : 'no', { class: m.feasible ? 'ok' : 'bad' }), String(m.rank), m.reason]),
    className: 'grid',
  }));
  return modes;
}

// ------------------------------------------------------------------ hash --

/**
 * Parse the location hash: `#state=<analysis request JSON>&map=<JSON>&embed`.
 * Never throws; whatever it cannot read becomes a problem message.
 */
function parseLink() {
  const out = { embed: false, state: null, map: null, problems: [] };
  const search = new URLSearchParams(location.search);
  if (search.has('embed')) out.embed = true;
  const raw = location.hash.replace(/^#/, '');
  if (!raw) return out;
  let unknown = 0;
  for (const part of raw.split('&')) {
    if (!part) continue;
    const eq = part.indexOf('=');
    const key = eq < 0 ? part : part.slice(0, eq);
    let value = eq < 0 ? '' : part.slice(eq + 1);
    try {
      value = decodeURIComponent(value);
    } catch {
      out.problems.push(`the “${key.slice(0, 20)}” part of the link is not valid percent-encoding`);
      continue;
    }
    if (key === 'embed') out.embed = true;
    else if (key === 'state' || key === 'map') {
      try {
        const parsed = JSON.parse(value);
        if (!parsed || typeof parsed !== 'object' || Array.isArray(parsed)) throw new Error('not an object');
        out[key] = parsed;
      } catch {
        out.problems.push(`the link's “${key}” is not a JSON object`);
      }
    } else unknown += 1;
  }
  if (unknown) out.problems.push('the link has parts this page does not understand (expected #state=…&map=…&embed)');
  return out;
}

let hashTimer = 0;

/**
 * Keep the link in the URL current. history.replaceState costs a few
 * milliseconds in Chromium, so while the user types it runs once, 250 ms
 * after the last change; flushHash() writes it at once (copy link).
 */
function writeHash() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(flushHash, 250);
}

function flushHash() {
  clearTimeout(hashTimer);
  if (!state.booted || !state.analysisRequest) return;
  const r = new Reader();
  const sweep = readSweepRequest(r);
  const parts = [`state=${encodeURIComponent(JSON.stringify(state.analysisRequest))}`];
  if (sweep && !r.problems.length) {
    const { fixedIndex, u, v } = sweep.task.sweep;
    parts.push(`map=${encodeURIComponent(JSON.stringify({ field: $('map-field').value, fixedIndex, u, v }))}`);
  }
  if (state.embed) parts.push('embed');
  const hash = `#${parts.join('&')}`;
  if (location.hash !== hash) history.replaceState(null, '', hash);
}

/** Apply a validated-by-type map part of a link to the map controls. */
function applyMapLink(map, mode) {
  if (!map) return;
  if (MAP_FIELDS.includes(map.field)) $('map-field').value = map.field;
  if ([0, 1, 2].includes(map.fixedIndex)) setupMapAxes(mode, { fixed: map.fixedIndex });
  const [iu, iv] = sweptIndices();
  for (const [axis, k] of [['u', iu], ['v', iv]]) {
    const a = map[axis];
    if (!a || typeof a !== 'object') continue;
    if (isNum(a.min)) setField(`map-${axis}-min`, mode[k], a.min);
    if (isNum(a.max)) setField(`map-${axis}-max`, mode[k], a.max);
    if (Number.isInteger(a.count) && a.count >= 2 && a.count <= 401) $(`map-${axis}-count`).value = String(a.count);
  }
}

function homeRequest() {
  return { task: { analysis: { mode: HOME.mode, inputs: HOME.inputs, wrench: HOME.wrench } } };
}

/** Load a state (from a link or the home pose): the core validates it. */
function applyState(link) {
  $('notice').hidden = true;
  const problems = [...link.problems];
  let req = null;
  let res = null;
  if (link.state) {
    const s = link.state;
    if (!s.task || typeof s.task !== 'object' || !s.task.analysis || typeof s.task.analysis !== 'object') {
      problems.push('the link\'s state is not an analysis request ({"task": {"analysis": …}})');
    } else {
      try {
        loadModes(s.geometry ?? {}, s.limits ?? {});
        res = call(s, 'analysis');
        req = s;
      } catch (err) {
        const { field, message } = describe(err);
        problems.push(`the link's state is invalid${field ? ` at ${field}` : ''}: ${message}`);
      }
    }
  }
  const home = !res;
  if (home) {
    req = homeRequest();
    loadModes({}, {});
    res = call(req, 'analysis');
  }
  if (problems.length) {
    showNotice(`This link could not be used as it is: ${problems.join('; ')}.${home ? ' Showing the home pose instead.' : ''}`);
  }
  fillFromAnalysis(res, req);
  setupMapAxes(res.mode, { keepCounts: true });
  applyMapLink(link.map, res.mode);
  setupTrajectory(res.mode, res.inputs);
  state.sweepKey = '';
  state.trajectoryKey = '';
  // Run again from the filled form, so that what we keep is the form's request.
  if (!runAnalysis()) showAnalysis(res, req);
}

// ------------------------------------------------------------------ boot --

function onModeChange() {
  const mode = currentMode();
  labelMode(mode);
  const conf = state.analysis?.solutions[state.analysis.chosen];
  // Keep the robot where it is: the new inputs are the current pose's values.
  if (conf) mode.forEach((v, i) => setField(`input-${i}`, v, conf.pose[v]));
  // Pose tolerances have the units of the inputs: let the core's defaults in.
  for (let i = 0; i < 3; i++) $(`tol-x-${i}`).value = '';
  $('branch').value = '';
  for (let i = 0; i < 3; i++) {
    $(`rate-${i}`).value = '';
    $(`acc-${i}`).value = '';
  }
  setupMapAxes(mode);
  const inputs = conf ? mode.map((v) => conf.pose[v]) : [0, 0, 0];
  setupTrajectory(mode, inputs);
  runAnalysis();
}

function wire() {
  const form = $('inputs');
  form.addEventListener('submit', (e) => e.preventDefault());
  form.addEventListener('input', (e) => {
    if (e.target.id === 'mode') return;
    // An analysis takes well under a millisecond: follow every keystroke.
    scheduleAnalysis(0);
  });
  form.addEventListener('change', (e) => {
    if (e.target.id === 'mode') onModeChange();
    else if (e.target.id === 'tol-same') {
      syncTolSame();
      if ($('tol-same').checked) {
        $('tol-q-1').value = $('tol-q-0').value;
        $('tol-q-2').value = $('tol-q-0').value;
      }
      scheduleAnalysis(0);
    } else if (e.target.id === 'geo-branch-same') {
      syncBranchAngles();
      if ($('geo-branch-same').checked) for (let i = 0; i < 3; i++) $(`geo-branch-${i}`).value = $(`geo-leg-${i}`).value;
      scheduleAnalysis(0);
    } else scheduleAnalysis(0);
  });
  $('reset').addEventListener('click', () => {
    history.replaceState(null, '', state.embed ? '#embed' : location.pathname + location.search);
    applyState({ embed: state.embed, state: null, map: null, problems: [] });
  });
  $('notice-close').addEventListener('click', () => {
    $('notice').hidden = true;
  });

  for (const id of ['view-yaw', 'view-pitch', 'view-error']) $(id).addEventListener('input', drawRobot);

  const mapInputs = ['map-u-min', 'map-u-max', 'map-u-count', 'map-v-min', 'map-v-max', 'map-v-count'];
  for (const id of mapInputs) $(id).addEventListener('input', () => { maybeSweep(); writeHash(); });
  $('map-fixed').addEventListener('change', () => {
    setupMapAxes(currentMode(), { fixed: Number($('map-fixed').value) });
    maybeSweep();
    writeHash();
  });
  $('map-field').addEventListener('change', () => { drawMap(); writeHash(); });
  $('map-extreme').addEventListener('change', drawMap);
  $('map-log').addEventListener('change', drawMap);
  $('map-run').addEventListener('click', () => maybeSweep({ now: true }));
  $('map-cancel').addEventListener('click', () => sweeper.cancel());
  $('map-canvas').addEventListener('mousemove', mapHover);
  $('map-canvas').addEventListener('click', mapClick);
  $('map-png').addEventListener('click', exportPng);
  $('map-csv').addEventListener('click', exportCsv);
  $('export-json').addEventListener('click', exportJson);
  $('copy-link').addEventListener('click', async (e) => {
    flushHash();
    const ok = await copyText(location.href);
    e.target.textContent = ok ? 'link copied' : 'copy failed';
    setTimeout(() => (e.target.textContent = 'Copy link to this pose'), 1500);
  });

  const traj = $('trajectory');
  traj.addEventListener('input', (e) => {
    if (e.target.id === 'traj-quantity') return;
    maybeTrajectory();
  });
  $('traj-kind').addEventListener('change', syncTrajectoryKind);
  $('traj-axes').addEventListener('change', syncTrajectoryUnits);
  $('traj-quantity').addEventListener('change', drawTrajectory);
  $('traj-run').addEventListener('click', () => maybeTrajectory({ now: true }));

  // Redraw at the new size (and devicePixelRatio) when a canvas is resized.
  let pending = 0;
  const redraw = () => {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(() => {
      drawRobot();
      if (!sweeper.busy) drawMap();
      drawTrajectory();
    });
  };
  draw.watchSizes(['robot-canvas', 'map-canvas', 'traj-canvas'].map($), redraw);
  matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener('change', redraw);

  window.addEventListener('hashchange', () => {
    const link = parseLink();
    setEmbed(link.embed);
    applyState(link);
  });
}

function setEmbed(on) {
  state.embed = on;
  document.body.classList.toggle('embed', on);
}

async function boot() {
  const link = parseLink();
  setEmbed(link.embed);
  wire();
  syncTolSame();
  syncBranchAngles();
  try {
    await init();
  } catch (err) {
    setAnalysisStatus('the WebAssembly module did not load', 'error');
    showNotice(`Could not load the WebAssembly module (pkg/psp3.js): ${describe(err).message}. Build it with scripts/build-wasm.sh.`);
    return;
  }
  try {
    state.booted = true;
    applyState(link);
  } catch (err) {
    setAnalysisStatus('error', 'error');
    showNotice(`The calculator could not start: ${describe(err).message}`);
  }
}

boot();
