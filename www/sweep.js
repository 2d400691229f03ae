//! The map's sweeps: when one starts (at once when sweeps are quick,
//! debounced while typing when they are slow), on the map's worker pool
//! (pool.js), and what is drawn. While an input changes continuously (a
//! slider dragged, an arrow key held on a number field) the map follows
//! with a coarse map (describe.defaults.coarseCount values per axis) at
//! once and the full one when the value settles (no change for SETTLE_MS,
//! the key or slider released). Sweeps are drawn in the order they were
//! asked for and a superseded one is never drawn: a running sweep is
//! cancelled by the next request, except one asked for while the value
//! moves (a coarse map, a few ms: cancelling would cost its workers'
//! restart), which is waited for, the latest request queued behind it.

import { CoreError } from './errors.js';
import { facts } from './core.js';
import { mapPool, mapWorkers } from './pool.js';
import { readForm } from './form.js';
import { readSweepRequest, drawMap } from './map.js';
import { awaitFullMap, cancelChecks, restoreChecks, scheduleChecks } from './checks.js';
import { reportError } from './marks.js';
import { state } from './state.js';
import { byId as $ } from './dom.js';

/** How long a continuously changed value must rest before the full map. */
const SETTLE_MS = 150;
/**
 * How long a sweep runs before its progress shows (the bar, Cancel, the
 * map dimmed, "computing…"): a map that comes sooner replaces the last
 * one without the page flickering through a busy state, or laying out
 * and painting twice for it.
 */
const PROGRESS_AFTER_MS = 100;
/** Keys that step a number field. */
const STEP_KEYS = new Set(['ArrowUp', 'ArrowDown', 'PageUp', 'PageDown']);

let moving = false; // the last change was one of a continuous series, not settled yet
let held = null; // the number field a step key is held (repeating) on
let settleTimer = 0;
let sweepTimer = 0;
let sweepRuns = 0;
let busyTimer = 0;
let running = null; // {moved} of the sweep running: asked for while the value moved
let queued = null; // {req, key, kind}: the latest request, waiting for a running sweep of a moving value

/** Whether a change of `el` can change the map (the form, the spec, the budget, the map's region). */
const feedsMap = (el) => el instanceof HTMLInputElement && !el.id.endsWith('-count') && el.closest('#inputs, #spec-inputs, #budget-inputs, #maps');

function settle() {
  clearTimeout(settleTimer);
  if (!moving) return;
  moving = false;
  maybeSweep();
}

/** Watch for continuous changes: a range slider's input events, a step key's repeats on a number field. */
export function watchContinuous() {
  document.addEventListener('keydown', (e) => {
    held = e.repeat && STEP_KEYS.has(e.key) && feedsMap(e.target) ? e.target : null;
  }, true);
  document.addEventListener('keyup', () => {
    if (held === null) return;
    held = null;
    settle();
  }, true);
  document.addEventListener('input', (e) => {
    if (!feedsMap(e.target) || (e.target.type !== 'range' && e.target !== held)) return;
    moving = true;
    clearTimeout(settleTimer);
    settleTimer = setTimeout(settle, SETTLE_MS);
  }, true);
  // A slider released (a number field stepped by a held key fires `change` on every step).
  document.addEventListener('change', (e) => {
    if (feedsMap(e.target) && e.target.type === 'range') settle();
  }, true);
}

/** The coarse map of a sweep request: at most describe's coarse count of values per axis. */
function coarsen(req) {
  const n = facts().defaults.coarseCount;
  const t = req.task.sweep;
  const axis = (a) => ({ ...a, count: Math.min(a.count, n) });
  return { ...req, task: { sweep: { ...t, u: axis(t.u), v: axis(t.v) } } };
}

/** Start a sweep if its request differs from the last one; else redraw. */
export function maybeSweep({ now = false } = {}) {
  clearTimeout(sweepTimer);
  const maps = $('maps');
  // A debounced start that is not coming any more.
  if (maps.dataset.state === 'pending') maps.dataset.state = state.sweep ? 'drawn' : 'idle';
  // While the form's analysis fails, the analysis marks the fields.
  if (!state.formOk) return;
  const full = readForm('sweep', readSweepRequest, $('map-status'), 'Some map fields need a number.');
  if (!full) return;
  const fullKey = JSON.stringify(full);
  const moved = moving && !now;
  const req = moved ? coarsen(full) : full;
  const key = req === full ? fullKey : JSON.stringify(req);
  // Coarse: not the full map (a grid of at most the coarse count is its own coarse map).
  const kind = { coarse: key !== fullKey, moved };
  if (key === (queued?.key ?? state.sweepKey) && !now) {
    if (!mapPool.busy) {
      // Back at the map on screen: its summary and its checks come back.
      drawMap();
      restoreChecks();
    }
    return;
  }
  // Typing debounce only for sweeps slow enough to matter: a map that
  // computes in a blink (and a coarse one) follows every change.
  const delay = moved || (state.lastSweepMs != null && state.lastSweepMs < 150) ? 0 : 400;
  if (now || delay === 0) request(req, key, kind);
  else {
    // "drawn" means the map of the current request: not while it waits.
    maps.dataset.state = 'pending';
    // Nor are its checks worth finishing.
    cancelChecks();
    sweepTimer = setTimeout(() => request(req, key, kind), delay);
  }
}

/** Run a sweep now, or after the running one of a moving value (the latest request waits, the ones before it are dropped). */
function request(req, key, kind) {
  if (running?.moved && mapPool.busy) {
    // Back at the running request's value: it is the latest.
    queued = key === state.sweepKey ? null : { req, key, kind };
    return;
  }
  queued = null;
  startSweep(req, key, kind);
}

/** Stop the map's sweep (the Cancel control): every worker of it is terminated, and a debounced start is dropped. */
export function cancelSweep() {
  queued = null;
  clearTimeout(sweepTimer);
  const maps = $('maps');
  if (maps.dataset.state === 'pending') {
    maps.dataset.state = state.sweep ? 'drawn' : 'idle';
    // No map is coming: the checks of the one on screen.
    if (!mapPool.busy) restoreChecks();
  }
  mapPool.cancel();
}

/** Whether a sweep is running or waiting. */
export const sweeping = () => mapPool.busy || queued !== null;

function startSweep(req, key, { coarse, moved }) {
  const maps = $('maps');
  const status = $('map-status');
  const { u, v } = req.task.sweep;
  state.sweepKey = key;
  cancelChecks({ coarse });
  // Which start this is: a cancelled earlier start (even of the same
  // request) must not touch the page any more.
  const run = ++sweepRuns;
  running = { moved };
  maps.dataset.state = 'running';
  const what = `${coarse ? 'a coarse map, ' : ''}${u.count} × ${v.count} cells`;
  // The progress, shown once the sweep has run PROGRESS_AFTER_MS (at
  // once when the sweep before it showed its own): the latest report is
  // kept until then.
  let latest = null;
  const showProgress = () => {
    const bar = $('map-progress');
    if (typeof latest?.fraction === 'number') {
      bar.max = 1;
      bar.value = latest.fraction;
      status.textContent = `computing ${what} in the worker… ${Math.round(100 * latest.fraction)} %`;
    } else if (typeof latest?.parts === 'number') {
      bar.removeAttribute('value');
      status.textContent = `computing ${what} on ${latest.of} workers… ${latest.parts} of ${latest.of} parts done`;
    } else {
      bar.removeAttribute('value');
      status.textContent = `computing ${what}${latest ? ' in the worker' : ''}…`;
    }
  };
  const showBusy = () => {
    maps.dataset.busy = '';
    $('map-progress').hidden = false;
    $('map-cancel').disabled = false;
    status.classList.remove('error');
    delete status.dataset.drawError;
    showProgress();
  };
  clearTimeout(busyTimer);
  if (maps.dataset.busy !== undefined) showBusy();
  else {
    busyTimer = setTimeout(() => {
      if (run === sweepRuns && mapPool.busy) showBusy();
    }, PROGRESS_AFTER_MS);
  }
  const t0 = performance.now();
  // While the value moves, the (coarse) map's cells take a millisecond or
  // two: on one worker, without the pool's second round trip through this thread.
  mapPool
    .sweep(req, (progress) => {
      if (run !== sweepRuns) return;
      latest = progress;
      // Written once the progress shows (data-busy).
      if (maps.dataset.busy !== undefined) showProgress();
    }, { most: moved ? 1 : mapWorkers(mapPool) })
    .then((s) => {
      if (!s) throw new CoreError({ field: '', message: 'the core answered without a sweep' });
      s.request = req.task.sweep;
      const old = state.sweep;
      state.sweep = s;
      // The core's sweep takes a spec once its answer has a place for it.
      const learned = s.packed.meta.guarantee !== undefined && !state.sweepTakesSpec;
      if (learned) state.sweepTakesSpec = true;
      const ms = Math.round(performance.now() - t0);
      // A coarse map's time says nothing of the full map's.
      if (!coarse) state.lastSweepMs = ms;
      const workers = s.timing.workers > 1 ? ` on ${s.timing.workers} workers` : '';
      // What the status says of this sweep once its map is drawn (again after a draw error: map.js).
      s.summary = `${coarse ? 'coarse map: ' : ''}${s.reachableCount} of ${s.status.length} cells reachable, ${s.singularCount} at a mode singularity · ${ms} ms${workers}`;
      // Drawn before the page is written to: the canvas's first font
      // resolves the page's style, which a change before it makes a
      // recalculation (2–3 ms) that the next frame would do anyway.
      const drawn = drawMap();
      // A map that could not be drawn keeps the draw's error in the status.
      if (drawn) {
        status.classList.remove('error');
        status.textContent = s.summary;
      }
      // The full map's exact checks, once it has rested (checks.js).
      if (coarse) awaitFullMap();
      else if (drawn) scheduleChecks(req, key);
      // For tests and tools: what is drawn, how many maps were, and where the time went.
      maps.dataset.coarse = String(coarse);
      maps.dataset.request = key;
      maps.dataset.drawn = String(Number(maps.dataset.drawn ?? 0) + 1);
      maps.dataset.timing = JSON.stringify({ ...s.timing, total: performance.now() - t0, drawn: performance.now() });
      maps.dataset.state = 'drawn';
      // Nothing reads a sweep but through state.sweep: the last one's arrays go back to be filled.
      if (old && old !== s) mapPool.recycle(old.packed);
      if (learned) maybeSweep();
    })
    .catch((err) => {
      delete status.dataset.drawError;
      // The map on screen is still the last one: its checks again.
      if (run === sweepRuns) restoreChecks();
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
      maps.dataset.workers = String(mapPool.alive);
      if (run === sweepRuns) running = null;
      if (queued && !mapPool.busy) {
        const q = queued;
        queued = null;
        startSweep(q.req, q.key, q.kind);
      } else if (!mapPool.busy) {
        clearTimeout(busyTimer);
        delete maps.dataset.busy;
        if (!$('map-progress').hidden) $('map-progress').hidden = true;
        if (!$('map-cancel').disabled) $('map-cancel').disabled = true;
      }
    });
}
