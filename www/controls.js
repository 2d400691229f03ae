//! The page's controls as values: every input and select with an id is a
//! control; its value is the text (or checked state) the user sees, in
//! display units. The page remembers each control's default — what the
//! page itself last wrote there (the home pose, a mode's map axes, a
//! trajectory around the pose, the core's default tolerances) — so the
//! link can hold only what the user changed. Nothing here converts units
//! (a unit change rewrites the defaults through `rewriteDefaults`).

/** Controls that are not part of the page's state (none yet). */
const SKIP = new Set([]);

/** Controls whose members go into a link together (the core takes them as one triple). */
const GROUPS = [['tol-x-0', 'tol-x-1', 'tol-x-2']];

const baseline = new Map(); // id → the page's value
const chosen = new Set(); // controls the page sets itself until the user picks a value: in a link once picked
const fixed = new Map(); // id → a default that never changes (the units' selects); the home pose leaves them as they are

/** Every control of the page, in document order. */
export function all() {
  return [...document.querySelectorAll('input[id], select[id]')].filter((el) => !SKIP.has(el.id) && el.type !== 'file');
}

/** A control's value as text: `1`/`0` for a checkbox. */
export function read(el) {
  return el.type === 'checkbox' ? (el.checked ? '1' : '0') : el.value;
}

/** Set a control from its text; false if a select has no such option or a number field does not take the text as a number (the field is left as it was). */
export function write(el, text) {
  if (el.type === 'checkbox') {
    el.checked = text === '1';
    return text === '1' || text === '0';
  }
  if (el.type === 'number') {
    // The browser's own rule: a text it does not read as a number leaves the field empty.
    const before = el.value;
    el.value = text;
    if (text !== '' && el.value === '') {
      el.value = before;
      return false;
    }
    return true;
  }
  if (el.tagName === 'SELECT') {
    if (![...el.options].some((o) => o.value === text)) return false;
    el.value = text;
    return true;
  }
  el.value = text;
  return true;
}

/** Remember the current value of every control as its default. */
export function snapshot() {
  baseline.clear();
  for (const el of all()) baseline.set(el.id, read(el));
  for (const [id, text] of fixed) baseline.set(id, text);
}

/** Control `id`'s default is `text`, always (a setting the home pose does not reset). */
export function fixDefault(id, text) {
  fixed.set(id, text);
  baseline.set(id, text);
}

/**
 * Rewrite the remembered defaults (and home values) of control `id` with
 * `rewrite(text)` — after the page rewrote the control's value itself,
 * e.g. in another unit.
 */
export function rewriteDefaults(id, rewrite) {
  if (baseline.has(id)) baseline.set(id, rewrite(baseline.get(id)));
  if (home?.has(id)) home.set(id, rewrite(home.get(id)));
}

/** Remember the current values of the controls `ids` as their defaults (the page wrote them). */
export function markDefault(...ids) {
  for (const id of ids.flat()) {
    const el = document.getElementById(id);
    if (fixed.has(id)) continue;
    if (el) baseline.set(id, read(el));
  }
}

/** The user picked control `id`'s value (one the page otherwise picks itself): the link keeps it. */
export function markChosen(id) {
  chosen.add(id);
}

/** The controls whose values differ from their defaults: [[id, text]], groups whole. */
export function changed() {
  const out = new Map();
  for (const el of all()) {
    const text = read(el);
    if (!chosen.has(el.id) && baseline.has(el.id) && baseline.get(el.id) === text) continue;
    out.set(el.id, text);
  }
  for (const group of GROUPS) {
    if (!group.some((id) => out.has(id))) continue;
    for (const id of group) {
      const el = document.getElementById(id);
      if (el) out.set(id, read(el));
    }
  }
  // Document order, so the link reads like the page.
  return all().filter((el) => out.has(el.id)).map((el) => [el.id, out.get(el.id)]);
}

let home = null; // id → the value at the home pose, once captured

/** The first time: remember every control's home value (and take it as its default). */
export function captureHome() {
  if (home) return;
  snapshot();
  home = new Map(baseline);
}

/** Put every control back to its home value (before a state is applied); its defaults are the home values again. Fixed ones stay. */
export function restoreHome() {
  if (!home) return;
  chosen.clear();
  for (const el of all()) if (home.has(el.id) && !fixed.has(el.id)) write(el, home.get(el.id));
  baseline.clear();
  for (const [id, text] of home) baseline.set(id, text);
  for (const [id, text] of fixed) baseline.set(id, text);
}
