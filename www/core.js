//! Core calls: loads the wasm module, runs requests on the main thread
//! (`call`), holds the core's `describe` facts (`facts`), views a packed
//! sweep (`sweepView`), and runs specification checks with their
//! Monte-Carlo (`specifier`), error budgets (`budgeter`) and trajectories
//! (`tracer`) each in a module worker of its own (map sweeps and design charts run on the
//! pools of pool.js). The only module besides draw.js and worker.js that
//! touches the wasm exports.

import init, * as wasm from './pkg/psp3.js';
import { CoreError, describe } from './errors.js';

/** Load the wasm module. */
export function load() {
  return init();
}

/** Run one request through the core and return the `kind` part of the answer. */
export function call(request, kind) {
  let response;
  try {
    response = wasm.run(request);
  } catch (err) {
    throw new CoreError(describe(err));
  }
  if (!response || typeof response !== 'object' || !(kind in response)) {
    throw new CoreError({ field: '', message: `the core answered without a “${kind}” result` });
  }
  return response[kind];
}

/** The core's answer to `request` as JSON text (for downloads). */
export function callJson(request) {
  return wasm.run_json(JSON.stringify(request));
}

let described = null;

/** Ask the core for its describe facts (status codes, fields, limits, defaults, units). */
export function loadFacts() {
  described = call({ task: { describe: {} } }, 'describe');
  return described;
}

/** The core's describe result (after loadFacts). */
export function facts() {
  if (!described) throw new Error('core.js: loadFacts() was not called');
  return described;
}

/** The describe entry of a sweep field by its packed name. */
export function fieldInfo(name) {
  return facts().fields.find((f) => f.name === name) ?? null;
}

/** The meaning of a cell status code, from describe. */
export function statusMeaning(code) {
  return facts().statuses.find((s) => s.code === code)?.meaning ?? `unknown status ${code}`;
}

/** The index a sweep of `mode` holds fixed by default (describe), or null. */
export function defaultFixedIndex(mode) {
  const key = mode.join(',');
  return facts().defaults.sweepFixedIndex.find((m) => m.mode.join(',') === key)?.fixedIndex ?? null;
}

/**
 * A packed sweep (run_sweep_packed, run_sweep_assembled) as a SweepResult-shaped object whose
 * per-cell fields are views into the one Float64Array (NaN = no value),
 * laid out as the core's `packed.fields` say; `cells[name]` is the view of a
 * field by its packed name (absent for a field the sweep did not compute),
 * `packed` keeps the arrays for drawing.
 */
export function sweepView(packed) {
  const n = packed.status.length;
  const out = { ...packed.meta, status: packed.status, cells: {}, packed };
  const info = new Map(facts().fields.map((f) => [f.name, f]));
  packed.fields.forEach((name, k) => {
    const f = info.get(name);
    const view = packed.values.subarray(k * n, (k + 1) * n);
    out.cells[name] = view;
    if (f.index === null) out[f.key] = view;
    else (out[f.key] ??= [])[f.index] = view;
  });
  return out;
}

/**
 * A module worker running one request at a time; cancel = terminate. A
 * request resolves to the response's `kind` part.
 */
class Runner {
  constructor(what) {
    this.what = what; // for messages: "specification", "budget"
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
      p?.reject(new CoreError({ field: '', message: `the ${this.what} worker failed: ${e.message || 'could not start (is www/pkg built?)'}` }));
    };
  }

  receive(msg) {
    const p = this.pending;
    if (!p || !msg || msg.id !== p.id) return;
    if (msg.progress) p.onProgress?.(msg.progress);
    else if (msg.error) {
      this.pending = null;
      p.reject(new CoreError(msg.error));
    } else if ('response' in msg) {
      this.pending = null;
      const r = msg.response;
      if (r && typeof r === 'object' && this.what in r) p.resolve(r[this.what]);
      else p.reject(new CoreError({ field: '', message: `the core answered without a “${this.what}” result` }));
    }
  }

  /** Run a request; resolves to the result. */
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

/** The worker of the Specification panel (its Monte-Carlo runs there). */
export const specifier = new Runner('specification');

/** The worker of the Error budget panel. */
export const budgeter = new Runner('budget');

/** The worker of the trajectory (up to describe's maxSamples samples: seconds, off the main thread). */
export const tracer = new Runner('trajectory');
