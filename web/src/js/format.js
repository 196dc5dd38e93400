// Numbers, durations and times as people read them.

export function num(v, digits = 3) {
  if (v === null || v === undefined || (typeof v === 'number' && Number.isNaN(v))) return '–';
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (typeof v !== 'number') return String(v);
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(digits - 1);
  return Number(v.toPrecision(digits)).toString();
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

// Units of the run metrics, as core/sim/metrics.hpp documents them; a metric
// not listed (a controller's estimate, a ratio) has none.
export const METRIC_UNITS = {
  max_error_after_settle: 'rad', rms_error_after_settle: 'rad', final_error: 'rad',
  iae: 'rad s', itae: 'rad s²', max_torque: 'N m', control_energy: 'N² m² s',
  torque_variation: 'N m', base_angle_max: 'rad', base_angle_final: 'rad', diverged_at: 's',
};
export const metricUnit = (metric) => METRIC_UNITS[metric] || '';

// An objective or constraint aggregate as the tuning views name it:
// "quantile(0.95) of max_error_after_settle", with " [rad]" when asked.
export function aggregateName(o, withUnit = false) {
  if (!o) return 'objective';
  const u = withUnit ? metricUnit(o.metric) : '';
  return `${o.aggregate || ''}${o.alpha ? '(' + o.alpha + ')' : ''} of ${o.metric || 'metric'}${u ? ` [${u}]` : ''}`;
}

// A probability or a count in scientific notation as engineers write it:
// 6.35·10⁻⁷, 2.6·10⁷; values in [0.01, 1e4) stay plain (0.25, 1280).
const SUP = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };
export function sci(v, digits = 2) {
  if (typeof v !== 'number' || Number.isNaN(v)) return '–';
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 0.01 && a < 1e4) return Number(v.toPrecision(digits)).toString();
  const [m, e] = v.toExponential(digits - 1).split('e');
  return `${Number(m)}·10${String(Number(e)).split('').map((c) => SUP[c]).join('')}`;
}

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
