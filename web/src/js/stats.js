// Small numeric helpers the plots need, kept free of the DOM so Node tests them.

// Empirical CDF of finite values; `total` (all runs, including diverged ones
// whose value is not finite) is the denominator, so a curve that never reaches
// 1 shows the share of runs that had no finite error.
export function ecdf(values, total = values.length) {
  const x = values.filter(Number.isFinite).sort((a, b) => a - b);
  const y = x.map((_, i) => (i + 1) / total);
  return { x, y };
}

// Min/max decimation: at most ~2*buckets points that keep every peak, so that
// a 20 s run at 10 ms rows plots fast without hiding an error spike.
export function decimate(t, ys, buckets = 1500) {
  const n = t.length;
  if (n <= 2 * buckets) return { t, ys };
  const keep = [];
  const size = n / buckets;
  for (let b = 0; b < buckets; b++) {
    const lo = Math.floor(b * size), hi = Math.min(n, Math.floor((b + 1) * size));
    const idx = new Set([lo]);
    for (const y of ys) {
      let imin = lo, imax = lo;
      for (let i = lo; i < hi; i++) {
        if (y[i] < y[imin]) imin = i;
        if (y[i] > y[imax]) imax = i;
      }
      idx.add(imin); idx.add(imax);
    }
    keep.push(...[...idx].sort((a, b) => a - b));
  }
  if (keep[keep.length - 1] !== n - 1) keep.push(n - 1);
  const uniq = [...new Set(keep)];
  return { t: uniq.map((i) => t[i]), ys: ys.map((y) => uniq.map((i) => y[i])) };
}

export function bestSoFar(values) {
  let best = Infinity;
  return values.map((v) => (Number.isFinite(v) && v < best ? (best = v) : best === Infinity ? NaN : best));
}

// Bin index of v in [lo, hi] split into `bins` (log spacing when asked); the
// top edge belongs to the last bin, like the core's bin_index.
export function binIndex(v, lo, hi, bins, log = false) {
  const a = log ? Math.log(lo) : lo, b = log ? Math.log(hi) : hi, x = log ? Math.log(v) : v;
  if (!(b > a)) return 0;
  const k = Math.floor(((x - a) / (b - a)) * bins);
  return Math.max(0, Math.min(bins - 1, k));
}

// Success rate over two dispersed columns of samples.csv rows, for one
// controller: the same layout as summary.json's robustness_map
// ({x: {path, edges}, y: {...}, bins[i][k] = {count, successes, rate}}).
// `ranges` maps a path to {low, high, log} from the spec; when absent the
// observed range is used.
export function robustnessMap(rows, controller, xPath, yPath, bins = 12, ranges = {}) {
  const mine = rows.filter((r) => r.controller === controller && r.error === '' && r.success !== '');
  const axis = (path) => {
    const vals = mine.map((r) => Number(r[path])).filter(Number.isFinite);
    const r = ranges[path] || {};
    let lo = Number.isFinite(r.low) ? r.low : Math.min(...vals);
    let hi = Number.isFinite(r.high) ? r.high : Math.max(...vals);
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (!(hi > lo)) hi = lo + 1;
    const log = !!r.log && lo > 0;
    const edges = [];
    for (let k = 0; k <= bins; k++) {
      const t = k / bins;
      edges.push(log ? Math.exp(Math.log(lo) + t * (Math.log(hi) - Math.log(lo))) : lo + t * (hi - lo));
    }
    return { path, bins, scale: log ? 'log' : 'linear', edges, lo, hi, log };
  };
  const ax = axis(xPath), ay = axis(yPath);
  const cells = Array.from({ length: bins }, () => Array.from({ length: bins }, () => ({ count: 0, successes: 0, rate: null })));
  for (const r of mine) {
    const x = Number(r[xPath]), y = Number(r[yPath]);
    if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
    const c = cells[binIndex(x, ax.lo, ax.hi, bins, ax.log)][binIndex(y, ay.lo, ay.hi, bins, ay.log)];
    c.count++;
    if (r.success === 'true') c.successes++;
  }
  for (const col of cells) for (const c of col) c.rate = c.count ? c.successes / c.count : null;
  const strip = ({ path, bins: b, scale, edges }) => ({ path, bins: b, scale, edges });
  return { x: strip(ax), y: strip(ay), bins: cells };
}

// The best so far, restarted where the round changes (adversarial rounds
// tune on growing training sets: objectives of two rounds do not compare).
export function bestSoFarPerRound(values, rounds) {
  const out = [];
  let start = 0;
  for (let i = 1; i <= values.length; i++) {
    if (i === values.length || rounds[i] !== rounds[start]) {
      out.push(...bestSoFar(values.slice(start, i)));
      start = i;
    }
  }
  return out;
}
