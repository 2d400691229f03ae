//! Module worker for workspace sweeps (whole, or one part of a pool's),
//! specification checks, error budgets, trajectories and design rows: loads its own copy
//! of the wasm module and answers every message kind (ARCHITECTURE.md,
//! "Worker messages"):
//!   {id, request}                 → {id, progress: {started}}, then for a sweep
//!                                   {id, progress: {fraction}} (the core's, at most every 50 ms)
//!                                   and {id, packed: {meta, fields, status, values}, ms, start};
//!                                   for any other task {id, response}
//!   {id, request, part: {index, of}} → {id, part: Float64Array, ms, start} (run_sweep_part)
//!   {id, request, parts}          → progress as above, then {id, packed, ms, start}
//!                                   (run_sweep_assembled of every part)
//!   (a whole sweep keeps its kinematics in this worker's module: the next
//!   that differs only in its tolerances is answered without solving its
//!   cells again — run_sweep_packed's `keep`)
//!   {spare: {status, values}}     → nothing: a packed sweep the page is done with,
//!                                   whose arrays the next packed answer of the same
//!                                   size fills (run_sweep_packed's `spare`)
//! or {id, error: {field, message, bound}}. Typed arrays are transferred,
//! not copied; `ms` is the core's time and `start` when it started (ms
//! since the epoch). The page cancels by terminating
//! the worker and starting a fresh one.

import init, { run, run_sweep_packed, run_sweep_part, run_sweep_assembled } from './pkg/psp3.js';
import { describe } from './errors.js';

const ready = init();

/** The shortest time between two progress messages, ms (a progress bar needs no more). */
const PROGRESS_MS = 50;

/**
 * A progress callback posting at most one message per PROGRESS_MS: each
 * one costs the page a status and progress-bar update (style, layout,
 * paint), so a sweep of a few milliseconds (a coarse map) posts none.
 */
function reporter(id) {
  let last = performance.now();
  return (fraction) => {
    const now = performance.now();
    if (now - last >= PROGRESS_MS) {
      last = now;
      self.postMessage({ id, progress: { fraction } });
    }
  };
}

/** Post a packed sweep with its two typed arrays handed over without a copy. */
function postPacked(id, packed, t0) {
  self.postMessage({ id, packed, ...times(t0) }, [packed.status.buffer, packed.values.buffer]);
}

/** The arrays the page handed back, for the next packed answer (undefined when none). */
let spare;

/** The spare arrays, given away once. */
function takeSpare() {
  const s = spare;
  spare = undefined;
  return s;
}

/** The core's time since `t0`, and when it started (ms since the epoch: a worker's clock has its own origin). */
const times = (t0) => ({ ms: performance.now() - t0, start: performance.timeOrigin + t0 });

self.onmessage = async (event) => {
  const { id, request, part, parts } = event.data ?? {};
  if (event.data?.spare) {
    spare = event.data.spare;
    return;
  }
  try {
    await ready;
  } catch (err) {
    self.postMessage({ id, error: { field: '', message: `could not load the wasm module: ${describe(err).message}` } });
    return;
  }
  try {
    const t0 = performance.now();
    if (part) {
      const cells = run_sweep_part(request, part.index, part.of);
      self.postMessage({ id, part: cells, ...times(t0) }, [cells.buffer]);
      return;
    }
    if (parts) {
      postPacked(id, run_sweep_assembled(request, parts, reporter(id), takeSpare()), t0);
      return;
    }
    self.postMessage({ id, progress: { started: Date.now() } });
    if (!request?.task?.sweep) {
      // A specification check, an error budget (their Monte-Carlo), a design row block or any other task.
      self.postMessage({ id, response: run(request) });
      return;
    }
    // keep: a later sweep that changes only tolerances reuses this one's kinematics.
    postPacked(id, run_sweep_packed(request, reporter(id), takeSpare(), true), t0);
  } catch (err) {
    self.postMessage({ id, error: describe(err) });
  }
};
