// The ready-made specs for the submit form, copied from the repository's
// examples/ by build.mjs into examples/index.json: [{id, title, kind, spec}].
let cache = null;

export async function loadExamples() {
  if (!cache) {
    cache = fetch('examples/index.json').then((r) => {
      if (!r.ok) throw new Error(`examples/index.json: HTTP ${r.status}`);
      return r.json();
    }).catch((e) => { cache = null; throw e; });
  }
  return cache;
}
