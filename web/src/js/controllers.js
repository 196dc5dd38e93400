// The service's controller registry (GET /api/v1/controllers), fetched once:
// the page's only source of controller names, gains and estimates.
import { api } from './api.js';

let registry = null;  // [{name, description, source, gains, states, estimates}]
let loading = null;  // the document's request, once: {controllers, metrics}

// The whole document: the controllers and the metrics every run has (units.js reads both).
export function loadRegistry() {
  loading ??= api.controllers().then((doc) => { registry = doc.controllers; return doc; }).catch((e) => { loading = null; throw e; });
  return loading;
}

export async function loadControllers() {
  return (await loadRegistry()).controllers;
}

// The position of a controller in the registry (-1 while unknown): it picks
// the controller's colour, so that a law keeps one colour on every plot.
export function controllerIndex(name) {
  return registry ? registry.findIndex((c) => c.name === name) : -1;
}

// "> 0", "[0, 1)", "any": a gain's valid range as the docs write it.
export function rangeText(g) {
  const lo = g.low, hi = g.high;
  if (lo === null && hi === null) return 'any';
  if (hi === null) return `${g.low_open ? '>' : '≥'} ${lo}`;
  if (lo === null) return `${g.high_open ? '<' : '≤'} ${hi}`;
  return `${g.low_open ? '(' : '['}${lo}, ${hi}${g.high_open ? ')' : ']'}`;
}

// A gain's unit as `ftclab controllers --markdown` writes it: "–" for a pure
// number, "none" where the law fixes no unit (JSON null: a weight whose unit
// follows an exponent gain, a plugin's gain).
export const unitText = (unit) => (unit === null || unit === undefined ? 'none' : unit === '' ? '–' : unit);
