//! Module worker for long requests (workspace sweeps): loads its own copy of
//! the wasm module and answers {id, request} with {id, progress} once it
//! starts and {id, progress: {fraction}} after each grid row of a sweep (from
//! the core), then {id, response} — for a sweep {id, packed: {meta, status,
//! values}} with the typed arrays transferred — or {id, error: {field, message}}. The page
//! cancels a sweep by terminating this worker and starting a fresh one.

import init, { run_with_progress, run_sweep_packed } from './pkg/psp3.js';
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
    let last = 0;
    const progress = (fraction) => {
      // At most ~50 messages a sweep.
      if (fraction - last >= 0.02 || fraction === 1) {
        last = fraction;
        self.postMessage({ id, progress: { fraction } });
      }
    };
    if (request && request.task && request.task.sweep) {
      // Sweeps come back packed: two typed arrays, handed over without a copy.
      const packed = run_sweep_packed(request, progress);
      self.postMessage({ id, packed }, [packed.status.buffer, packed.values.buffer]);
    } else {
      self.postMessage({ id, response: run_with_progress(request, progress) });
    }
  } catch (err) {
    self.postMessage({ id, error: describe(err) });
  }
};
