// A stand-in for `ftclab serve`, for developing and checking the page without
// the C++ server: serves the built page and the /api/v1 routes of issue 5 from
// canned documents made by the real CLI (fixtures/, see make-fixtures.sh).
// Jobs run on a timer (an hour for jobs named *long* or *live*). Usage: node test/mock-server.mjs [--port 8090] [--web dist]
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { traceFromCsv } from '../src/js/trace.js';

const here = path.dirname(fileURLToPath(import.meta.url));
const fx = (name) => fs.readFileSync(path.join(here, 'fixtures', name), 'utf8');
const KINDS = ['simulate', 'montecarlo', 'tune', 'falsify'];
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.png': 'image/png' };

class Invalid extends Error { constructor(path, message) { super(message); this.path = path; } }

// A few of the core's checks, enough to show errors next to their field.
function validate(kind, spec) {
  if (!KINDS.includes(kind)) throw new Invalid('/kind', `must be one of ${KINDS.join(', ')}, got '${kind}'`);
  if (!spec || typeof spec !== 'object' || Array.isArray(spec)) throw new Invalid('/spec', 'must be an object');
  const scenario = kind === 'simulate' ? spec : kind === 'montecarlo' ? spec.scenario || {} : kind === 'tune' ? spec.campaign?.scenario || {} : spec.scenario || {};
  const base = kind === 'simulate' ? '/spec' : kind === 'montecarlo' ? '/spec/scenario' : '/spec/campaign/scenario';
  const dt = scenario.simulation?.dt;
  if (dt !== undefined && !(typeof dt === 'number' && dt >= 1e-6)) throw new Invalid(`${base}/simulation/dt`, `must be >= 1e-06, got ${JSON.stringify(dt)}`);
  (scenario.faults || []).forEach((f, i) => {
    if (typeof f.effectiveness === 'number' && (f.effectiveness < 0 || f.effectiveness > 1))
      throw new Invalid(`${base}/faults/${i}/effectiveness`, `must be in [0, 1], got ${f.effectiveness}`);
  });
  if (kind === 'montecarlo') {
    // A rare-event estimator or a Sobol' design sets its own sample count.
    if (!rareKind(spec) && (!Number.isInteger(spec.samples) || spec.samples < 1 || spec.samples > 1e6)) throw new Invalid('/spec/samples', `must be an integer in [1, 1000000], got ${spec.samples}`);
    (spec.dispersions || []).forEach((d, i) => {
      if (/effectiveness$/.test(d.path) && (d.high > 1 || d.low < 0))
        throw new Invalid(`/spec/dispersions/${i}/${d.high > 1 ? 'high' : 'low'}`, `the support reaches ${d.high > 1 ? d.high : d.low}, where ${d.path}: must be in [0, 1]`);
    });
  }
  // A multi-objective tune (`objectives`) is budgeted by population and generations.
  if (kind === 'tune' && !spec.objectives && !(spec.max_evaluations >= 1)) throw new Invalid('/spec/max_evaluations', 'must be >= 1');
  if (kind === 'tune' && spec.objectives && !(spec.population >= 4)) throw new Invalid('/spec/population', 'must be >= 4');
  return spec;
}

// A campaign with a subset estimator or a Sobol' design is answered with the real CLI's tiny
// campaign of make-reliability-fixtures.sh ('subset', 'importance', 'sobol'); others with the 40-sample one.
const rareKind = (spec) => (['subset', 'importance'].includes(spec.estimator?.method) ? spec.estimator.method : spec.sensitivity?.method === 'sobol' ? 'sobol' : null);
const campaignFixture = (j, what) => `campaign-${rareKind(j.spec) ? rareKind(j.spec) + '-' : ''}${what}`;
const campaignRuns = (spec) => {
  const n = (spec.controllers || ['aftc']).length, e = spec.estimator || {};
  if (rareKind(spec) === 'subset') return n * (e.max_levels ?? 20) * (e.samples_per_level ?? 1000);
  if (rareKind(spec) === 'importance') return n * ((e.max_stages ?? 20) * (e.samples_per_stage ?? 1000) + (e.samples ?? 1000));
  if (rareKind(spec) === 'sobol') return n * (spec.sensitivity.base_samples ?? 512) * ((spec.dispersions || []).length + 2);
  return n * spec.samples;
};

const reproduction = JSON.parse(fx('reproduction.json'));
// The documents' JSON Schemas, as `ftclab schema KIND` prints them (fixtures/KIND.schema.json).
const schemas = Object.fromEntries(fs.readdirSync(path.join(here, 'fixtures')).filter((f) => f.endsWith('.schema.json'))
  .map((f) => [f.replace(/\.schema\.json$/, ''), JSON.parse(fx(f))]));
// The registry as `ftclab controllers` prints it (fixtures/controllers.json):
// the built-in laws with their gains, estimates and units, and the run metrics.
const mockControllers = JSON.parse(fx('controllers.json'));
const paperFaults = { healthy: [], fault1: [0.7, 0.8], fault2: [0.48, 0.32] };
// The paper's planar 2-link robot, as the server describes it (`robot` of a result or a replayed trace).
const { robot: paperRobot, metrics: fault2Metrics } = JSON.parse(fx('simulate-fault2-result.json'));
// A job named *spatial* is the 3-D arm of make-spatial-fixture.mjs (result with its trace);
// one named *legacy* is a result from a server before the robot view (no `robot`).
function simulateResult(j) {
  if (/spatial/.test(j.name)) return JSON.parse(fx('simulate-spatial-result.json'));
  const eff = (j.spec.faults || []).map((f) => f.effectiveness);
  const scenario = Object.keys(paperFaults).find((s) => JSON.stringify(paperFaults[s]) === JSON.stringify(eff));
  const run = reproduction.find((r) => r.scenario === scenario && r.controller === (j.spec.controller?.type || 'aftc'));
  return { metrics: run ? run.metrics : fault2Metrics, ...(/legacy/.test(j.name) ? {} : { robot: paperRobot }) };
}

export function startMock({ port = 0, web = path.join(here, '..', 'dist'), jobSeconds = 2 } = {}) {
  const jobs = new Map();
  let next = 1;
  const now = () => new Date().toISOString();

  const total = (kind, spec) => kind === 'montecarlo' ? campaignRuns(spec)
    : kind === 'tune' ? (spec.objectives ? spec.population * ((spec.generations ?? 20) + 1) : spec.max_evaluations) : 1;
  // A multi-objective tune is answered with the real CLI's Pareto run of 2 or 3 objectives (make-pareto-fixture.sh).
  const tuneFixture = (j, what) => `tune-${j.spec.objectives ? `pareto${j.spec.objectives.length === 3 ? '3' : ''}-` : ''}${what}`;
  // As the real server: the job document has its spec, lists do not (docs/api.md).
  const view = (j, withSpec = false) => {
    const { spec, timer, ...rest } = j;
    return withSpec ? { ...rest, spec } : rest;
  };
  // A job named *long* or *live* runs for an hour, so that the tests that
  // act on a running job find it running however slow the machine is.
  const schedule = (j) => {
    const seconds = /long|live/.test(j.name || '') ? 3600 : jobSeconds;
    j.timer = setTimeout(() => {
      j.status = 'running'; j.started_at = now();
      const t0 = Date.now();
      const step = () => {
        if (j.status !== 'running') return;
        const f = Math.min(1, (Date.now() - t0) / (seconds * 1000));
        const done = Math.round(f * j.progress.total);
        const el = (Date.now() - t0) / 1000;
        j.progress = { done, total: j.progress.total, fraction: f, rate: el > 0 ? done / el : 0, eta_seconds: f > 0 ? el * (1 - f) / f : null };
        if (f >= 1) {
          if (/fail/.test(j.name || '')) { j.status = 'failed'; j.error = { code: 'internal', message: 'the mock fails jobs named *fail*' }; }
          else j.status = 'succeeded';
          j.finished_at = now();
        } else j.timer = setTimeout(step, 150);
      };
      step();
    }, 300);
  };

  const send = (res, status, body, type = 'application/json', headers = {}) => {
    res.writeHead(status, { 'Content-Type': type, ...headers });
    res.end(typeof body === 'string' || Buffer.isBuffer(body) ? body : JSON.stringify(body));
  };
  const fail = (res, status, code, message, p) => send(res, status, { error: { code, message, ...(p ? { path: p } : {}) } });
  const readBody = (req) => new Promise((resolve) => { let b = ''; req.on('data', (c) => (b += c)); req.on('end', () => resolve(b)); });

  async function api(req, res, parts, query) {
    const [route, id, sub, k, sub2] = parts;
    if (route === 'health') return send(res, 200, { status: 'ok', kinds: ['simulate', 'montecarlo', 'tune'] });
    if (route === 'controllers') return send(res, 200, mockControllers);
    if (route === 'schemas' && !id) return send(res, 200, { schemas: Object.keys(schemas).sort().map((kind) => ({ kind, url: `/api/v1/schemas/${kind}` })) });
    if (route === 'schemas') return schemas[id] ? send(res, 200, schemas[id]) : fail(res, 404, 'not_found', `no schema for "${id}"`);
    if (route === 'validate' && req.method === 'POST') {
      let body;
      try { body = JSON.parse(await readBody(req)); } catch { return fail(res, 400, 'bad_json', 'the body is not JSON'); }
      try { return send(res, 200, { kind: body.kind, spec: validate(body.kind, body.spec) }); } catch (e) { return fail(res, 400, 'invalid_spec', e.message, e.path); }
    }
    if (route !== 'jobs') return fail(res, 404, 'not_found', `no route ${req.url}`);
    if (!id && req.method === 'POST') {
      let body;
      try { body = JSON.parse(await readBody(req)); } catch { return fail(res, 400, 'bad_json', 'the body is not JSON'); }
      try { validate(body.kind, body.spec); } catch (e) { return fail(res, 400, 'invalid_spec', e.message, e.path); }
      const j = { id: String(next++), kind: body.kind, name: body.name || '', status: 'queued', spec: body.spec,
        progress: { done: 0, total: total(body.kind, body.spec), fraction: 0, rate: 0, eta_seconds: null },
        created_at: now(), started_at: null, finished_at: null, error: null };
      // Campaigns as a server with --executor slurm shows them.
      if (body.kind === 'montecarlo') j.executor = { kind: 'slurm', jobs: ['41', '42'], workdir: '/shared/ftclab/x-job-' + j.id, shards: 4 };
      jobs.set(j.id, j);
      schedule(j);
      return send(res, 201, view(j), 'application/json', { Location: `/api/v1/jobs/${j.id}` });
    }
    if (!id) {
      let list = [...jobs.values()].reverse();
      if (query.get('status')) list = list.filter((j) => j.status === query.get('status'));
      if (query.get('kind')) list = list.filter((j) => j.kind === query.get('kind'));
      const off = Number(query.get('offset') || 0), lim = Number(query.get('limit') || 50);
      return send(res, 200, { jobs: list.slice(off, off + lim).map(view), total: list.length });
    }
    const j = jobs.get(id);
    if (!j) return fail(res, 404, 'not_found', `no job ${id}`);
    const finished = !['queued', 'running'].includes(j.status);
    if (!sub && req.method === 'GET') return send(res, 200, view(j, true));
    if (!sub && req.method === 'DELETE') {
      if (!finished) return fail(res, 409, 'conflict', `job ${id} is ${j.status}: cancel it first`);
      jobs.delete(id);
      return send(res, 204, '');
    }
    if (sub === 'cancel' && req.method === 'POST') {
      if (finished) return fail(res, 409, 'conflict', `job ${id} already ${j.status}`);
      clearTimeout(j.timer); j.status = 'cancelled'; j.finished_at = now();
      return send(res, 200, view(j));
    }
    if (sub === 'retry' && req.method === 'POST') {
      if (!['failed', 'cancelled', 'interrupted'].includes(j.status)) return fail(res, 409, 'conflict', `job ${id} is ${j.status}`);
      Object.assign(j, { status: 'queued', error: null, finished_at: null, progress: { ...j.progress, done: 0, fraction: 0 } });
      schedule(j);
      return send(res, 200, view(j));
    }
    if (!finished || j.status !== 'succeeded') return fail(res, 409, 'not_finished', `job ${id} is ${j.status}`);
    if (sub === 'result') {
      if (j.kind === 'montecarlo') return send(res, 200, fx(campaignFixture(j, 'summary.json')));
      if (j.kind === 'simulate') return send(res, 200, simulateResult(j));
      if (j.kind === 'tune') return send(res, 200, fx(tuneFixture(j, 'result.json')));
      return send(res, 200, { kind: j.kind, note: 'the mock has no falsify result' });
    }
    if (sub === 'samples.csv' && j.kind === 'montecarlo') return send(res, 200, fx(campaignFixture(j, 'samples.csv')), 'text/csv');
    if (sub === 'history.csv' && j.kind === 'tune') return send(res, 200, fx(tuneFixture(j, 'history.csv')), 'text/csv');
    if (sub === 'samples' && sub2 === 'trace') {
      if (j.kind === 'simulate') return send(res, 200, { sample: 0, ...simulateResult(j), ...traceFromCsv(fx('simulate-fault2.csv')) });
      if (j.kind !== 'montecarlo') return fail(res, 404, 'not_found', 'no samples');
      if (!/^\d+$/.test(k) || Number(k) >= 40) return fail(res, 404, 'not_found', `no sample ${k}`);
      if (!['aftc', 'ntsmc', 'ctc'].includes(query.get('controller'))) return fail(res, 400, 'invalid_request', 'controller must be aftc, ntsmc or ctc', '/controller');
      const row = fx('campaign-samples.csv').split('\n');
      const header = row[0].split(','), cells = (row.find((l) => l.startsWith(`${k},${query.get('controller')},`)) || '').split(',');
      const values = Object.fromEntries(header.map((h, i) => [h, Number(cells[i])]).filter(([h]) => h.startsWith('/')));
      return send(res, 200, { sample: Number(k), controller: query.get('controller'), values, robot: paperRobot, ...traceFromCsv(fx('replay-aftc.csv')) });
    }
    return fail(res, 404, 'not_found', `no route ${req.url}`);
  }

  const server = http.createServer(async (req, res) => {
    const u = new URL(req.url, 'http://x');
    try {
      if (u.pathname.startsWith('/api/v1/')) return await api(req, res, u.pathname.slice(8).split('/').map(decodeURIComponent), u.searchParams);
      const rel = u.pathname === '/' ? 'index.html' : decodeURIComponent(u.pathname).replace(/^\/+/, '');
      const file = path.resolve(web, rel);
      if (!file.startsWith(path.resolve(web) + path.sep) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) return fail(res, 404, 'not_found', 'no such file');
      return send(res, 200, fs.readFileSync(file), TYPES[path.extname(file)] || 'application/octet-stream');
    } catch (e) {
      return fail(res, 500, 'internal', String(e));
    }
  });
  return new Promise((resolve) => server.listen(port, '127.0.0.1', () => resolve({
    url: `http://127.0.0.1:${server.address().port}`,
    close: () => new Promise((r) => { for (const j of jobs.values()) clearTimeout(j.timer); server.close(r); server.closeAllConnections?.(); }),
  })));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const arg = (n, d) => { const i = process.argv.indexOf(n); return i > 0 ? process.argv[i + 1] : d; };
  const m = await startMock({ port: Number(arg('--port', 8090)), web: path.resolve(arg('--web', path.join(here, '..', 'dist'))) });
  console.log(`mock ftclab serve on ${m.url}`);
}
