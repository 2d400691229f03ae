//! The core's errors in JavaScript: a thrown JsError's message is the JSON
//! `{"field": ..., "message": ...}`; shared by the page and the worker.

/** An error the core reported: `field` is a JSON path, `message` its words. */
export class CoreError extends Error {
  constructor({ field, message }) {
    super(message);
    this.field = field || '';
  }
}

/** Any thrown value as {field, message}; non-JSON messages are internal errors. */
export function describe(err) {
  if (err instanceof CoreError) return { field: err.field, message: err.message };
  const text = err && typeof err.message === 'string' ? err.message : String(err);
  try {
    const parsed = JSON.parse(text);
    if (parsed && typeof parsed === 'object' && typeof parsed.message === 'string') {
      return { field: typeof parsed.field === 'string' ? parsed.field : '', message: parsed.message };
    }
  } catch {
    // not JSON: an internal error (a panic or a load failure)
  }
  return { field: '', message: text };
}
