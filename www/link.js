//! The link: the page's state in the URL hash, short. It holds only the
//! controls the user changed from their defaults, one `id=value` part
//! each, in the units the page shows (`#input-0=230&map-log=1&embed`);
//! controls.js knows the defaults. Links of the older form
//! (`#state=<analysis request JSON>&map=…&spec=…&budget=…`) are still
//! read. Every committed pose change is a history entry (Back/Forward
//! move through them); typing replaces the entry it started.

import { Reader } from './form.js';
import { mapLinkPart } from './map.js';
import { specLinkPart } from './spec.js';
import { budgetLinkPart } from './budget.js';
import * as controls from './controls.js';
import { state } from './state.js';

const LEGACY = new Set(['state', 'map', 'spec', 'budget']);
const CONTROL_ID = /^[a-z][a-z0-9-]{0,40}$/;

/**
 * Parse the location hash. Never throws; whatever it cannot read becomes
 * a problem message. `controls` lists the `[id, text]` parts; which ids
 * the page has is checked when they are applied.
 */
export function parseLink() {
  const out = { embed: false, state: null, map: null, spec: null, budget: null, controls: [], problems: [] };
  const search = new URLSearchParams(location.search);
  if (search.has('embed')) out.embed = true;
  const raw = location.hash.replace(/^#/, '');
  if (!raw) return out;
  let unknown = 0;
  for (const part of raw.split('&')) {
    if (!part) continue;
    const eq = part.indexOf('=');
    const key = eq < 0 ? part : part.slice(0, eq);
    let value = eq < 0 ? '' : part.slice(eq + 1);
    try {
      value = decodeURIComponent(value);
    } catch {
      out.problems.push(`the “${key.slice(0, 20)}” part of the link is not valid percent-encoding`);
      continue;
    }
    if (key === 'embed') out.embed = true;
    else if (LEGACY.has(key)) {
      try {
        const parsed = JSON.parse(value);
        if (!parsed || typeof parsed !== 'object' || Array.isArray(parsed)) throw new Error('not an object');
        out[key] = parsed;
      } catch {
        out.problems.push(`the link's “${key}” is not a JSON object`);
      }
    } else if (eq > 0 && CONTROL_ID.test(key) && value.length <= 200) out.controls.push([key, value]);
    else unknown += 1;
  }
  if (unknown) out.problems.push('the link has parts this page does not understand (expected control=value parts, or #state=…&map=…&spec=…&budget=…, and embed)');
  return out;
}

/** A control's value in a link: percent-encoded, commas kept. */
const encode = (text) => encodeURIComponent(text).replace(/%2C/g, ',');

/** The hash of the page's current state: the changed controls, and embed. */
export function currentHash() {
  const parts = controls.changed().map(([id, text]) => `${id}=${encode(text)}`);
  if (state.embed) parts.push('embed');
  return parts.length ? `#${parts.join('&')}` : '';
}

let hashTimer = 0;
let entryPose = null; // the analysis request of the current history entry (JSON), null: not written yet
let entryCommitted = true; // whether that entry holds a committed pose (the next pose change makes a new entry)
let commitPending = false;
let written = null; // the hash this page last wrote or applied

/**
 * Keep the link in the URL current. history.replaceState costs a few
 * milliseconds in Chromium, so while the user types it runs once, 250 ms
 * after the last change; flushHash() writes it at once (copy link).
 */
export function writeHash() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(flushHash, 250);
}

/**
 * The pose the page shows next is committed (a field's change event, a
 * click or Enter on the map): the entry it is written to is kept, and the
 * pose change after it starts a new one.
 */
export function commit() {
  commitPending = true;
  writeHash();
}

/** Write the link now: a new history entry when the pose changed after a commit, else the current one. */
export function flushHash() {
  clearTimeout(hashTimer);
  if (!state.booted || !state.analysisRequest) return;
  const hash = currentHash();
  const pose = JSON.stringify(state.analysisRequest);
  const url = hash || location.pathname + location.search;
  if (entryPose !== null && pose !== entryPose && entryCommitted) {
    history.pushState(null, '', url);
    entryCommitted = false;
  } else if (location.hash !== hash) history.replaceState(null, '', url);
  entryPose = pose;
  written = location.hash;
  if (commitPending) {
    entryCommitted = true;
    commitPending = false;
  }
}

/**
 * Whether the location's hash is not the one this page wrote (Back,
 * Forward, an edited address): then it is applied, and the entry it names
 * is the committed state of the page.
 */
export function navigated() {
  if (location.hash === written) return false;
  written = location.hash;
  entryPose = null;
  entryCommitted = true;
  commitPending = false;
  return true;
}

/**
 * The page's state as request JSON (SI): the analysis request, the map's
 * controls, the Specification and Error budget panels' parts — what the
 * older links held, for tests and tools.
 */
export function parts() {
  return { state: state.analysisRequest, map: mapLinkPart(new Reader()), spec: specLinkPart(), budget: budgetLinkPart() };
}
