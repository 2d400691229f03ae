//! The trajectory panel: a line, circle or helix in the space of the
//! mode's inputs, built into a request from the current form, solved by
//! the core on the main thread and plotted through draw.js.

import * as draw from './draw.js';
import { h, fill, byId as $ } from './dom.js';
import { describe } from './errors.js';
import { defaultFixedIndex, facts, tracer } from './core.js';
import { readForm, readBase, setField, currentMode } from './form.js';
import { reportError } from './marks.js';
import { state } from './state.js';
import * as U from './units.js';
import * as controls from './controls.js';

let trajTimer = 0;
let trajectoryRuns = 0; // which run is the latest: an older one's answer is not shown

function trajectoryAxes() {
  const [a, b] = $('traj-axes').value.split(',').map(Number);
  return [a, b];
}

/** Show the fields of the selected path kind. */
export function syncTrajectoryKind() {
  const kind = $('traj-kind').value;
  for (const el of document.querySelectorAll('#trajectory [data-kinds]')) {
    el.hidden = !el.dataset.kinds.split(' ').includes(kind);
  }
  syncTrajectoryUnits();
}

/** Label radius and pitch with the units of the chosen axes. */
export function syncTrajectoryUnits() {
  const mode = currentMode();
  const [a0, a1] = trajectoryAxes();
  const third = [0, 1, 2].find((i) => i !== a0 && i !== a1);
  fill($('traj-radius-unit'), h('small', { text: U.unitOf(mode[a0]).unit }));
  fill($('traj-pitch-unit'), h('small', { text: `${U.unitOf(mode[third]).unit}/turn` }));
}

let moved = false; // whether the user moved the path (its centre, start or end)

/** The user moved the path: it no longer follows the pose. */
export function movedByUser() {
  moved = true;
}

/** The core's facts about pose variable `name` (describe.variables). */
const variable = (name) => facts().variables.find((v) => v.name === name);

/** The path's default size along the first turning axis (describe.variables[].pathRadius), SI. */
function defaultRadius(mode) {
  const [a] = trajectoryAxes();
  return variable(mode[a]).pathRadius;
}

/** Put the path around `inputs` (SI): the centre, a line's start there and its end a radius along the turning axes. */
function placeAround(mode, inputs) {
  const axes = trajectoryAxes();
  const radius = defaultRadius(mode);
  for (let i = 0; i < 3; i++) {
    setField(`traj-center-${i}`, mode[i], inputs[i]);
    setField(`traj-start-${i}`, mode[i], inputs[i]);
    setField(`traj-end-${i}`, mode[i], inputs[i] + (axes.includes(i) ? radius : 0));
  }
  controls.markDefault([0, 1, 2].flatMap((i) => [`traj-center-${i}`, `traj-start-${i}`, `traj-end-${i}`]));
}

/** Trajectory defaults around the current inputs (the page's choice, display units). */
export function setupTrajectory(mode, inputs) {
  const pairs = [[0, 1], [0, 2], [1, 2]];
  fill($('traj-axes'), pairs.map(([a, b]) => h('option', { value: `${a},${b}`, text: `${U.symbol(mode[a])}, ${U.symbol(mode[b])}` })));
  const fixed = defaultFixedIndex(mode) ?? 2;
  const axes = pairs.find((p) => !p.includes(fixed));
  $('traj-axes').value = axes.join(',');
  const third = [0, 1, 2].find((i) => !axes.includes(i));
  moved = false;
  placeAround(mode, inputs);
  setField('traj-radius', mode[axes[0]], defaultRadius(mode));
  // The core's defaults for what the request may leave out.
  const d = facts().defaults;
  $('traj-turns').value = String(d.turns);
  setField('traj-pitch', mode[third], variable(mode[third]).pathPitch);
  if (!$('traj-duration').value) $('traj-duration').value = String(d.duration);
  if (!$('traj-samples').value) $('traj-samples').value = String(d.samples);
  controls.markDefault('traj-axes', 'traj-radius', 'traj-turns', 'traj-pitch');
  syncTrajectoryKind();
}

/** Keep the path around the pose (SI inputs of `mode`) until the user moves it. */
export function followPose(mode, inputs) {
  if (moved || currentMode().join(',') !== mode.join(',')) return;
  placeAround(mode, inputs);
}

/** The trajectory request of the current form (SI), or null. */
function readTrajectoryRequest(r) {
  const base = readBase();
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

/** Run the trajectory (debounced unless `now`). */
export function maybeTrajectory({ now = false } = {}) {
  clearTimeout(trajTimer);
  const run = () => runTrajectory(now);
  if (now) run();
  else trajTimer = setTimeout(run, 300);
}

function runTrajectory(force) {
  // While the form's analysis fails, the analysis marks the fields.
  if (!state.formOk) return;
  const status = $('traj-status');
  const req = readForm('trajectory', readTrajectoryRequest, status, 'Some trajectory fields need a number.');
  if (!req) return;
  const key = JSON.stringify(req);
  if (key === state.trajectoryKey && !force) {
    if (!tracer.busy) drawTrajectory();
    return;
  }
  // In a worker: a long trajectory takes seconds, which the page must not
  // freeze for. A newer request cancels the one running.
  state.trajectoryKey = key;
  const run = ++trajectoryRuns;
  $('trajectory').dataset.state = 'running';
  status.classList.remove('error');
  status.textContent = 'computing in the worker…';
  tracer
    .run(req)
    .then((t) => {
      if (run !== trajectoryRuns) return;
      state.trajectory = t;
      showSamples(t);
      drawTrajectory();
      $('trajectory').dataset.state = 'drawn';
    })
    .catch((err) => {
      if (err?.cancelled || run !== trajectoryRuns) return;
      state.trajectoryKey = '';
      $('trajectory').dataset.state = 'error';
      reportError(err, 'trajectory', status);
    });
}


/**
 * What the samples of trajectory `t` are: how many are unsolved, without
 * rates (at or next to a singularity) or outside the limits, the count of
 * each conditioning grade (describe's order), and every failure with its
 * time and the core's reason.
 */
function showSamples(t) {
  const unsolved = t.pose[0].filter((x) => x == null).length;
  const noRates = t.failures.filter((f, i) => f != null && t.pose[0][i] != null).length;
  const outside = t.inWorkspace.filter((x) => !x).length;
  const grades = facts().analysis.conditioning.map((g) => [g.name, t.conditioning.filter((c) => c === g.name).length]).filter(([, n]) => n > 0);
  $('traj-status').textContent = `${t.times.length} samples; ${unsolved} unsolved, ${noRates} without rates, ${outside} outside the limits; conditioning: ${grades.map(([g, n]) => `${n} ${g}`).join(', ')}`;
  const failures = t.failures.map((f, i) => [f, i]).filter(([f]) => f != null);
  const box = $('traj-failures');
  box.hidden = failures.length === 0;
  fill(box, failures.length
    ? [h('summary', { text: `${failures.length} sample${failures.length === 1 ? '' : 's'} with a failure` }),
      h('ul', {}, failures.map(([f, i]) => h('li', { text: `sample ${i + 1}, t = ${U.fmt(t.times[i], { digits: 4 })} s${t.conditioning[i] ? ` (${t.conditioning[i]})` : ''}: ${f}` })))]
    : []);
}

/** Plot the selected quantity of the last trajectory. */
export function drawTrajectory() {
  if (!state.trajectory) return;
  try {
    draw.series($('traj-canvas'), state.trajectory, { quantity: $('traj-quantity').value });
  } catch (err) {
    $('traj-status').textContent = `could not draw the trajectory: ${describe(err).message}`;
    $('traj-status').classList.add('error');
  }
}
