//! Core calls: loads the wasm module, runs requests on the main thread
//! (`call`), holds the core's `describe` facts (`facts`), and runs sweeps
//! (`sweeper`), specification checks with their Monte-Carlo
//! (`specifier`) and error budgets (`budgeter`) each in a module worker of
//! its own, and design charts in a pool of them (`designPool`). The only module
//! besides draw.js and worker.js that touches the wasm exports.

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
 * A packed sweep (run_sweep_packed) as a SweepResult-shaped object whose
 * per-cell fields are views into the one Float64Array (NaN = no value),
 * laid out as describe's `fields` say; `cells[name]` is the view of a
 * field by its packed name, `packed` keeps the arrays for drawing.
 */
function sweepView(packed) {
  const n = packed.status.length;
  const out = { ...packed.meta, status: packed.status, cells: {}, packed };
  for (const f of facts().fields) if (f.index !== null) out[f.key] = [];
  facts().fields.forEach((f, k) => {
    const view = packed.values.subarray(k * n, (k + 1) * n);
    out.cells[f.name] = view;
    if (f.index === null) out[f.key] = view;
    else out[f.key][f.index] = view;
  });
  return out;
}

/**
 * A module worker running one request at a time; cancel = terminate. A
 * sweep resolves to its sweepView, any other request to the response's
 * `kind` part.
 */
class Runner {
  constructor(what) {
    this.what = what; // for messages: "sweep", "specification"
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
    } else if ('packed' in msg) {
      this.pending = null;
      p.resolve(sweepView(msg.packed));
    } else if ('response' in msg) {
      this.pending = null;
      const r = msg.response;
      if (r && typeof r === 'object' && this.what in r) p.resolve(r[this.what]);
      else p.reject(new CoreError({ field: '', message: `the core answered without a “${this.what}” result` }));
    }
  }

  /** Run a request; resolves to the sweep (see sweepView) or the result. */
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

/** The page's sweep worker. */
export const sweeper = new Runner('sweep');

/** The worker of the Specification panel (its Monte-Carlo runs there). */
export const specifier = new Runner('specification');

/** The worker of the Error budget panel. */
export const budgeter = new Runner('budget');

/**
 * A pool of module workers sharing one design chart's rows: each worker
 * takes the next row block (`task.design.rows`, one v row), the core
 * computes it at the whole chart's axis values, and the blocks are put
 * back in row order, which is the whole chart bit for bit (the core's
 * contract, tests/design.rs). The pool has min(hardwareConcurrency,
 * describe.design.maxWorkers) workers; cancel terminates them all.
 */
class DesignPool {
  constructor() {
    this.workers = [];
    this.job = null; // {reject, ...} of the chart being computed
  }

  /** How many workers a chart uses. */
  size() {
    return Math.max(1, Math.min(navigator.hardwareConcurrency || 1, facts().design.maxWorkers));
  }

  /** Workers alive now. */
  get alive() {
    return this.workers.length;
  }

  get busy() {
    return this.job !== null;
  }

  spawn() {
    const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.workers.push(w);
    return w;
  }

  /**
   * Compute the design `request` (its `task.design` without `rows`);
   * `onProgress(fraction, workers)` after each row block. Resolves to the
   * DesignResult of every row: the first block's answer with every
   * block's `v` and `designs` in row order.
   */
  compute(request, onProgress) {
    this.cancel();
    const rows = request.task.design.v.count;
    const n = Math.min(this.size(), rows);
    while (this.workers.length < n) this.spawn();
    return new Promise((resolve, reject) => {
      const parts = new Array(rows).fill(null);
      let next = 0;
      let finished = 0;
      let id = 1;
      const job = { reject };
      this.job = job;
      const fail = (err) => {
        if (this.job !== job) return;
        this.job = null;
        // A worker that failed, or siblings still on the chart: start afresh.
        this.terminate();
        reject(err);
      };
      const give = (worker) => {
        if (next >= rows) return;
        const start = next++;
        const block = { ...request, task: { design: { ...request.task.design, rows: { start, end: start + 1 } } } };
        const mine = id++;
        worker.onmessage = (e) => {
          const msg = e.data;
          if (this.job !== job || !msg || msg.id !== mine || msg.progress) return;
          if (msg.error) return fail(new CoreError(msg.error));
          const part = msg.response?.design;
          if (!part) return fail(new CoreError({ field: '', message: 'the core answered without a “design” result' }));
          parts[start] = part;
          finished += 1;
          onProgress?.(finished / rows, n);
          if (finished === rows) {
            this.job = null;
            resolve({ ...parts[0], v: parts.flatMap((p) => p.v), designs: parts.flatMap((p) => p.designs) });
          } else give(worker);
        };
        worker.onerror = (e) => {
          e.preventDefault();
          fail(new CoreError({ field: '', message: `a design worker failed: ${e.message || 'could not start (is www/pkg built?)'}` }));
        };
        worker.postMessage({ id: mine, request: block });
      };
      for (const w of this.workers.slice(0, n)) give(w);
    });
  }

  terminate() {
    for (const w of this.workers) w.terminate();
    this.workers = [];
  }

  /** Stop the chart being computed: every worker is terminated (new ones start with the next chart). */
  cancel() {
    const job = this.job;
    this.job = null;
    if (!job) return;
    this.terminate();
    const err = new Error('cancelled');
    err.cancelled = true;
    job.reject(err);
  }
}

/** The workers of the Design chart section. */
export const designPool = new DesignPool();
