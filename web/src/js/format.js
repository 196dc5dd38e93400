// Numbers, durations and times as people read them.

// The page's one number rule: `digits` significant digits, plain between 10⁻³
// and 10⁵ (a whole number there in full), engineering notation outside it:
// a mantissa in [1, 1000) times a power of ten that is a multiple of three,
// 6.8·10⁻⁴ → 680·10⁻⁶, 2.6·10⁷ → 26·10⁶. Every table, hover and sentence
// prints numbers through it.
const SUP = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };
export function num(v, digits = 3) {
  if (v === null || v === undefined || (typeof v === 'number' && Number.isNaN(v))) return '–';
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (typeof v !== 'number') return String(v);
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  // The range after rounding to `digits` (9.996·10⁻⁴ is 0.001 at three digits).
  const rounded = Number(v.toPrecision(digits)), a = Math.abs(rounded);
  if (a >= 1e-3 && a < 1e5) return Number.isInteger(v) && Math.abs(v) < 1e5 ? String(v) : rounded.toString();
  let e = 3 * Math.floor(Math.log10(Math.abs(rounded)) / 3);
  let m = Number((rounded / 10 ** e).toPrecision(digits));
  if (Math.abs(m) >= 1000) { m /= 1000; e += 3; }
  return `${m}·10${String(e).split('').map((c) => SUP[c]).join('')}`;
}

export function pct(v, digits = 1) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '–';
  return (100 * v).toFixed(digits) + '%';
}

export function interval(ci, f = pct) {
  if (!Array.isArray(ci) || ci.length !== 2) return '–';
  return `[${f(ci[0])}, ${f(ci[1])}]`;
}

export function duration(seconds) {
  if (typeof seconds !== 'number' || !Number.isFinite(seconds) || seconds < 0) return '–';
  if (seconds < 1) return '<1 s';
  const s = Math.round(seconds);
  if (s < 60) return `${s} s`;
  const m = Math.floor(s / 60), r = s % 60;
  if (m < 60) return `${m} min ${r} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}

// Server times: ISO text or seconds since the epoch.
export function time(v) {
  if (v === null || v === undefined || v === '') return '–';
  const d = typeof v === 'number' ? new Date(v < 1e12 ? v * 1000 : v) : new Date(v);
  if (Number.isNaN(d.getTime())) return String(v);
  const p = (x) => String(x).padStart(2, '0');
  return `${d.getFullYear()}-${p(d.getMonth() + 1)}-${p(d.getDate())} ${p(d.getHours())}:${p(d.getMinutes())}:${p(d.getSeconds())}`;
}

// Units, as the service states them (units.js loads them once before the
// first view): each run metric's and controller estimate's from
// GET /api/v1/controllers, each scenario field's from the "x-unit" of the
// scenario schema. "" is a pure number, or a name the service did not describe.
const units = { metrics: new Map(), gains: new Map(), schema: null };

// From the registry document ({"controllers": [{"estimates": [{metric, unit}]}],
// "metrics": [{name, unit}]}) and the scenario schema.
export function setUnits(registry, schema) {
  units.metrics = new Map();
  for (const m of registry?.metrics || []) units.metrics.set(m.name, m.unit ?? '');
  for (const c of registry?.controllers || []) for (const e of c.estimates || []) if (!units.metrics.has(e.metric)) units.metrics.set(e.metric, e.unit ?? '');
  units.gains = new Map();
  for (const c of registry?.controllers || []) for (const g of c.gains || []) units.gains.set(`${c.name}/${g.name}`, g.unit ?? '');
  units.schema = schema || null;
}

export const metricUnit = (metric) => units.metrics.get(metric) ?? '';
// A controller type's gain: "" where the law fixes no unit (a weight whose unit follows an exponent).
export const gainUnit = (controller, gain) => units.gains.get(`${controller}/${gain}`) ?? '';

// The schema nodes of the scenario field at a JSON Pointer ("/plant/link_mass_scale/1",
// "/faults/0/start"), level by level: an array element takes its array's
// items; a field of several controller types' gains reaches several nodes.
function fieldNodes(pointer, schema, visit) {
  if (!schema || typeof pointer !== 'string' || !pointer.startsWith('/')) return;
  const resolve = (n) => (n && typeof n.$ref === 'string' && n.$ref.startsWith('#/') ? n.$ref.slice(2).split('/').reduce((o, k) => o?.[k], schema) : n);
  const children = (n, token) => {
    n = resolve(n);
    if (!n || typeof n !== 'object') return [];
    return [n.properties?.[token], /^\d+$/.test(token) ? n.items : undefined,
      ...(n.allOf || []).flatMap((b) => children(b.then, token)), ...(n.anyOf || []).flatMap((b) => children(b, token))]
      .filter(Boolean).map(resolve);
  };
  let nodes = [schema];
  for (const token of pointer.slice(1).split('/').map((t) => t.replace(/~1/g, '/').replace(/~0/g, '~'))) {
    nodes = nodes.flatMap((n) => children(n, token));
    if (!nodes.length) return;
    visit(nodes);
  }
}

// The unit of a scenario field: the "x-unit" of the deepest schema node on its
// path that states one. A path that reaches several nodes (a gain of each
// controller type) has a unit only if they agree.
export function fieldUnit(pointer, schema = units.schema) {
  let unit = '';
  fieldNodes(pointer, schema, (nodes) => {
    const stated = new Set(nodes.flatMap((n) => [n, ...(n.anyOf || [])]).filter((n) => typeof n['x-unit'] === 'string').map((n) => n['x-unit']));
    if (stated.size) unit = stated.size === 1 ? [...stated][0] : '';
  });
  return unit;
}

// The default of a scenario field as the schema states it (the C++ structs'
// defaults, docs/scenario.md): `fallback` without the schema, or where the
// field has none or its nodes disagree.
export function fieldDefault(pointer, fallback = undefined, schema = units.schema) {
  let found = fallback, levels = 0;
  fieldNodes(pointer, schema, (nodes) => {
    levels++;
    const stated = new Set(nodes.filter((n) => n.default !== undefined && typeof n.default !== 'object').map((n) => n.default));
    found = stated.size === 1 ? [...stated][0] : fallback;
  });
  return typeof pointer === 'string' && levels === pointer.split('/').length - 1 ? found : fallback;
}

// A table column or axis: a JSON Pointer is a scenario field, any other name a metric.
export const columnUnit = (name) => (typeof name === 'string' && name.startsWith('/') ? fieldUnit(name) : metricUnit(name));
// "max_torque [N m]"; the bare label for a pure number.
export const withUnitLabel = (label, unit) => (unit ? `${label} [${unit}]` : label);
// "0.0123 rad": a value in the number rule with its unit.
export const quantity = (v, unit, digits = 3) => `${num(v, digits)}${unit && num(v, digits) !== '–' ? ` ${unit}` : ''}`;

// An objective or constraint aggregate as the tuning views name it:
// "quantile(0.95) of max_error_after_settle", with " [rad]" when asked.
export function aggregateName(o, withUnit = false) {
  if (!o) return 'objective';
  const u = withUnit ? metricUnit(o.metric) : '';
  return `${o.aggregate || ''}${o.alpha ? '(' + o.alpha + ')' : ''} of ${o.metric || 'metric'}${u ? ` [${u}]` : ''}`;
}

// A probability or a count: the number rule with two significant digits.
export const sci = (v, digits = 2) => num(v, digits);

// A job's rate in its progress unit (docs/api.md: simulations, samples or
// evaluations; a simulation is one closed-loop run): "12.5 runs/s".
const RATE_UNIT = { simulations: 'runs', samples: 'samples', evaluations: 'evaluations' };
export function rateText(progress) {
  if (!progress || typeof progress.rate !== 'number') return '–';
  return `${num(progress.rate)} ${RATE_UNIT[progress.unit] || 'runs'}/s`;
}

// A finished job's wall time (finished_at − started_at), in seconds; NaN without both.
export function wallSeconds(job) {
  const t = (v) => (v === null || v === undefined || v === '' ? NaN : typeof v === 'number' ? (v < 1e12 ? v * 1000 : v) : Date.parse(v));
  return (t(job.finished_at ?? job.finished) - t(job.started_at ?? job.started)) / 1000;
}

// A drawn value of a sample: a seed (an integer up to 2⁶⁴, beyond a double's
// 2⁵³) exactly, from its text in samples.csv when the page has it; any other
// value with `digits` significant digits.
export const isSeedPath = (path) => /\/seed$/.test(path);
export function drawnValue(path, v, text = null, digits = 4) {
  if (isSeedPath(path)) {
    if (typeof text === 'string' && /^\d+$/.test(text.trim())) return text.trim();
    if (typeof v === 'number' && Number.isFinite(v)) return BigInt(Math.round(v)).toString();
    return num(v);
  }
  return num(v, digits);
}
