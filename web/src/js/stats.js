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

// P(X ≤ k) for X ~ Binomial(n, p), summed in logs (n up to ~10⁸ stays exact enough).
function binomCdf(k, n, p) {
  if (k < 0) return 0;
  if (k >= n || p <= 0) return 1;
  if (p >= 1) return 0;
  const lp = Math.log(p), lq = Math.log1p(-p);
  let term = n * lq, sum = Math.exp(term); // P(X = 0)
  for (let i = 1; i <= k; i++) {
    term += Math.log((n - i + 1) / i) + lp - lq;
    sum += Math.exp(term);
  }
  return Math.min(1, sum);
}

// The exact (Clopper–Pearson) two-sided interval of a binomial proportion from
// k successes in n trials: [lo, hi] with P(X ≥ k | lo) = P(X ≤ k | hi) = (1 − conf)/2.
// k = 0 gives [0, 1 − ((1 − conf)/2)^(1/n)] (≈ 3.69/n at 95%).
export function clopperPearson(k, n, conf = 0.95) {
  if (!(n > 0) || k < 0 || k > n) return [NaN, NaN];
  const a = (1 - conf) / 2;
  const solve = (f) => { // f increasing in p on (0, 1): the root by bisection in log p
    let lo = -745, hi = 0;
    for (let i = 0; i < 200; i++) { const m = (lo + hi) / 2; if (f(Math.exp(m)) < 0) lo = m; else hi = m; }
    return Math.exp((lo + hi) / 2);
  };
  const lower = k === 0 ? 0 : solve((p) => (1 - binomCdf(k - 1, n, p)) - a);
  const upper = k === n ? 1 : (k === 0 ? 1 - Math.pow(a, 1 / n) : solve((p) => a - binomCdf(k, n, p)));
  return [lower, upper];
}

// Which dispersions drive a rare-event estimate: for each path, the standard
// deviation of its drawn values over the `tail` rows (the last subset level,
// or the failing rows) divided by that over the `base` rows (level 0 / stage 0,
// plain draws from the dispersions' distributions). A dispersion the failure
// does not depend on keeps its spread (ratio ≈ 1); one it depends on is
// confined (ratio → 0). Returns [{path, ratio}] sorted, most confined first;
// paths with no spread at level 0 are left out.
export function tailSpread(base, tail, paths) {
  const sd = (rs, p) => {
    const v = rs.map((r) => Number(r[p])).filter(Number.isFinite);
    if (v.length < 2) return NaN;
    const m = v.reduce((s, x) => s + x, 0) / v.length;
    return Math.sqrt(v.reduce((s, x) => s + (x - m) ** 2, 0) / (v.length - 1));
  };
  return paths.map((path) => ({ path, ratio: sd(tail, path) / sd(base, path) }))
    .filter((d) => Number.isFinite(d.ratio))
    .sort((a, b) => a.ratio - b.ratio);
}

// Bins per axis of a robustness map of n samples: B × B cells with about
// `perBin` samples each (B = ⌊√(n / perBin)⌋), at least 2 and at most `max`.
export function mapBins(n, perBin = 10, max = 12) {
  return Math.max(2, Math.min(max, Math.floor(Math.sqrt(Math.max(0, n) / perBin))));
}
