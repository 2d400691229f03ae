//! The core's errors in JavaScript: a thrown JsError's message is the JSON
//! `{"field": ..., "message": ..., "bound"?: {...}}`; shared by the page and
//! the worker.

/** A `bound` of a core error if it is one (an object), else null. */
const boundOf = (b) => (b && typeof b === 'object' && !Array.isArray(b) ? b : null);

/** An error the core reported: `field` is a JSON path, `message` its words, `bound` the numbers of a range error (SI). */
export class CoreError extends Error {
  constructor({ field, message, bound = null }) {
    super(message);
    this.field = field || '';
    this.bound = boundOf(bound);
  }
}

/** Any thrown value as {field, message, bound}; non-JSON messages are internal errors. */
export function describe(err) {
  if (err instanceof CoreError) return { field: err.field, message: err.message, bound: err.bound };
  const text = err && typeof err.message === 'string' ? err.message : String(err);
  try {
    const parsed = JSON.parse(text);
    if (parsed && typeof parsed === 'object' && typeof parsed.message === 'string') {
      return { field: typeof parsed.field === 'string' ? parsed.field : '', message: parsed.message, bound: boundOf(parsed.bound) };
    }
  } catch {
    // not JSON: an internal error (a panic or a load failure)
  }
  return { field: '', message: text, bound: null };
}
