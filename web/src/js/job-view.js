// One job: its state while it runs, then the view of its kind's result.
import { h, table, section } from './dom.js';
import { duration, time, rateText, wallSeconds, drawnValue, fieldUnit } from './format.js';
import { api, links } from './api.js';
import { errorBox } from './errors.js';
import { progressCell, errorMessage } from './jobs-view.js';
import { normaliseTrace } from './trace.js';
import { csvObjects, cellNumber } from './csv.js';
import { simulationView } from './simulation-view.js';
import { campaignView } from './campaign-view.js';
import { tuningView } from './tuning-view.js';
import { paretoView } from './pareto-view.js';
import { falsifyView } from './falsify-view.js';
import { compareView } from './compare-view.js';
import { downloads, linkDownload } from './download.js';
import { reportDownload } from './report-link.js';
import { liveProgress, hasLiveHistory } from './live-progress.js';
import { JOB_PREFIX } from './reproduction-view.js';

const ACTIVE = new Set(['queued', 'running']);

// A campaign on Slurm: its shards and Slurm job ids (docs/server.md, "Slurm executor").
function slurmCell(executor) {
  if (!executor || executor.kind !== 'slurm') return null;
  const jobs = Array.isArray(executor.jobs) ? executor.jobs.join(', ') : '';
  return h('span.muted', { 'data-role': 'executor', title: executor.workdir || '' },
    `on Slurm: ${executor.shards} shards · Slurm jobs ${jobs || '–'}`);
}

function header(job) {
  const p = job.progress || {};
  return h('div.job-header',
    // A run of the reproduction table leads back to it.
    job.kind === 'simulate' && (job.name || '').startsWith(JOB_PREFIX) ? h('p', h('a', { href: '#/reproduction', 'data-role': 'back-to-reproduction' }, '← reproduction table')) : null,
    h('h2', `${job.kind} job ${job.id}${job.name ? ' — ' + job.name : ''}`),
    h('div.row.tight',
      h('span', h(`span.status.${job.status}`, { 'data-role': 'job-status' }, job.status)),
      progressCell(job),
      ACTIVE.has(job.status) ? h('span.muted', { 'data-role': 'job-rate' }, `rate ${rateText(p)} · ETA ${duration(p.eta_seconds)}`)
        : h('span.muted', { 'data-role': 'job-wall' }, Number.isFinite(wallSeconds(job)) ? `wall time ${duration(wallSeconds(job))}` : 'wall time –'),
      h('span.muted', `created ${time(job.created_at ?? job.created)} · started ${time(job.started_at ?? job.started)} · finished ${time(job.finished_at ?? job.finished)}`),
      slurmCell(job.executor)),
    job.error ? h('div.error.inline', { role: 'alert' }, 'Job error: ', errorMessage(job.error)) : null);
}

function rawResult(result) {
  const text = JSON.stringify(result, null, 2);
  return h('details.card', h('summary', 'Raw result JSON'), h('pre.raw', text.length > 200000 ? text.slice(0, 200000) + '\n…' : text));
}

// The trace of a simulate job and its robot's geometry (null from a server
// before the robot view): in its result, or as its sample 0.
async function simulateTrace(job, result) {
  if (result && result.trace && typeof result.trace === 'object') return { trace: normaliseTrace(result.trace), robot: result.robot || null };
  const doc = await api.sampleTrace(job.id, 0);
  return { trace: normaliseTrace(doc), robot: doc.robot || result?.robot || null };
}

async function resultView(job, result) {
  switch (job.kind) {
    case 'simulate': {
      const { trace, robot } = await simulateTrace(job, result).catch((e) => { throw new Error(`this simulate job's time series did not load (${e})`); });
      return simulationView(trace, { title: 'Simulation', metrics: result.metrics, fileBase: `simulate-${job.id}`, robot, scenario: job.spec || null,
        extraDownloads: [linkDownload('result JSON', links.result(job.id), `simulate-${job.id}-result.json`)] });
    }
    case 'montecarlo': {
      let csvError = null;
      const csv = await api.samplesCsv(job.id).catch((e) => { csvError = e; return null; });
      const v = campaignView(job, result, csv, {
        onReplay: (k, c) => { location.hash = `#/job/${job.id}/sample/${k}?controller=${encodeURIComponent(c)}`; },
      });
      if (csvError) v.prepend(errorBox(csvError, 'samples.csv'));
      return v;
    }
    case 'tune': {
      let err = null;
      const csv = await api.historyCsv(job.id).catch((e) => { err = e; return null; });
      // A multi-objective tune (`objectives`) has a front instead of one best point.
      const v = Array.isArray(result.pareto) ? paretoView(job, result, csv) : tuningView(job, result, csv);
      if (err && !Array.isArray(result.history)) v.prepend(errorBox(err, 'history.csv'));
      return v;
    }
    case 'compare': {
      let err = null;
      const csv = await api.historyCsv(job.id).catch((e) => { err = e; return null; });
      const v = compareView(job, result, csv);
      if (err) v.prepend(errorBox(err, 'history.csv'));
      return v;
    }
    case 'falsify':
      return falsifyView(job, result);
    default:
      return h('div', downloads(linkDownload('result JSON', links.result(job.id), `${job.kind}-${job.id}-result.json`)));
  }
}
export function jobView(id) {
  const view = h('div.job-view');
  const body = h('div');
  let timer = null, disposed = false, shown = false, live = null;
  view.append(h('p.muted', 'loading…'), body);

  async function tick() {
    if (disposed) return;
    let job;
    try {
      job = await api.getJob(id);
    } catch (e) {
      view.replaceChildren(errorBox(e, `job ${id}`));
      return;
    }
    view.firstChild.replaceWith(header(job));
    if (ACTIVE.has(job.status)) {
      // The history so far, drawn as it grows (one panel, redrawn each second).
      if (!live) {
        live = { line: h('p.muted', { 'data-role': 'job-waiting' }), panel: hasLiveHistory(job.kind) ? liveProgress(job) : null };
        body.replaceChildren(live.line, live.panel || '');
      }
      live.line.textContent = `${job.status === 'queued' ? 'Queued' : 'Running'}: this page updates by itself and shows the result when the job ends.`;
      if (live.panel) await live.panel.update(job);
      if (!disposed) timer = setTimeout(tick, 1000);
      return;
    }
    if (shown) return;
    shown = true;
    try {
      const result = await api.result(id);
      const v = await resultView(job, result);
      body.replaceChildren(v, reportDownload(job), rawResult(result));
      if (v.draw) await v.draw();
      view.dataset.state = 'ready';
    } catch (e) {
      body.replaceChildren(errorBox(e, job.status === 'succeeded' ? 'result' : `no result (job ${job.status})`));
      view.dataset.state = 'error';
    }
  }
  tick();
  view.dispose = () => { disposed = true; clearTimeout(timer); };
  return view;
}

// Sample k of a campaign replayed with one controller: GET .../samples/{k}/trace.
export function sampleView(id, k, controller) {
  const view = h('div.sample-view', h('p', h('a', { href: `#/job/${id}` }, `← campaign job ${id}`)), h('p.muted', 'replaying…'));
  (async () => {
    try {
      const [doc, csv, campaign] = await Promise.all([api.sampleTrace(id, k, controller), api.samplesCsv(id).catch(() => null), api.getJob(id).catch(() => null)]);
      const trace = normaliseTrace(doc);
      let metrics = doc.metrics || null, row = null;
      if (csv) row = csvObjects(csv).find((r) => String(r.sample) === String(k) && r.controller === controller) || null;
      if (!metrics && row) metrics = rowMetrics(row);
      const sim = simulationView(trace, {
        title: `Sample ${k} of campaign ${id}, replayed with ${controller}`, metrics, robot: doc.robot || null,
        scenario: campaign?.spec?.scenario || null, controller,
        fileBase: `campaign-${id}-sample-${k}-${controller}`,
        extraDownloads: [linkDownload('trace (server JSON)', links.sampleTrace(id, k, controller), `campaign-${id}-sample-${k}-${controller}.json`)],
      });
      view.lastChild.replaceWith(sim);
      const values = doc.values || (row && Object.fromEntries(Object.entries(row).filter(([key]) => isPath(key)).map(([key, v]) => [key, cellNumber(v)])));
      if (values) sim.side.append(section('Drawn values of this sample', drawnTable(values, row)));
      await sim.draw();
      view.dataset.state = 'ready';
    } catch (e) {
      view.lastChild.replaceWith(errorBox(e, `replaying sample ${k} with ${controller}`));
      view.dataset.state = 'error';
    }
  })();
  return view;
}

const isPath = (k) => k.startsWith('/');
function rowMetrics(row) {
  const m = {};
  for (const [k, v] of Object.entries(row)) if (!isPath(k) && !['sample', 'controller', 'block', 'error'].includes(k)) m[k] = v === 'true' ? true : v === 'false' ? false : cellNumber(v);
  return m;
}
function drawnTable(values, row) {
  return table(['field', 'value'], Object.entries(values).map(([k, v]) => [k, `${drawnValue(k, v, row?.[k], 5)}${fieldUnit(k) ? ` ${fieldUnit(k)}` : ''}`]), 'data compact');
}
