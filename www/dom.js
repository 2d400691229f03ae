//! Tiny DOM helpers. Everything the page shows is built with createElement
//! and textContent, never parsed from a string, so no data can become markup.

/**
 * Create an element. `props`: `class`, `text`, `title`, `id`, `dataset`
 * (object), `attrs` (object of attributes), `on` (object of listeners), and
 * any other key is assigned as a property (`type`, `value`, `disabled`…).
 * Children are nodes or strings (strings become text nodes).
 */
export function h(tag, props = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (value === undefined || value === null) continue;
    if (key === 'class') node.className = value;
    else if (key === 'text') node.textContent = String(value);
    else if (key === 'dataset') Object.assign(node.dataset, value);
    else if (key === 'attrs') for (const [k, v] of Object.entries(value)) node.setAttribute(k, String(v));
    else if (key === 'on') {
      for (const [k, v] of Object.entries(value)) node.addEventListener(k, v);
      stateful.add(node);
    } else {
      node[key] = value;
      // A property that is not an attribute (value, checked, onclick…):
      // only a fresh node carries it over.
      if (node.getAttribute(key) === null) stateful.add(node);
    }
  }
  append(node, children);
  return node;
}

/** Nodes whose listeners or properties [`fill`] cannot copy: always replaced. */
const stateful = new WeakSet();

function append(node, children) {
  for (const child of children.flat()) {
    if (child === null || child === undefined || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
}

/**
 * Replace all children of `node` with `children`. Nodes already there that
 * have the same shape as the new ones are kept and only their text and
 * attributes updated, so a panel rebuilt on every keystroke costs the
 * browser a small re-layout instead of a new subtree. Nodes built with
 * listeners or non-attribute properties are always replaced.
 */
export function fill(node, ...children) {
  const fresh = document.createDocumentFragment();
  append(fresh, children);
  morphChildren(node, [...fresh.childNodes]);
  return node;
}

function morphChildren(parent, fresh) {
  const old = [...parent.childNodes];
  fresh.forEach((neu, i) => (i < old.length ? morph(old[i], neu) : parent.append(neu)));
  for (const extra of old.slice(fresh.length)) extra.remove();
}

function morph(old, neu) {
  const same = old.nodeName === neu.nodeName && !stateful.has(old) && !stateful.has(neu);
  if (!same || FORM_CONTROLS.has(neu.nodeName)) {
    old.replaceWith(neu);
  } else if (old.nodeType === Node.TEXT_NODE) {
    if (old.data !== neu.data) old.data = neu.data;
  } else if (old.nodeType === Node.ELEMENT_NODE) {
    for (const { name } of [...old.attributes]) if (!neu.hasAttribute(name)) old.removeAttribute(name);
    for (const { name, value } of neu.attributes) if (old.getAttribute(name) !== value) old.setAttribute(name, value);
    morphChildren(old, [...neu.childNodes]);
  } else {
    old.replaceWith(neu);
  }
}

/** Elements whose state lives in properties, not attributes. */
const FORM_CONTROLS = new Set(['INPUT', 'SELECT', 'TEXTAREA', 'OPTION', 'BUTTON', 'CANVAS']);

// Sections drawn only while on screen: the latest render of each waits in
// `waiting` until its section scrolls into view (200 px ahead).
const onScreen = new WeakSet();
const observed = new WeakSet();
const waiting = new Map();
const visibility = new IntersectionObserver(
  (entries) => {
    for (const e of entries) {
      // For tests and tools: what the observer last reported.
      e.target.dataset.onScreen = String(e.isIntersecting);
      if (!e.isIntersecting) {
        onScreen.delete(e.target);
        continue;
      }
      onScreen.add(e.target);
      const render = waiting.get(e.target);
      waiting.delete(e.target);
      if (render) render();
    }
  },
  { rootMargin: '200px' },
);

/**
 * Run `render` now if `section` is on screen (or not watched yet), else
 * when it scrolls into view; a newer render replaces a waiting one. The
 * page rebuilds its panels on every keystroke; the ones out of view then
 * cost nothing.
 */
export function whenVisible(section, render) {
  if (!observed.has(section)) {
    observed.add(section);
    visibility.observe(section);
    render();
  } else if (onScreen.has(section)) {
    waiting.delete(section);
    render();
  } else {
    waiting.set(section, render);
  }
}

/** `document.getElementById` that fails loudly on a missing id. */
export function byId(id) {
  const node = document.getElementById(id);
  if (!node) throw new Error(`page is missing #${id}`);
  return node;
}

/**
 * A table. `head`: array of header cells (or null); `rows`: arrays of
 * cells; a cell is a string, a node, or `{text, id, class, title, th}`.
 */
export function table({ head = null, rows = [], className = '', caption = null } = {}) {
  const cell = (c, tag) => {
    if (c instanceof Node) return h(tag, {}, c);
    if (c !== null && typeof c === 'object') {
      return h(c.th ? 'th' : tag, { text: c.text, id: c.id, class: c.class, title: c.title, attrs: c.th ? { scope: 'row' } : undefined }, c.node);
    }
    return h(tag, { text: c });
  };
  return h(
    'table',
    { class: className },
    caption ? h('caption', { text: caption }) : null,
    head ? h('thead', {}, h('tr', {}, head.map((c) => cell(c, 'th')))) : null,
    h('tbody', {}, rows.map((r) => h('tr', {}, r.map((c) => cell(c, 'td'))))),
  );
}

/** Offer `blob` as a download called `name`. */
export function download(name, blob) {
  const url = URL.createObjectURL(blob);
  const a = h('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** Put `text` on the clipboard (falls back to a hidden textarea). */
export async function copyText(text) {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    const area = h('textarea', { value: text, class: 'offscreen', readOnly: true });
    document.body.append(area);
    area.select();
    let ok = false;
    try {
      ok = document.execCommand('copy');
    } catch {
      ok = false;
    }
    area.remove();
    return ok;
  }
}
