//! The link: the page's state in the URL hash (`#state=<analysis request
//! JSON>&map=<map controls JSON>&spec=<Specification panel JSON>&budget=<Error
//! budget panel JSON>&embed`),
//! read at load and on hashchange, written (debounced) after every
//! analysis and every change of the map or the spec.

import { Reader } from './form.js';
import { mapLinkPart } from './map.js';
import { specLinkPart } from './spec.js';
import { budgetLinkPart } from './budget.js';
import { state } from './state.js';

/**
 * Parse the location hash: `#state=<analysis request JSON>&map=<JSON>&spec=<JSON>&budget=<JSON>&embed`.
 * Never throws; whatever it cannot read becomes a problem message.
 */
export function parseLink() {
  const out = { embed: false, state: null, map: null, spec: null, budget: null, problems: [] };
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
    else if (key === 'state' || key === 'map' || key === 'spec' || key === 'budget') {
      try {
        const parsed = JSON.parse(value);
        if (!parsed || typeof parsed !== 'object' || Array.isArray(parsed)) throw new Error('not an object');
        out[key] = parsed;
      } catch {
        out.problems.push(`the link's “${key}” is not a JSON object`);
      }
    } else unknown += 1;
  }
  if (unknown) out.problems.push('the link has parts this page does not understand (expected #state=…&map=…&spec=…&budget=…&embed)');
  return out;
}

let hashTimer = 0;

/**
 * Keep the link in the URL current. history.replaceState costs a few
 * milliseconds in Chromium, so while the user types it runs once, 250 ms
 * after the last change; flushHash() writes it at once (copy link).
 */
export function writeHash() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(flushHash, 250);
}

/** Write the link now. */
export function flushHash() {
  clearTimeout(hashTimer);
  if (!state.booted || !state.analysisRequest) return;
  const map = mapLinkPart(new Reader());
  const parts = [`state=${encodeURIComponent(JSON.stringify(state.analysisRequest))}`];
  if (map) parts.push(`map=${encodeURIComponent(JSON.stringify(map))}`);
  const spec = specLinkPart();
  if (spec) parts.push(`spec=${encodeURIComponent(JSON.stringify(spec))}`);
  const budget = budgetLinkPart();
  if (budget) parts.push(`budget=${encodeURIComponent(JSON.stringify(budget))}`);
  if (state.embed) parts.push('embed');
  const hash = `#${parts.join('&')}`;
  if (location.hash !== hash) history.replaceState(null, '', hash);
}

