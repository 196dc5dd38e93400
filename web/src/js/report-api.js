// The api.js of a report file (`ftclab report`, GET /api/v1/jobs/{id}/report.html):
// the same exports, answered from the job's documents embedded in the file
// (the <script id="ftclab-report-data"> element), so that the page's own views
// render the report without a server. build.mjs bundles the report with every
// import of './api.js' bound to this module (except the one below, for ApiError).
// What needs the server (submitting, cancelling, replaying a sample the file
// does not hold) is refused with an ApiError that says so.
import { ApiError } from './api.js';

export { ApiError };

// {job, result, samples_csv?, history_csv?, traces: {"sample|controller": trace},
//  controllers, scenario_schema, omitted: {name: why}, generated: {by, at, from}}; null in the bare template.
export const reportData = (() => {
  const el = typeof document !== 'undefined' ? document.getElementById('ftclab-report-data') : null;
  try { return el ? JSON.parse(el.textContent) : null; } catch { return null; }
})();

const OPEN_IN_FTCLAB = 'this report is a file without a server: open the job in ftclab for this';

export function getToken() { return ''; }
export function setToken() { /* no server, no token */ }
export function url() { return '#'; }

const traceKey = (k, controller) => `${k}|${controller || ''}`;
// Whether the file holds sample k's replay with that controller.
export function hasTrace(k, controller) {
  return !!reportData?.traces?.[traceKey(k, controller)];
}

const answer = (value, what) => {
  if (value !== undefined && value !== null) return Promise.resolve(value);
  const why = reportData?.omitted?.[what];
  return Promise.reject(new ApiError(404, 'not_in_report', why ? `${what} is not in this report: ${why}` : `${what} is not in this report`));
};

const known = {
  health: () => Promise.resolve({ status: 'report' }),
  controllers: () => answer(reportData?.controllers, 'the controller registry'),
  // The scenario schema only: its "x-unit" keywords are the fields' units (units.js).
  schemas: () => Promise.resolve({ schemas: reportData?.scenario_schema ? [{ kind: 'scenario' }] : [] }),
  schema: (kind) => (kind === 'scenario' ? answer(reportData?.scenario_schema, 'the scenario schema')
    : Promise.reject(new ApiError(404, 'not_in_report', `the ${kind} schema is not in this report`))),
  getJob: () => answer(reportData?.job, 'the job'),
  result: () => answer(reportData?.result, 'the result'),
  samplesCsv: () => answer(reportData?.samples_csv, 'samples.csv'),
  historyCsv: () => answer(reportData?.history_csv, 'history.csv'),
  sampleTrace: (id, k, controller) => {
    const doc = reportData?.traces?.[traceKey(k, controller)];
    if (doc) return Promise.resolve(doc);
    return Promise.reject(new ApiError(404, 'not_in_report',
      `this report holds the replays of the samples its tables list first; sample ${k}${controller ? ` with ${controller}` : ''} is not one of them: ${OPEN_IN_FTCLAB} (replay)`));
  },
};

// Every other call (submit, cancel, validate, and any the page adds) needs the server.
export const api = new Proxy(known, {
  get: (target, name) => target[name] || (() => Promise.reject(new ApiError(0, 'offline_report', `${String(name)}: ${OPEN_IN_FTCLAB}`))),
});

// Download links: blob URLs of the embedded documents (no request leaves the file).
const blobs = new Map();
function blobUrl(key, make, type) {
  if (!blobs.has(key)) {
    const text = make();
    blobs.set(key, text === undefined || text === null ? '#' : URL.createObjectURL(new Blob([text], { type })));
  }
  return blobs.get(key);
}
const jsonText = (doc) => (doc === undefined || doc === null ? null : JSON.stringify(doc, null, 2) + '\n');

export const links = {
  result: () => blobUrl('result', () => jsonText(reportData?.result), 'application/json'),
  samplesCsv: () => blobUrl('samples', () => reportData?.samples_csv, 'text/csv'),
  historyCsv: () => blobUrl('history', () => reportData?.history_csv, 'text/csv'),
  sampleTrace: (id, k, controller) => blobUrl(`trace ${traceKey(k, controller)}`, () => jsonText(reportData?.traces?.[traceKey(k, controller)]), 'application/json'),
  report: () => '#',  // this file (report.html hides the link)
};
