// The JSON Schema of a job kind's document, from the server
// (GET /api/v1/schemas lists them, /api/v1/schemas/{kind} serves one).
// Null when the server has none for the kind, or cannot say: the editor then
// works without schema assistance.
import { api } from './api.js';

// Job kind → document kind.
export const SCHEMA_KIND = { simulate: 'scenario', montecarlo: 'campaign', tune: 'tune', compare: 'compare', falsify: 'falsify' };

let listed = null;
const loaded = new Map();

export function loadSchema(jobKind) {
  const kind = SCHEMA_KIND[jobKind];
  if (!kind) return Promise.resolve(null);
  // A failed request is asked again next time.
  listed ??= api.schemas().then((r) => new Set((r?.schemas || []).map((s) => s.kind))).catch((e) => { listed = null; throw e; });
  if (!loaded.has(kind)) {
    loaded.set(kind, listed.then((ks) => (ks.has(kind) ? api.schema(kind) : null)).catch(() => { loaded.delete(kind); return null; }));
  }
  return loaded.get(kind);
}
