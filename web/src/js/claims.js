// The source paper's claims for its 3 scenarios x 3 controllers, and whether a
// run's metrics agree with them. Mirrors core/reproduce/paper.cpp
// (paper_claim, paper_claim_holds) so that a reproduction assembled from nine
// simulate jobs reads like `ftclab reproduce`.

export const SCENARIOS = ['healthy', 'fault1', 'fault2'];
export const CONTROLLERS = ['aftc', 'ntsmc', 'ctc'];

export function claim(scenario, controller) {
  if (controller === 'aftc') return 'error within 0.01 rad';
  if (controller === 'ctc') return 'error does not converge';
  if (scenario === 'healthy') return 'error within 0.01 rad';
  if (scenario === 'fault1') return 'closed loop turns unstable';
  return 'worse than in fault 1';
}

// The source's "error within 0.01 rad" (max error after settling, in the metric's unit).
export const CLAIM_TOLERANCE = 0.01;
const within = (m) => !m.diverged && m.max_error_after_settle < CLAIM_TOLERANCE;

// runs: [{scenario, controller, metrics}]; returns true/false, or null when a
// run it depends on is missing.
export function claimHolds(runs, scenario, controller) {
  const find = (s, c) => runs.find((r) => r.scenario === s && r.controller === c && r.metrics);
  const run = find(scenario, controller);
  if (!run) return null;
  const m = run.metrics;
  if (controller === 'aftc') return within(m);
  if (controller === 'ctc') return !within(m);
  if (scenario === 'healthy') return within(m);
  if (scenario === 'fault1') return !within(m);
  const other = find('fault1', 'ntsmc');
  if (!other) return null;
  return m.diverged || (!other.metrics.diverged && m.max_error_after_settle > other.metrics.max_error_after_settle);
}

// Why a run disagrees with the source where the reproduction knows it
// (docs/reproduction.md, "Against the source's claims", which measured it):
// {short, long}, or null where no reason is recorded.
const DISAGREEMENTS = {
  'fault1/ntsmc': {
    short: 'the source reports instability; this reconstruction of NTSMC has an exact model, and its large sliding terms absorb the fault as a bounded disturbance',
    long: 'NTSMC is model-based, and in these scenarios its model is exact. Its sliding terms σ1 M̂ sig(s)^1.1 + σ2 M̂ sig(s)^0.1 are large ' +
      '(σ2 M̂ sig(s)^0.1 acts almost like a switching term of several N m), so fault 1\'s loss of 30 % and 20 % of the two actuators\' ' +
      'effectiveness is absorbed as one more bounded disturbance: the error stays tiny and nothing diverges. ' +
      'The source\'s instability is not reproduced by this reconstruction of its equations (docs/reproduction.md, "NTSMC under fault 1").',
  },
};
export const disagreement = (scenario, controller) => DISAGREEMENTS[`${scenario}/${controller}`] || null;
