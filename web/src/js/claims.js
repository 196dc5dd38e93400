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

const within = (m) => !m.diverged && m.max_error_after_settle < 0.01;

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
