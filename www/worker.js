//! Module worker for workspace sweeps, specification checks and error
//! budgets: loads its own copy of the wasm module and answers {id,
//! request} with {id, progress} once it starts, then for a sweep {id, progress: {fraction}}
//! after each grid row (from the core) and {id, packed: {meta, status,
//! values}} with the typed arrays transferred, for any other request {id,
//! response}, or {id, error: {field, message, bound}}. The page cancels a run by
//! terminating this worker and starting a fresh one.

import init, { run, run_sweep_packed } from './pkg/psp3.js';
import { describe } from './errors.js';

const ready = init();

self.onmessage = async (event) => {
  const { id, request } = event.data ?? {};
  try {
    await ready;
  } catch (err) {
    self.postMessage({ id, error: { field: '', message: `could not load the wasm module: ${describe(err).message}` } });
    return;
  }
  self.postMessage({ id, progress: { started: Date.now() } });
  try {
    if (!request?.task?.sweep) {
      // A specification check, an error budget (their Monte-Carlo) or any other task.
      self.postMessage({ id, response: run(request) });
      return;
    }
    let last = 0;
    const progress = (fraction) => {
      // At most ~50 messages a sweep.
      if (fraction - last >= 0.02 || fraction === 1) {
        last = fraction;
        self.postMessage({ id, progress: { fraction } });
      }
    };
    // Two typed arrays, handed over without a copy.
    const packed = run_sweep_packed(request, progress);
    self.postMessage({ id, packed }, [packed.status.buffer, packed.values.buffer]);
  } catch (err) {
    self.postMessage({ id, error: describe(err) });
  }
};
