// A document another view hands to Submit ("use these gains" of a Pareto
// point): Submit opens it in place of the kind's default, once. Kept apart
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
