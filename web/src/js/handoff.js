// A document another view hands to Submit ("use these gains" of a tune, a
// Pareto point or a compare): Submit opens it in place of the kind's default, once. Kept apart
// from submit-view.js so that views importing it stay loadable in Node.
let pending = null;

export function openInSubmit(kind, spec, title = '') {
  pending = { kind, spec, title };
  location.hash = '#/submit';
}

export function takeHandoff() {
  const d = pending;
  pending = null;
  return d;
}

// A campaign (montecarlo) spec that runs the tuning campaign with these gains
// set on its scenario's controller, on as many samples as the validation.
export function campaignWithGains(result, gains) {
  const spec = structuredClone(result.spec.campaign);
  spec.scenario = scenarioWithGains(result, gains);
  delete spec.controllers;  // the default: the scenario's controller, with these gains
  spec.samples = result.spec.validation_samples || spec.samples || 1000;
  return spec;
}

// The tuning campaign's nominal scenario with the tuned controller on these
// gains (as `ftclab tune --write-scenario` writes the knee's).
export function scenarioWithGains(result, gains) {
  const sc = structuredClone(result.spec.campaign.scenario || {});
  const type = result.controller || result.spec.controller;
  const own = sc.controller?.type === type ? sc.controller.gains : {};
  sc.controller = { ...sc.controller, type, gains: { ...own, ...gains } };
  return sc;
}

// A campaign (montecarlo) spec of a compare job's tuned contenders: its
// campaign with every contender's `contender` object (`<controller>_tuned`
// with all of its type's gains, the tuned ones at their best) as a named
// contender, so that one campaign runs them all on the same samples, on as
// many samples as the validation.
// The contenders come first in the document, where the editor opens.
export function campaignOfContenders(result) {
  const { controllers: _, samples, ...rest } = structuredClone(result.spec.campaign);
  return { controllers: (result.contenders || []).map((c) => c.contender).filter(Boolean),
    samples: result.spec.validation_samples || samples || 1000, ...rest };
}
