//! The page's boot: loads the wasm core and its describe facts, wires the
//! controls to the modules (form, results, spec, budget, map, trajectory,
//! link), runs
//! the analysis of the form, and applies a link's state. No numerics live
//! in the page: every number shown comes from the core, converted to mm
//! and degrees by units.js; drawing goes through draw.js.

import * as draw from './draw.js';
import { byId as $, copyText, download } from './dom.js';
import { describe } from './errors.js';
import { load, loadFacts, call, callJson, sweeper } from './core.js';
import * as form from './form.js';
import { reportError, showNotice } from './marks.js';
import { renderAnalysis, drawRobot } from './results.js';
import * as map from './map.js';
import * as spec from './spec.js';
import * as budget from './budget.js';
import * as traj from './trajectory.js';
import { parseLink, writeHash, flushHash } from './link.js';
import { state } from './state.js';
import * as U from './units.js';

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
  state.formOk = false;
  const req = form.readForm('analysis', form.readAnalysisRequest, formStatus, 'Some fields need a number.');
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
  state.formOk = true;
  $('results').classList.remove('stale');
  form.fillEmptyTolerances(res);
  form.updateBranches(res);
  // Start the map and the spec check first: the workers compute them
  // while this thread renders.
  map.maybeSweep();
  spec.maybeSpec();
  budget.maybeBudget();
  renderAnalysis(res);
  const s = res.singularity;
  setAnalysisStatus(s.singular.length ? 'singular' : s.nearSingular ? 'near-singular' : 'ok', s.singular.length || s.nearSingular ? 'warn' : 'ok');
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
        form.loadModes(s.geometry ?? {}, s.limits ?? {});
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
    form.loadModes({}, {});
    res = call(req, 'analysis');
  }
  if (problems.length) {
    showNotice(`This link could not be used as it is: ${problems.join('; ')}.${home ? ' Showing the home pose instead.' : ''}`);
  }
  form.fillFromAnalysis(res, req);
  labelAll(res.mode);
  map.setupMapAxes(res.mode, { keepCounts: true });
  map.applyMapLink(link.map, res.mode);
  spec.applySpecLink(link.spec);
  budget.applyBudgetLink(link.budget);
  traj.setupTrajectory(res.mode, res.inputs);
  state.sweepKey = '';
  state.trajectoryKey = '';
  // Run again from the filled form, so that what we keep is the form's request.
  if (!runAnalysis()) showAnalysis(res, req);
}

// ------------------------------------------------------------------ boot --

function onModeChange() {
  const mode = form.currentMode();
  labelAll(mode);
  const conf = state.analysis?.solutions[state.analysis.chosen];
  // Keep the robot where it is: the new inputs are the current pose's values.
  if (conf) mode.forEach((v, i) => form.setField(`input-${i}`, v, conf.pose[v]));
  // Pose tolerances have the units of the inputs: let the core's defaults in.
  for (let i = 0; i < 3; i++) $(`tol-x-${i}`).value = '';
  $('branch').value = '';
  for (let i = 0; i < 3; i++) {
    $(`rate-${i}`).value = '';
    $(`acc-${i}`).value = '';
  }
  map.setupMapAxes(mode);
  const inputs = conf ? mode.map((v) => conf.pose[v]) : [0, 0, 0];
  traj.setupTrajectory(mode, inputs);
  runAnalysis();
}

function wire() {
  const inputs = $('inputs');
  inputs.addEventListener('submit', (e) => e.preventDefault());
  inputs.addEventListener('input', (e) => {
    if (e.target.id === 'mode') return;
    // An analysis takes well under a millisecond: follow every keystroke.
    scheduleAnalysis(0);
  });
  inputs.addEventListener('change', (e) => {
    if (e.target.id === 'mode') onModeChange();
    else if (e.target.id === 'tol-same') {
      form.syncTolSame();
      if ($('tol-same').checked) {
        $('tol-q-1').value = $('tol-q-0').value;
        $('tol-q-2').value = $('tol-q-0').value;
      }
      scheduleAnalysis(0);
    } else if (e.target.id === 'geo-branch-same') {
      form.syncBranchAngles();
      if ($('geo-branch-same').checked) for (let i = 0; i < 3; i++) $(`geo-branch-${i}`).value = $(`geo-leg-${i}`).value;
      scheduleAnalysis(0);
    } else scheduleAnalysis(0);
  });
  $('reset').addEventListener('click', () => {
    history.replaceState(null, '', state.embed ? '#embed' : location.pathname + location.search);
    applyState({ embed: state.embed, state: null, map: null, spec: null, budget: null, problems: [] });
  });
  $('notice-close').addEventListener('click', () => {
    $('notice').hidden = true;
  });

  for (const id of ['view-yaw', 'view-pitch', 'view-error']) $(id).addEventListener('input', drawRobot);

  const mapInputs = ['map-u-min', 'map-u-max', 'map-u-count', 'map-v-min', 'map-v-max', 'map-v-count'];
  for (const id of mapInputs) $(id).addEventListener('input', () => { map.maybeSweep(); writeHash(); });
  $('map-fixed').addEventListener('change', () => {
    map.setupMapAxes(form.currentMode(), { fixed: Number($('map-fixed').value) });
    map.maybeSweep();
    writeHash();
  });
  $('map-field').addEventListener('change', () => { map.drawMap(); writeHash(); });
  $('map-extreme').addEventListener('change', map.drawMap);
  $('map-log').addEventListener('change', map.drawMap);
  $('map-passfail').addEventListener('change', () => { map.drawMap(); writeHash(); });

  const specInputs = $('spec-inputs');
  specInputs.addEventListener('submit', (e) => e.preventDefault());
  const onSpec = () => {
    spec.maybeSpec();
    // The budget is compared with the spec, and a synthesis fits it.
    budget.maybeBudget();
    // The sweep carries the spec (when the core's sweep takes one) and
    // the accuracy is the map's threshold.
    map.maybeSweep();
    writeHash();
  };
  specInputs.addEventListener('input', onSpec);
  specInputs.addEventListener('change', onSpec);
  $('spec-hist-component').addEventListener('change', () => { spec.chooseHistogram(); writeHash(); });

  const budgetInputs = $('budget-inputs');
  budgetInputs.addEventListener('submit', (e) => e.preventDefault());
  const onBudget = () => {
    budget.maybeBudget();
    // The map's sweeps carry the tolerances (the budget's fields).
    map.maybeSweep();
    writeHash();
  };
  budgetInputs.addEventListener('input', onBudget);
  budgetInputs.addEventListener('change', onBudget);
  $('budget-component').addEventListener('change', () => { budget.chooseComponent(); writeHash(); });
  $('map-run').addEventListener('click', () => map.maybeSweep({ now: true }));
  $('map-cancel').addEventListener('click', () => sweeper.cancel());
  $('map-canvas').addEventListener('mousemove', map.mapHover);
  $('map-canvas').addEventListener('click', (e) => map.mapClick(e, runAnalysis));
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
    if (e.target.id === 'traj-quantity') return;
    traj.maybeTrajectory();
  });
  $('traj-kind').addEventListener('change', traj.syncTrajectoryKind);
  $('traj-axes').addEventListener('change', traj.syncTrajectoryUnits);
  $('traj-quantity').addEventListener('change', traj.drawTrajectory);
  $('traj-run').addEventListener('click', () => traj.maybeTrajectory({ now: true }));

  // Redraw at the new size (and devicePixelRatio) when a canvas is resized.
  let pending = 0;
  const redraw = () => {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(() => {
      drawRobot();
      if (!sweeper.busy) map.drawMap();
      traj.drawTrajectory();
      spec.drawHistogram();
      budget.drawBars();
    });
  };
  draw.watchSizes(['robot-canvas', 'map-canvas', 'traj-canvas', 'spec-hist', 'budget-bars'].map($), redraw);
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
    map.setupLimitsAndLegend();
    spec.labelSpec();
    budget.labelBudget();
    state.booted = true;
    applyState(link);
  } catch (err) {
    setAnalysisStatus('error', 'error');
    showNotice(`The calculator could not start: ${describe(err).message}`);
  }
}

boot();
