// The specs of the one-click starts (first-run.js), made from the page's
// examples (examples/index.json). Pure, so that the tests run the very same
// specs: the browser test through the button, the report test with the CLI.

// The example campaign on 200 samples.
export function campaignStart(example) {
  return { ...structuredClone(example), samples: 200 };
}

// AFTC tuned on a small budget: 20 evaluations of 16 training samples, checked
// on 300 validation samples (enough to bound the 0.99-quantile of the torque,
// docs/optimizer.md "Confidence"). It tunes the two gains that the full
// tuning moves most, the damping mu and the sliding-surface slope lambda
// (docs/optimizer.md "Results": mu 0.5 → 19.4), in the example's bounds; k1
// and k2 keep the paper's values. With all four gains, COBYLA's first steps
// from the paper's gains all broke the torque constraint and no evaluation
// was better ("no improvement"); with these two, measured with the CLI: the
// cvar of the error 0.100 → 0.0250 rad on validation (75.1% better,
// significant), success 55.0% → 83.7%, the torque's 0.99-quantile bound
// 79.7 ≤ 80 N m, in 2.7 s.
export const TUNE_START_GAINS = ['mu', 'lambda'];
export function tuneStart(example) {
  const spec = structuredClone(example);
  Object.assign(spec, { max_evaluations: 20, train_samples: 16, validation_samples: 300 });
  spec.parameters = spec.parameters.filter((p) => TUNE_START_GAINS.includes(p.name));
  return spec;
}
