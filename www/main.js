//! The page's boot: loads the wasm core and its describe facts, wires the
//! controls to the modules (form, results, spec, budget, map and its
//! sweeps, trajectory, link), runs
//! the analysis of the form, and applies a link's state. No numerics live
//! in the page: every number shown comes from the core, converted to mm
//! and degrees by units.js; drawing goes through draw.js.

import * as draw from './draw.js';
import { byId as $, copyText, download } from './dom.js';
import { describe } from './errors.js';
import { load, loadFacts, call, callJson } from './core.js';
import * as form from './form.js';
import { reportError, showNotice } from './marks.js';
import { renderAnalysis, drawRobot } from './results.js';
import * as status from './status.js';
import * as units from './unitchoice.js';
import * as map from './map.js';
import * as checks from './checks.js';
import * as sweep from './sweep.js';
import * as design from './design.js';
import * as spec from './spec.js';
import * as budget from './budget.js';
import * as traj from './trajectory.js';
import { parseLink, writeHash, flushHash, commit, navigated } from './link.js';
import * as controls from './controls.js';
import { state } from './state.js';
import * as U from './units.js';

// -------------------------------------------------------------- analysis --

let analysisQueued = false;

/**
 * Run the analysis when the listener that asks returns (a microtask, so
 * in the same task: the map's sweep is posted before the browser renders
 * a frame for the keystroke), unless the form's request is the one shown:
 * an `input` and a `change` fired in one task (a checkbox, a select, a
 * stepped number field) analyse once.
 */
function analysisSoon() {
  if (analysisQueued) return;
  analysisQueued = true;
  queueMicrotask(() => {
    if (analysisQueued) runAnalysis({ unlessShown: true });
  });
}

function setAnalysisStatus(text, kind) {
  const el = $('analysis-status');
  el.textContent = text;
  el.className = `status ${kind ?? ''}`;
  $('results').dataset.state = kind === 'error' ? 'error' : 'ready';
}

/**
 * Read the form, run the analysis, show it; false on invalid input. With
 * `unlessShown`, a request equal to the one shown is not run again.
 */
function runAnalysis({ unlessShown = false } = {}) {
  analysisQueued = false;
  const formStatus = $('form-status');
  formStatus.textContent = '';
  const req = form.readForm('analysis', form.readAnalysisRequest, formStatus, 'Some fields need a number.');
  // While the form is fine, state.analysisRequest is the request shown.
  if (unlessShown && req && state.formOk && JSON.stringify(req) === JSON.stringify(state.analysisRequest)) return true;
  state.formOk = false;
  if (!req) {
    setAnalysisStatus('invalid input', 'error');
    markStale(true);
    return false;
  }
  let res;
  try {
    res = call(req, 'analysis');
  } catch (err) {
    reportError(err, 'analysis', formStatus);
    setAnalysisStatus('error — see the marked field', 'error');
    markStale(true);
    return false;
  }
  showAnalysis(res, req);
  return true;
}

/**
 * Dim what the last good form computed (the results, the map, the
 * Specification and Error budget panels, the trajectory) while the form
 * cannot be analysed: none of them is of the robot the form shows. The
 * design chart is of the robot it echoes and stays.
 */
function markStale(on) {
  for (const id of ['results', 'maps', 'spec', 'budget', 'trajectory']) $(id).classList.toggle('stale', on);
}

function showAnalysis(res, req) {
  state.analysis = res;
  state.analysisRequest = req;
  state.formOk = true;
  markStale(false);
  form.fillEmptyTolerances(res);
  form.updateBranches(res);
  // Start the map and the spec check first: the workers compute them
  // while this thread renders.
  sweep.maybeSweep();
  spec.maybeSpec();
  budget.maybeBudget();
  renderAnalysis(res);
  map.showCell();
  // The core's status of the pose: its code, limits, conditioning, rates.
  status.showStatus(res);
  // The trajectory is around the pose until the user moves it.
  traj.followPose(res.mode, res.inputs);
  writeHash();
  traj.maybeTrajectory();
}

function exportJson() {
  const req = state.analysisRequest;
  if (!req) return;
  let body;
  try {
    body = callJson(req);
  } catch {
    body = JSON.stringify({ analysis: state.analysis }, null, 2);
  }
  const text = `{"request": ${JSON.stringify(req)},\n "response": ${body}}\n`;
  download('psp3-analysis.json', new Blob([text], { type: 'application/json' }));
}

// ----------------------------------------------------------------- state --

/** Label everything that names the mode's variables. */
function labelAll(mode) {
  form.labelMode(mode);
  map.labelFields(mode);
}

function homeRequest() {
  const { mode, inputs, wrench } = form.HOME;
  return { task: { analysis: { mode, inputs, wrench } } };
}

/** The page at the home pose: every control at its default (remembered by controls.js). */
function applyHome() {
  const req = homeRequest();
  form.loadModes({}, {});
  const res = call(req, 'analysis');
  controls.restoreHome();
  form.fillFromAnalysis(res, req);
  labelAll(res.mode);
  map.setupMapAxes(res.mode, { keepCounts: true });
  spec.applySpecLink(null);
  budget.applyBudgetLink(null);
  traj.setupTrajectory(res.mode, res.inputs);
  controls.captureHome();
  return { req, res };
}

/**
 * Load a state (from a link or the home pose): the page starts at home,
 * then takes an older link's request JSON (the core validates it) or the
 * link's controls.
 */
function applyState(link) {
  $('notice').hidden = true;
  const problems = [...link.problems];
  // The units first: every value of the link is written in them.
  const unitIds = new Set(units.unitIds());
  const wanted = Object.fromEntries(link.controls.filter(([id]) => unitIds.has(id)).map(([id, text]) => [$(id).dataset.unitKind, text]));
  for (const name of units.switchUnits(wanted)) problems.push(`the link's unit “${name}” is not one of the page's choices`);
  relabelUnits();
  let { req, res } = applyHome();
  let fellBack = false;
  if (link.state) {
    const s = link.state;
    if (!s.task || typeof s.task !== 'object' || !s.task.analysis || typeof s.task.analysis !== 'object') {
      problems.push('the link\'s state is not an analysis request ({"task": {"analysis": …}})');
      fellBack = true;
    } else {
      try {
        form.loadModes(s.geometry ?? {}, s.limits ?? {});
        res = call(s, 'analysis');
        req = s;
        form.fillFromAnalysis(res, req);
        labelAll(res.mode);
        map.setupMapAxes(res.mode, { keepCounts: true });
        traj.setupTrajectory(res.mode, res.inputs);
      } catch (err) {
        const { field, message } = describe(err);
        problems.push(`the link's state is invalid${field ? ` at ${field}` : ''}: ${message}`);
        form.loadModes({}, {});
        fellBack = true;
      }
    }
  }
  map.applyMapLink(link.map, res.mode);
  if (link.spec) spec.applySpecLink(link.spec);
  if (link.budget) budget.applyBudgetLink(link.budget);
  if (link.controls.length) applyControls(link.controls, problems, res);
  if (problems.length) {
    showNotice(`This link could not be used as it is: ${problems.join('; ')}.${fellBack ? ' Showing the home pose instead.' : ''}`);
  }
  state.sweepKey = '';
  state.trajectoryKey = '';
  // Run again from the filled form, so that what we keep is the form's request.
  if (!runAnalysis() && !link.controls.length) showAnalysis(res, req);
}

/** What a mode change resets (the robot stays where the inputs put it). */
function setupMode(mode) {
  labelAll(mode);
  // Pose tolerances have the units of the inputs: let the core's defaults in.
  for (let i = 0; i < 3; i++) $(`tol-x-${i}`).value = '';
  $('branch').value = '';
  for (let i = 0; i < 3; i++) {
    $(`rate-${i}`).value = '';
    $(`acc-${i}`).value = '';
  }
  map.setupMapAxes(mode);
}

/**
 * Set the controls a link names, in the order the page derives its
 * defaults: geometry (the modes list), the mode, the analysis form, the
 * map's fixed input (its axes), the trajectory (around the inputs), the
 * rest. The analysis after it validates the values.
 */
function applyControls(list, problems, res) {
  const values = new Map(list);
  const done = new Set();
  const set = (id) => {
    if (!values.has(id) || done.has(id)) return false;
    done.add(id);
    const el = document.getElementById(id);
    if (!el || !(el instanceof HTMLInputElement || el instanceof HTMLSelectElement)) {
      problems.push(`the link names a control this page does not have (“${id}”)`);
      return false;
    }
    if (!controls.write(el, values.get(id))) {
      problems.push(el.type === 'number' ? `the link's “${id}” is not a number` : `the link's “${id}” is not one of its choices`);
      return false;
    }
    return true;
  };
  // The units are set already (applyState).
  for (const id of units.unitIds()) done.add(id);
  const ids = list.map(([id]) => id);
  const inForm = (id) => document.getElementById(id)?.closest('#inputs');
  const geometry = ids.filter((id) => /^(geo-|lim-)/.test(id));
  if (geometry.map(set).some(Boolean)) {
    const base = form.readBase();
    if (base) form.loadModes(base.geometry, base.limits);
  }
  if (values.has('mode') && values.get('mode') !== $('mode').value && set('mode')) setupMode(form.currentMode());
  if (values.has('branch')) form.offerBranch(values.get('branch'));
  ids.filter(inForm).forEach(set);
  if (set('map-fixed')) map.setupMapAxes(form.currentMode(), { fixed: Number($('map-fixed').value) });
  const inputs = form.readBase()?.task.analysis.inputs ?? res.inputs;
  traj.setupTrajectory(form.currentMode(), inputs);
  ids.forEach(set);
  form.syncTolSame();
  form.syncBranchAngles();
  traj.syncTrajectoryKind();
  if (ids.some((id) => /^traj-(center|start|end)-/.test(id))) traj.movedByUser();
  if (values.has('spec-hist-component')) spec.chooseHistogram();
  if (values.has('budget-component')) budget.chooseComponent();
}

/** Every label that names a unit the unit choice may change (the static ones: unitchoice.js). */
function relabelUnits() {
  const mode = form.currentMode();
  if (mode) {
    form.labelMode(mode);
    map.labelMapAxes(mode);
  }
  traj.syncTrajectoryUnits();
  units.labelUnits();
}

/** The user chose a unit: every field, label, table and plot in it. */
function onUnitChange() {
  units.switchUnits(units.selected());
  relabelUnits();
  runAnalysis();
  drawRobot();
  map.drawMap();
  checks.renderChecks();
  design.labelUnits();
  design.drawChart();
  traj.drawTrajectory();
  // The spec and budget panels render their numbers when they are computed.
  state.specKey = '';
  state.budgetKey = '';
  spec.maybeSpec({ now: true });
  budget.maybeBudget({ now: true });
  writeHash();
}

// ------------------------------------------------------------------ boot --

function onModeChange() {
  const mode = form.currentMode();
  const conf = state.analysis?.solutions[state.analysis.chosen];
  // Keep the robot where it is: the new inputs are the current pose's values.
  if (conf) mode.forEach((v, i) => form.setField(`input-${i}`, v, conf.pose[v]));
  setupMode(mode);
  const inputs = conf ? mode.map((v) => conf.pose[v]) : [0, 0, 0];
  traj.setupTrajectory(mode, inputs);
  commit();
  runAnalysis();
}

/** A number field in the middle of typing (`-`, `1e`): not a value yet. */
const typing = (e) => e.type === 'input' && !e.judged && e.target.validity?.badInput === true;

function wire() {
  // A value changed continuously: the map follows with a coarse map, then the full one.
  sweep.watchContinuous();
  const inputs = $('inputs');
  inputs.addEventListener('submit', (e) => e.preventDefault());
  inputs.addEventListener('input', (e) => {
    if (e.target.id === 'mode' || e.target.dataset.unitKind || typing(e)) return;
    // An analysis takes well under a millisecond: follow every keystroke.
    analysisSoon();
  });
  inputs.addEventListener('change', (e) => {
    if (e.target.dataset.unitKind) {
      onUnitChange();
      return;
    }
    commit();
    if (e.target.id === 'mode') onModeChange();
    else if (e.target.id === 'tol-same') {
      form.syncTolSame();
      if ($('tol-same').checked) {
        $('tol-q-1').value = $('tol-q-0').value;
        $('tol-q-2').value = $('tol-q-0').value;
      }
      analysisSoon();
    } else if (e.target.id === 'geo-branch-same') {
      form.syncBranchAngles();
      if ($('geo-branch-same').checked) for (let i = 0; i < 3; i++) $(`geo-branch-${i}`).value = $(`geo-leg-${i}`).value;
      analysisSoon();
    } else analysisSoon();
  });
  $('reset').addEventListener('click', () => {
    // A committed change: Back brings the state before the reset back.
    commit();
    applyState({ embed: state.embed, state: null, map: null, spec: null, budget: null, controls: [], problems: [] });
  });
  $('notice-close').addEventListener('click', () => {
    $('notice').hidden = true;
  });

  for (const id of ['view-yaw', 'view-pitch', 'view-error']) $(id).addEventListener('input', drawRobot);

  const mapInputs = ['map-u-min', 'map-u-max', 'map-u-count', 'map-v-min', 'map-v-max', 'map-v-count'];
  for (const id of mapInputs) {
    $(id).addEventListener('input', (e) => {
      if (typing(e)) return;
      sweep.maybeSweep();
      writeHash();
    });
  }
  $('map-fixed').addEventListener('change', () => {
    map.setupMapAxes(form.currentMode(), { fixed: Number($('map-fixed').value) });
    sweep.maybeSweep();
    writeHash();
  });
  $('map-field').addEventListener('change', () => { map.drawMap(); writeHash(); });
  $('map-extreme').addEventListener('change', () => { map.drawMap(); writeHash(); });
  $('map-log').addEventListener('change', () => { map.drawMap(); writeHash(); });
  $('map-robust').addEventListener('change', () => { map.drawMap(); writeHash(); });
  $('map-passfail').addEventListener('change', () => { map.drawMap(); writeHash(); });

  const specInputs = $('spec-inputs');
  specInputs.addEventListener('submit', (e) => e.preventDefault());
  const onSpec = (e) => {
    if (typing(e)) return;
    spec.maybeSpec();
    // The budget is compared with the spec, and a synthesis fits it.
    budget.maybeBudget();
    // The sweep carries the spec (when the core's sweep takes one) and
    // the accuracy is the map's threshold.
    sweep.maybeSweep();
    writeHash();
  };
  specInputs.addEventListener('input', onSpec);
  specInputs.addEventListener('change', onSpec);
  $('spec-hist-component').addEventListener('change', () => { spec.chooseHistogram(); writeHash(); });

  const budgetInputs = $('budget-inputs');
  budgetInputs.addEventListener('submit', (e) => e.preventDefault());
  const onBudget = (e) => {
    if (typing(e)) return;
    budget.maybeBudget();
    // The map's sweeps carry the tolerances (the budget's fields).
    sweep.maybeSweep();
    writeHash();
  };
  budgetInputs.addEventListener('input', onBudget);
  budgetInputs.addEventListener('change', onBudget);
  $('budget-component').addEventListener('change', () => { budget.chooseComponent(); writeHash(); });
  $('map-run').addEventListener('click', () => sweep.maybeSweep({ now: true }));
  $('map-cancel').addEventListener('click', sweep.cancelSweep);
  const moveRobot = () => {
    commit();
    runAnalysis();
  };
  // A finger's touch reads the cell too (a tap then clicks it).
  $('map-canvas').addEventListener('pointermove', map.mapHover);
  $('map-canvas').addEventListener('pointerdown', map.mapHover);
  $('map-canvas').addEventListener('pointerleave', map.mapLeave);
  $('map-canvas').addEventListener('click', (e) => map.mapClick(e, moveRobot));
  $('map-canvas').addEventListener('keydown', (e) => map.mapKey(e, moveRobot));
  $('map-canvas').addEventListener('focus', map.showCursor);
  $('map-canvas').addEventListener('blur', map.hideCursor);
  $('design-run').addEventListener('click', design.computeChart);
  $('design-cancel').addEventListener('click', design.cancelChart);
  for (const axis of ['u', 'v']) $(`design-${axis}-param`).addEventListener('change', () => design.defaultRange(axis));
  for (const id of ['design-index', 'design-robust']) $(id).addEventListener('change', design.drawChart);
  $('design-canvas').addEventListener('pointermove', design.chartHover);
  $('design-canvas').addEventListener('click', (e) => design.chartClick(e, moveRobot));
  $('map-png').addEventListener('click', map.exportPng);
  $('map-csv').addEventListener('click', map.exportCsv);
  $('export-json').addEventListener('click', exportJson);
  $('copy-link').addEventListener('click', async (e) => {
    flushHash();
    const ok = await copyText(location.href);
    e.target.textContent = ok ? 'link copied' : 'copy failed';
    setTimeout(() => (e.target.textContent = 'Copy link to this pose'), 1500);
  });

  $('trajectory').addEventListener('input', (e) => {
    if (e.target.id === 'traj-quantity' || typing(e)) return;
    if (/^traj-(center|start|end)-/.test(e.target.id)) traj.movedByUser();
    traj.maybeTrajectory();
    writeHash();
  });
  $('traj-kind').addEventListener('change', () => { traj.syncTrajectoryKind(); writeHash(); });
  $('traj-axes').addEventListener('change', () => { traj.syncTrajectoryUnits(); writeHash(); });
  $('traj-quantity').addEventListener('change', () => { traj.drawTrajectory(); writeHash(); });
  $('traj-timing').addEventListener('change', writeHash);
  for (const id of ['view-yaw', 'view-pitch', 'view-error']) $(id).addEventListener('change', writeHash);

  // A number left half typed (`-`) is judged when the user leaves it.
  document.addEventListener('focusout', (e) => {
    if (e.target.validity?.badInput !== true) return;
    const judged = new Event('input', { bubbles: true });
    judged.judged = true;
    e.target.dispatchEvent(judged);
  });
  $('traj-run').addEventListener('click', () => traj.maybeTrajectory({ now: true }));

  // Redraw at the new size (and devicePixelRatio) when a canvas is resized.
  let pending = 0;
  const redraw = () => {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(() => {
      drawRobot();
      if (!sweep.sweeping()) map.drawMap();
      traj.drawTrajectory();
      spec.drawHistogram();
      budget.drawBars();
      design.drawChart();
    });
  };
  draw.watchSizes(['robot-canvas', 'map-canvas', 'traj-canvas', 'spec-hist', 'budget-bars', 'design-canvas'].map($), redraw);
  matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener('change', redraw);

  // Back, Forward, or an address edited by hand: show the state it names.
  const onNavigate = () => {
    if (!state.booted || !navigated()) return;
    const link = parseLink();
    setEmbed(link.embed);
    applyState(link);
    flushHash();
  };
  window.addEventListener('popstate', onNavigate);
  window.addEventListener('hashchange', onNavigate);
}

function setEmbed(on) {
  state.embed = on;
  document.body.classList.toggle('embed', on);
}

async function boot() {
  const link = parseLink();
  setEmbed(link.embed);
  wire();
  form.syncTolSame();
  form.syncBranchAngles();
  try {
    await load();
  } catch (err) {
    setAnalysisStatus('the WebAssembly module did not load', 'error');
    showNotice(`Could not load the WebAssembly module (pkg/psp3.js): ${describe(err).message}. Build it with scripts/build-wasm.sh.`);
    return;
  }
  try {
    // The core's facts first: units, fields, statuses and limits.
    U.configure(loadFacts());
    units.buildUnitControls();
    map.setupLimitsAndLegend();
    design.setupDesign();
    spec.labelSpec();
    budget.labelBudget();
    state.booted = true;
    applyState(link);
    // The entry the page opened on holds its first state: later pose changes are new entries.
    flushHash();
  } catch (err) {
    setAnalysisStatus('error', 'error');
    showNotice(`The calculator could not start: ${describe(err).message}`);
  }
}

boot();
