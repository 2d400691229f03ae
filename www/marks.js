//! Field marks: shows an error at the form field a core error path names
//! (`task.analysis.inputs[1]`), and in words in a status line (a range
//! error in the units the field is typed in, bounds.js); clears them per
//! scope (analysis, sweep, trajectory).

import { h, byId as $ } from './dom.js';
import { describe } from './errors.js';
import { phrase } from './bounds.js';

const marks = []; // {scope, el, note}

/** Remove the marks of `scope` (all marks when `scope` is empty). */
export function clearMarks(scope) {
  for (let i = marks.length - 1; i >= 0; i--) {
    const m = marks[i];
    if (scope && m.scope !== scope) continue;
    m.el.removeAttribute('aria-invalid');
    m.el.classList.remove('invalid');
    m.note.remove();
    marks.splice(i, 1);
  }
}

/** Mark one element with `message` under `scope` (`title`: the core's own words, on hover). */
export function markElement(el, message, scope, title = '') {
  el.setAttribute('aria-invalid', 'true');
  el.classList.add('invalid');
  const note = h('span', { class: 'field-error', text: message, title });
  el.after(note);
  marks.push({ scope, el, note });
}

function normalizePath(path) {
  return String(path || '').replace(/\.(\d+)(?=\.|\[|$)/g, '[$1]');
}

/**
 * Map paths of sweep, design, trajectory, specification and budget
 * requests onto the analysis form (a design's sweep as the map's), a
 * sweep's (or a budget's) spec onto the Specification panel and a sweep's
 * budget onto the Error budget panel.
 */
function translatePath(path, scope) {
  // A design chart sweeps each design with the map's sweep request.
  path = path.replace(/^task\.design\.sweep(?=\.|\[|$)/, 'task.sweep');
  const spec = /^task\.(sweep|specification|budget)\.(poseSpec|weights)(.*)$/;
  const s = path.match(spec);
  if (s) return `task.specification.${s[2]}${s[3]}`;
  const shared = /^task\.(sweep|trajectory)\.(mode|branch|modeMatrix|actuatorTolerance|poseTolerance)(.*)$/;
  const m = path.match(shared) ?? path.match(/^task\.(specification|budget)\.(mode|inputs|branch)(.*)$/);
  // A sweep's budget is the Error budget panel's.
  const b = path.match(/^task\.sweep\.budget\.(tolerances|free)(.*)$/);
  if (b) return `task.budget.${b[1]}${b[2]}`;
  if (m) return `task.analysis.${m[2]}${m[3]}`;
  if ((scope === 'sweep' || scope === 'design') && path.startsWith('task.sweep.fixedValue')) {
    return `task.analysis.inputs[${Number($('map-fixed').value) || 0}]`;
  }
  return path;
}

function pathMatches(pattern, path) {
  const a = pattern.split('.');
  const b = path.split('.');
  return a.length === b.length && a.every((seg, i) => seg === b[i] || (seg.startsWith('*') && seg.slice(1) === b[i].replace(/^[^[]*/, '')));
}

/** The form elements a core error path names (exact, wildcard, then prefix). */
function elementsFor(path) {
  const all = [...document.querySelectorAll('[data-path]')];
  // Never widen to a whole section ("task.analysis", "geometry"): that would
  // mark every field.
  const depth = (q) => q.split(/\.|\[/).length;
  const minDepth = path.startsWith('task.') ? 3 : 2;
  let p = path;
  for (let tries = 0; p && depth(p) >= minDepth && tries < 4; tries++) {
    let found = all.filter((el) => pathMatches(el.dataset.path, p));
    if (!found.length) found = all.filter((el) => el.dataset.path.startsWith(`${p}[`) || el.dataset.path.startsWith(`${p}.`));
    if (found.length) return found;
    p = p.replace(/(\[\d+\]|\.[^.[]*)$/, '');
  }
  return [];
}

/**
 * Show `message` at the field(s) `path` names — a range error's `bound` in
 * the units of each field (its `data-kind`, set by form.js) — and return
 * the fields marked.
 */
function markField(path, message, scope, bound) {
  const els = elementsFor(translatePath(normalizePath(path), scope)).map((el) => {
    // A per-leg tolerance hidden behind "one for all" reports on the shared field.
    if (el.closest('[hidden]') && el.id.startsWith('tol-q-')) return $('tol-q-0');
    return el;
  });
  const unique = [...new Set(els)];
  for (const el of unique) {
    const details = el.closest('details');
    if (details) details.open = true;
    const words = phrase(bound, el.dataset.kind);
    markElement(el, words ?? message, scope, words ? message : '');
  }
  return unique;
}

/** Report a core error: at its field, and in words in `statusEl` (a range error in display units). */
export function reportError(err, scope, statusEl) {
  const { field, message, bound } = describe(err);
  clearMarks(scope);
  const marked = markField(field, message, scope, bound);
  const words = phrase(bound, marked[0]?.dataset.kind) ?? message;
  statusEl.textContent = field ? `${field}: ${words}` : words;
  statusEl.title = words === message ? '' : message;
  statusEl.classList.add('error');
}

/** Show a message in the page's notice bar. */
export function showNotice(text) {
  $('notice-text').textContent = text;
  $('notice').hidden = false;
}
