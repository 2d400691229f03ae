//! The results panels of an analysis: pose, legs, singularity report,
//! direct and inverse sensitivity, statics and motion, the solutions, the
//! Jacobians, and the 3D view. Every number is the core's, shown through
//! units.js.

import * as draw from './draw.js';
import { h, fill, byId as $, table, copyText, whenVisible } from './dom.js';
import { describe } from './errors.js';
import { state } from './state.js';
import * as U from './units.js';
import { singularText, violationText, violatingLegs } from './status.js';

const fmt = U.fmt;
/** The display unit of lengths. */
const mm = () => U.unitOf('length').unit;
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
  const rows = U.variableNames().map((v) => {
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
  const bad = violatingLegs(conf);
  const flag = (i) => (bad.includes(i + 1) ? { class: 'violating' } : {});
  const rows = [0, 1, 2].map((i) => [
    cell(`leg ${i + 1}${bad.includes(i + 1) ? ' ⚠' : ''}`, { th: true, ...flag(i) }),
    cell(U.show('length', conf.q[i]), { id: `q-${i + 1}`, ...flag(i) }),
    cell(U.show('length', conf.b[i]), { id: `b-${i + 1}`, ...flag(i) }),
  ]);
  fill($('legs-out'), table({ head: ['', `q (${mm()})`, `b (${mm()})`], rows, className: 'grid' }));
  const info = [
    h('p', { class: conf.inWorkspace ? 'ok' : 'bad', text: conf.inWorkspace ? 'Inside the workspace limits.' : 'Outside the workspace limits:' }),
  ];
  if (conf.violations.length) info.push(h('ul', { class: 'bad' }, conf.violations.map((v) => h('li', { text: violationText(v) }))));
  info.push(h('p', { class: 'hint', text: `branch ${conf.branch}, loop residual ${fmt(conf.residual, { digits: 3, zero: 0 })} m, ${conf.iterations} Newton iterations` }));
  fill($('workspace-out'), info);
}

function renderSingularity(res) {
  const s = res.singularity;
  fill($('singularity-out'), kv([
    ['det of the mode matrix', fmt(s.detMode), s.detModeUnit === '1' ? 'no unit' : s.detModeUnit, { id: 'det-mode' }],
    ['κ of the mode matrix', s.condMode == null ? '∞ (singular)' : fmt(s.condMode), 'homogeneous', { id: 'kappa-mode' }],
    ['σ_min of the mode matrix', fmt(s.sigmaMinMode), ''],
    ['det Jac', fmt(s.detJac), ''],
    ['rank JMS', String(s.rankJms), ''],
    ['rank Jc', String(s.rankJc), ''],
    ['det JFIJM', fmt(s.detJfijm), ''],
    ['κ of JFIJM', s.condJfijm == null ? '∞ (singular)' : fmt(s.condJfijm), 'homogeneous', { id: 'kappa-jfijm' }],
    ['σ_min JFIJM', fmt(s.sigmaMinJfijm), ''],
    ['rank tolerance', fmt(s.rankTolerance), 'relative'],
  ]));
  const warn = $('singular-warning');
  warn.className = 'warning';
  if (s.singular.length) {
    warn.classList.add('danger');
    fill(warn, h('strong', { text: 'Singular configuration: ' }), s.singular.map(singularText).join('; '), '.');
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
  const pu = U.planarUnit(d.planarKind);
  const volume = U.productOf(mode);
  const rotation = U.ratioOf('angle', 'length');
  const rows = [
    ['given δq₁, δq₂, δq₃', d.actuatorTolerance.map((t) => U.show('length', t)).join(', '), U.unitOf('length').unit, { class: 'wrap' }],
    ...d.maxError.map((e, k) => [`max |δ${U.symbol(mode[k])}|`, U.show(mode[k], e), U.unitOf(mode[k]).unit, { id: `direct-max-${k}` }]),
    // No unit (the core's planarKind is null): the pair is a length and an angle, which no norm adds.
    !pu
      ? [`max planar norm (${U.symbol(d.planarPair[0])}, ${U.symbol(d.planarPair[1])})`, 'not defined', 'a length and an angle', { id: 'direct-planar' }]
      : [`max planar norm (${U.symbol(d.planarPair[0])}, ${U.symbol(d.planarPair[1])})`, U.showIn(pu, d.planarNorm), pu.unit, { id: 'direct-planar' }],
    ['error-box volume', U.showIn(volume, d.volume), volume.unit, { id: 'direct-volume' }],
    ['worst position error per unit ‖δq‖', fmt(d.ballPosition), U.ratioOf('length', 'length').unit],
    ['worst rotation error per unit ‖δq‖', U.showIn(rotation, d.ballRotation), rotation.unit],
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
  const volume = U.productOf(['length', 'length', 'length']);
  const rotation = U.ratioOf('length', 'angle');
  rows.push(
    ...inv.maxActuatorError.map((e, i) => [`max |δq${i + 1}|`, U.show('length', e), mm(), { id: `inverse-max-${i}` }]),
    ['error-box volume', U.showIn(volume, inv.volume), volume.unit, { id: 'inverse-volume' }],
    ['worst ‖δq‖ per unit position error', fmt(inv.ballPosition), U.ratioOf('length', 'length').unit],
    ['worst ‖δq‖ per unit rotation error', U.showIn(rotation, inv.ballRotation), rotation.unit],
  );
  fill($('inverse-out'), kv(rows), inv.vertices ? vertexTable(inv.vertices, ['length', 'length', 'length'], ['δq₁', 'δq₂', 'δq₃'].map((q) => `${q} (${mm()})`)) : null);
}

function renderMotion(res) {
  const st = res.statics;
  fill($('statics-out'), st
    ? table({
      head: ['statics', 'leg 1', 'leg 2', 'leg 3'],
      rows: [[cell(`actuator force (${U.unitOf('force').unit})`, { th: true }), ...st.forces.map((f, i) => cell(U.show('force', f), { id: `force-${i + 1}` }))]],
      className: 'grid',
    })
    : h('p', { class: 'hint', text: 'Enter a wrench to get the actuator forces.' }));

  const series = (label, values, kinds, ids) => [cell(label, { th: true }), ...values.map((x, i) => cell(U.show(kinds[i], x), ids ? { id: `${ids}-${i}` } : {}))];
  const v = res.velocity;
  if (res.status.ratesUndefined) {
    // The core withholds the rates at (or numerically at) a singularity.
    fill($('velocity-out'), h('p', { class: 'bad', id: 'rates-undefined', text: `Velocity and acceleration: undefined at a singularity (the pose is ${res.status.conditioning.grade}).` }));
    fill($('acceleration-out'));
    return;
  }
  fill($('velocity-out'), v
    ? [
      table({ head: ['velocity', '1', '2', '3'], rows: [series(`q̇ (${mm()}/s)`, v.qDot, ['length', 'length', 'length'], 'qdot'), series(`ḃ (${mm()}/s)`, v.bDot, ['length', 'length', 'length'])], className: 'grid' }),
      table({ head: ['', ...TWIST], rows: [series('twist', v.twist, TWIST_KIND), series('pose rates', v.poseRates, U.variableNames())], className: 'grid' }),
      h('p', { class: 'hint', text: `linear parts in ${mm()}/s, angular parts in ${U.unitOf('angle').unit}/s; pose rates are (ẋ, ẏ, ż, α̇, β̇, γ̇).` }),
    ]
    : h('p', { class: 'hint', text: 'Enter input rates to get the velocities.' }));
  const a = res.acceleration;
  fill($('acceleration-out'), a
    ? [
      table({ head: ['acceleration', '1', '2', '3'], rows: [series(`q̈ (${mm()}/s²)`, a.qDdot, ['length', 'length', 'length']), series(`b̈ (${mm()}/s²)`, a.bDdot, ['length', 'length', 'length'])], className: 'grid' }),
      table({ head: ['', 'ax', 'ay', 'az', 'ω̇x', 'ω̇y', 'ω̇z'], rows: [series('twist rate', a.twistDot, TWIST_KIND), series('pose acc.', a.poseAccelerations, U.variableNames())], className: 'grid' }),
    ]
    : null);
}

function renderSolutions(res) {
  const head = ['branch', ...U.variableNames().map((v) => `${U.symbol(v)} (${U.unitOf(v).unit})`), 'q₁', 'q₂', 'q₃', 'b₁', 'b₂', 'b₃', 'limits'];
  const rows = res.solutions.map((s, i) => [
    cell(`${s.branch}${i === res.chosen ? ' ◀' : ''}`, { th: true, class: i === res.chosen ? 'chosen' : '' }),
    ...U.variableNames().map((v) => cell(U.show(v, s.pose[v], { zero: 1e-9 }))),
    ...s.q.map((x) => cell(U.show('length', x))),
    ...s.b.map((x) => cell(U.show('length', x))),
    cell(s.inWorkspace ? 'ok' : s.violations.map((v) => `${v.limit} ${v.leg}`).join(', '), { class: s.inWorkspace ? 'ok' : 'bad' }),
  ]);
  fill($('solutions-out'), h('div', { class: 'scroll' }, table({ head, rows, className: 'grid' })), h('p', { class: 'hint', text: `q and b in ${mm()}. ◀ marks the solution analysed; pick another in “Branch”.` }));
}

/** One matrix as a table with row/column labels and a copy button. */
function matrixFigure(name, description, m, rowNames, colNames) {
  const fig = h('figure', { class: 'matrix' });
  const caption = h('figcaption', {}, h('strong', { text: name }), ' ', h('span', { class: 'hint', text: description }));
  if (!m) {
    fill(fig, caption, h('p', { class: 'bad', text: 'undefined here (singular)' }));
    return fig;
  }
  const rowLabels = m.map((_, i) => rowNames?.[i] ?? String(i + 1));
  const colLabels = colNames ?? m[0].map((_, j) => String(j + 1));
  const rows = m.map((r, i) => [cell(rowLabels[i], { th: true }), ...r.map((x) => cell(fmt(x, { digits: 5, zero: 1e-12 }), { title: String(x) }))]);
  const tsv = m.map((r) => r.map((x) => String(x)).join('\t')).join('\n');
  // With "copy with labels": a header row of the columns' names, each row led by its name.
  const labelled = [['', ...colLabels].join('\t'), ...m.map((r, i) => [rowLabels[i], ...r.map((x) => String(x))].join('\t'))].join('\n');
  const label = `copy ${name}`;
  const button = h('button', {
    type: 'button',
    class: 'copy secondary',
    text: label,
    title: `copy ${name} as tab-separated text (full precision, SI)`,
    attrs: { 'aria-label': label },
    on: {
      click: async () => {
        const ok = await copyText($('copy-labels').checked ? labelled : tsv);
        button.textContent = ok ? 'copied' : 'copy failed';
        setTimeout(() => (button.textContent = label), 1500);
      },
    },
  });
  button.dataset.tsv = tsv;
  button.dataset.tsvLabelled = labelled;
  fill(fig, h('div', { class: 'matrix-head' }, caption, button), h('div', { class: 'scroll' }, table({ head: ['', ...colLabels], rows, className: 'grid numbers' })));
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

// What each panel last showed: the part of the analysis it reads and the
// units, as JSON. A change of one input changes a few panels (a tolerance:
// the sensitivities); the others are not built again, and the browser
// lays out and paints only what changed.
const shown = new WeakMap();

/** Run `render` unless `panel` shows `data` in the current units already. */
function renderChanged(panel, data, render) {
  const key = JSON.stringify([data, U.displayUnits()]);
  if (shown.get(panel) === key) return;
  // Forgotten before the render: one that throws leaves its partial
  // content unkeyed, so the same data (or the old data) builds it again.
  shown.delete(panel);
  render();
  shown.set(panel, key);
}

/** Show an analysis result in every results panel (the ones whose part of it changed). */
export function renderAnalysis(res) {
  const conf = res.solutions[res.chosen];
  renderChanged($('pose-out'), [res.mode, conf.pose], () => renderPose(res));
  renderChanged($('legs-out'), conf, () => renderLegs(res));
  renderChanged($('singularity-out'), res.singularity, () => renderSingularity(res));
  renderChanged($('direct-out'), [res.mode, res.sensitivity.direct], () => renderDirect(res));
  renderChanged($('inverse-out'), [res.mode, res.sensitivity.inverse], () => renderInverse(res));
  renderChanged($('statics-out'), [res.statics, res.velocity, res.acceleration, res.status.ratesUndefined, res.status.conditioning.grade], () => renderMotion(res));
  renderChanged($('solutions-out'), [res.solutions, res.chosen], () => renderSolutions(res));
  // Off screen until scrolled to: drawn when they come into view.
  whenVisible($('jacobians'), () => renderChanged($('matrices-out'), res.jacobians, () => renderMatrices(res)));
  whenVisible($('view'), drawRobot);
}

function viewOptions() {
  return {
    // The sliders move in the angle's default unit (°), whatever unit is shown.
    yaw: U.fromDefaultUnit('angle', Number($('view-yaw').value)),
    pitch: U.fromDefaultUnit('angle', Number($('view-pitch').value)),
    // 0 on the slider: let the plot pick the magnification.
    errorScale: Number($('view-error').value) || null,
  };
}

/** Draw the robot of the last analysis with the view sliders' angles. */
export function drawRobot() {
  $('view-error-out').textContent = Number($('view-error').value) ? `×${$('view-error').value}` : 'auto';
  if (!state.analysis) return;
  const angle = (id) => `${U.show('angle', U.fromDefaultUnit('angle', Number($(id).value)))} ${U.unitOf('angle').unit}`;
  $('view-yaw-out').textContent = angle('view-yaw');
  $('view-pitch-out').textContent = angle('view-pitch');
  const status = $('view-status');
  try {
    draw.robot($('robot-canvas'), state.analysis, viewOptions());
    status.textContent = '';
    // The drawing cannot mark legs: say which ones are drawn beyond their limits.
    const conf = state.analysis.solutions[state.analysis.chosen];
    const bad = violatingLegs(conf);
    const note = $('view-violations');
    note.textContent = bad.length ? `Drawn as computed, outside the limits: ${conf.violations.map(violationText).join('; ')}.` : '';
  } catch (err) {
    status.textContent = `could not draw the robot: ${describe(err).message}`;
  }
}

