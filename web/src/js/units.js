// The units of metrics and scenario fields, as the service states them: the
// registry document (GET /api/v1/controllers: "metrics", each controller's
// "estimates") and the scenario schema's "x-unit" keywords
// (GET /api/v1/schemas/scenario), each fetched once. The router waits for
// them before the first view, so that format.js's lookups answer at once.
import { loadRegistry } from './controllers.js';
import { loadSchema } from './schemas.js';
import { setUnits } from './format.js';

let loaded = null;
export function loadUnits() {
  loaded ??= Promise.all([loadRegistry(), loadSchema('simulate').catch(() => null)])
    .then(([registry, schema]) => setUnits(registry, schema))
    .catch((e) => { loaded = null; throw e; });
  return loaded;
}
