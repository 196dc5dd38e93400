// The only module that talks to the server: the /api/v1 routes of issue 5.
// Every failure becomes an ApiError carrying the server's {code, message, path}.

export class ApiError extends Error {
  constructor(status, code, message, path) {
    super(message);
    this.status = status;   // HTTP status, 0 when the server could not be reached
    this.code = code;       // e.g. "invalid_spec", "not_found", "network"
    this.path = path || ''; // JSON Pointer of the offending field, when the server names one
  }
  toString() {
    const where = this.path ? ` at ${this.path}` : '';
    return `${this.status ? 'HTTP ' + this.status + ' ' : ''}${this.code}${where}: ${this.message}`;
  }
}

const BASE = '/api/v1';
const TOKEN_KEY = 'ftclab.token';

export function getToken() { try { return localStorage.getItem(TOKEN_KEY) || ''; } catch { return ''; } }
export function setToken(t) { try { t ? localStorage.setItem(TOKEN_KEY, t) : localStorage.removeItem(TOKEN_KEY); } catch { /* private mode */ } }

// The URL of a route, for links (downloads) as well as fetches.
export function url(path, query) {
  const q = query ? new URLSearchParams(Object.entries(query).filter(([, v]) => v !== undefined && v !== '')) : null;
  return BASE + path + (q && [...q].length ? '?' + q : '');
}

async function request(method, path, { body, query, as = 'json' } = {}) {
  const headers = {};
  const token = getToken();
  if (token) headers.Authorization = 'Bearer ' + token;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let res;
  try {
    res = await fetch(url(path, query), { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  } catch (e) {
    throw new ApiError(0, 'network', `cannot reach the server (${e.message})`);
  }
  const text = await res.text();
  if (!res.ok) {
    let err = null;
    try { err = JSON.parse(text).error; } catch { /* not JSON */ }
    if (err && typeof err === 'object') throw new ApiError(res.status, err.code || 'error', err.message || text, err.path);
    throw new ApiError(res.status, 'http_' + res.status, text.slice(0, 300) || res.statusText);
  }
  if (as === 'text') return text;
  if (text === '') return null;
  try { return JSON.parse(text); } catch { throw new ApiError(res.status, 'bad_response', `${method} ${path}: the server's answer is not JSON`); }
}

export const api = {
  health: () => request('GET', '/health'),
  controllers: () => request('GET', '/controllers'),
  schemas: () => request('GET', '/schemas'),
  schema: (kind) => request('GET', `/schemas/${encodeURIComponent(kind)}`),
  listJobs: (query = {}) => request('GET', '/jobs', { query }),
  getJob: (id) => request('GET', `/jobs/${encodeURIComponent(id)}`),
  result: (id) => request('GET', `/jobs/${encodeURIComponent(id)}/result`),
  samplesCsv: (id) => request('GET', `/jobs/${encodeURIComponent(id)}/samples.csv`, { as: 'text' }),
  historyCsv: (id) => request('GET', `/jobs/${encodeURIComponent(id)}/history.csv`, { as: 'text' }),
  sampleTrace: (id, k, controller) =>
    request('GET', `/jobs/${encodeURIComponent(id)}/samples/${encodeURIComponent(k)}/trace`, { query: { controller } }),
  submit: (kind, spec, name) => request('POST', '/jobs', { body: name ? { kind, spec, name } : { kind, spec } }),
  validate: (kind, spec) => request('POST', '/validate', { body: { kind, spec } }),
  cancel: (id) => request('POST', `/jobs/${encodeURIComponent(id)}/cancel`),
  retry: (id) => request('POST', `/jobs/${encodeURIComponent(id)}/retry`),
  remove: (id) => request('DELETE', `/jobs/${encodeURIComponent(id)}`),
};

// Links for downloads: the same routes, opened by the browser.
export const links = {
  result: (id) => url(`/jobs/${encodeURIComponent(id)}/result`),
  samplesCsv: (id) => url(`/jobs/${encodeURIComponent(id)}/samples.csv`),
  historyCsv: (id) => url(`/jobs/${encodeURIComponent(id)}/history.csv`),
  sampleTrace: (id, k, controller) => url(`/jobs/${encodeURIComponent(id)}/samples/${encodeURIComponent(k)}/trace`, { controller }),
  report: (id) => url(`/jobs/${encodeURIComponent(id)}/report.html`),
};
