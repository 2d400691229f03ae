//! Pools of module workers (www/worker.js) that share one computation:
//! a map's sweep (each worker one part, `run_sweep_part`, then one worker
//! assembles them, `run_sweep_assembled`: the sweep bit for bit) and a
//! design chart (each worker the next v row, `task.design.rows`). A pool
//! has min(hardwareConcurrency, describe.limits.maxWorkers) workers (for
//! tests, `?workers=k` in the address stands for hardwareConcurrency, held
//! to the same cap); a new computation supersedes the running one, and
//! cancel terminates every worker it used (new ones start with the next).
//! The main thread only moves the parts' buffers (transferred, no copy).

import { CoreError } from './errors.js';
import { facts, sweepView } from './core.js';

/** The workers asked for in the address (`?workers=k`), if any. */
function asked() {
  const k = Number.parseInt(new URLSearchParams(location.search).get('workers') ?? '', 10);
  return Number.isInteger(k) && k >= 1 ? k : null;
}

/** The cores the page may use: the machine's, or a test's `?workers=k`. */
function cores() {
  return asked() ?? (navigator.hardwareConcurrency || 1);
}

/** Workers a map's sweep is shared among: the core's default (describe.defaults.mapWorkers), or as many as `?workers=k` asks (held to the pool's size). */
export function mapWorkers(pool) {
  return asked() === null ? Math.min(pool.size(), facts().defaults.mapWorkers) : pool.size();
}

const failed = (what, e) => new CoreError({ field: '', message: `a ${what} worker failed: ${e.message || 'could not start (is www/pkg built?)'}` });

class Pool {
  constructor(what) {
    this.what = what; // for messages: "sweep", "design"
    this.workers = [];
    this.job = null; // {reject} of the computation running
    this.packer = null; // the worker that answered the last packed sweep (run_sweep_packed or the assembly)
    this.nextId = 1;
  }

  /** How many workers a computation uses. */
  size() {
    return Math.max(1, Math.min(cores(), facts().limits.maxWorkers));
  }

  /** Workers alive now. */
  get alive() {
    return this.workers.length;
  }

  get busy() {
    return this.job !== null;
  }

  /** Start a computation on `n` workers (the running one is cancelled); its job and workers. */
  begin(n, reject) {
    this.cancel();
    while (this.workers.length < n) {
      this.workers.push(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
    }
    this.job = { reject };
    return { job: this.job, workers: this.workers.slice(0, n) };
  }

  /**
   * Post `message` (with `transfer`) to `worker` for `job`; `onAnswer(msg)`
   * gets its progress and its answer, while the job is current. An error
   * answer, or a worker that fails, ends the job.
   */
  ask(job, worker, message, transfer, onAnswer) {
    const id = this.nextId++;
    worker.onmessage = (e) => {
      const msg = e.data;
      if (this.job !== job || !msg || msg.id !== id) return;
      if (msg.error) this.fail(job, new CoreError(msg.error));
      else onAnswer(msg);
    };
    worker.onerror = (e) => {
      e.preventDefault();
      this.fail(job, failed(this.what, e));
    };
    worker.postMessage({ id, ...message }, transfer);
  }

  /** End `job` with `err`: its workers may still be busy (or broken), so they go. */
  fail(job, err) {
    if (this.job !== job) return;
    this.job = null;
    this.terminate();
    job.reject(err);
  }

  /** End `job` with its answer; the workers stay for the next computation. */
  finish(job, resolve, value) {
    if (this.job !== job) return;
    this.job = null;
    resolve(value);
  }

  /**
   * Hand the arrays of a packed sweep the page is done with to the worker
   * that answered the last map (on one worker the packed sweep's, on n
   * the assembler): its next answer of the same size fills them instead
   * of new arrays of megabytes. They are transferred: `packed` must not
   * be read again.
   */
  recycle(packed) {
    const w = this.workers.includes(this.packer) ? this.packer : this.workers[0];
    if (!w || !packed?.values?.buffer.byteLength || !packed.status?.buffer.byteLength) return;
    w.postMessage({ spare: { status: packed.status, values: packed.values } }, [packed.status.buffer, packed.values.buffer]);
  }

  terminate() {
    for (const w of this.workers) w.terminate();
    this.workers = [];
  }

  /** Stop the computation running: every worker is terminated (new ones start with the next). */
  cancel() {
    const job = this.job;
    if (!job) return;
    const err = new Error('cancelled');
    err.cancelled = true;
    this.fail(job, err);
  }

  /**
   * A map's sweep on at most `most` of the pool's workers (all by default):
   * resolves to its sweepView. On one worker the packed
   * sweep (`run_sweep_packed`, one round trip); on n, part k of n on
   * worker k, then every part's buffer moved to one worker, which
   * assembles, refines and checks. `onProgress({parts, of})` as parts come
   * in, then `{fraction}` of the rows recorded (the core's); `timing` has
   * the core's milliseconds per part and for the assembly (or the whole
   * sweep on one worker), when each started, and when it was posted and
   * arrived (for the bench).
   */
  sweep(request, onProgress, { most = this.size() } = {}) {
    return new Promise((resolve, reject) => {
      const n = Math.min(most, this.size());
      const { job, workers } = this.begin(n, reject);
      // This thread's clock (`origin`: its epoch time), the workers' starts in epoch time.
      const timing = { workers: n, origin: performance.timeOrigin, parts: [], starts: [], assemble: null, posted: performance.now() };
      const packed = (onDone) => (msg) => {
        if (msg.progress) onProgress?.(msg.progress);
        else if (msg.packed) onDone(msg);
      };
      const done = (msg) => {
        timing.assemble = msg.ms;
        timing.arrived = performance.now();
        timing.assembleStart = msg.start;
        const s = sweepView(msg.packed);
        s.timing = timing;
        this.finish(job, resolve, s);
      };
      if (n === 1) {
        this.packer = workers[0];
        this.ask(job, workers[0], { request }, [], packed(done));
        return;
      }
      const parts = new Array(n).fill(null);
      let arrived = 0;
      workers.forEach((worker, index) => {
        this.ask(job, worker, { request, part: { index, of: n } }, [], (msg) => {
          if (!msg.part) return;
          parts[index] = msg.part;
          timing.parts[index] = msg.ms;
          timing.starts[index] = msg.start;
          arrived += 1;
          onProgress?.({ parts: arrived, of: n });
          if (arrived < n) return;
          // Every worker is free now: the last to answer assembles.
          timing.assemblePosted = performance.now();
          this.packer = worker;
          this.ask(job, worker, { request, parts }, parts.map((p) => p.buffer), packed(done));
        });
      });
    });
  }

  /**
   * Compute the design `request` (its `task.design` without `rows`);
   * `onProgress(fraction, workers)` after each row block. Resolves to the
   * DesignResult of every row: the first block's answer with every
   * block's `v` and `designs` in row order — the whole chart bit for bit
   * (the core's contract, tests/design.rs).
   */
  designChart(request, onProgress) {
    return new Promise((resolve, reject) => {
      const rows = request.task.design.v.count;
      const { job, workers } = this.begin(Math.min(this.size(), rows), reject);
      const parts = new Array(rows).fill(null);
      let next = 0;
      let finished = 0;
      const give = (worker) => {
        if (next >= rows) return;
        const start = next++;
        const block = { ...request, task: { design: { ...request.task.design, rows: { start, end: start + 1 } } } };
        this.ask(job, worker, { request: block }, [], (msg) => {
          if (msg.progress) return;
          const part = msg.response?.design;
          if (!part) return this.fail(job, new CoreError({ field: '', message: 'the core answered without a “design” result' }));
          parts[start] = part;
          finished += 1;
          onProgress?.(finished / rows, workers.length);
          if (finished === rows) {
            this.finish(job, resolve, { ...parts[0], v: parts.flatMap((p) => p.v), designs: parts.flatMap((p) => p.designs) });
          } else give(worker);
        });
      };
      for (const w of workers) give(w);
    });
  }
}

/** The workers of the workspace map's sweeps. */
export const mapPool = new Pool('sweep');

/** The worker of the map's exact checks (checks.js): one, its kinematics kept. */
export const checkPool = new Pool('check');

/** The workers of the Design chart section. */
export const designPool = new Pool('design');
