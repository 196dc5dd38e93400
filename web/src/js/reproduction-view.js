// The source paper's 3 scenarios × 3 controllers beside its claims. The server
// has no reproduce job kind, so the table is assembled from nine `simulate`
// jobs named reproduce/<scenario>/<controller> (the page can submit them), or
// read from the files that `ftclab reproduce --out DIR` wrote (summary.json and
// one trace CSV per run), opened from disk.
import { h, section, verdictLine } from './dom.js';
import { reproductionVerdict } from './verdict.js';
import { metricUnit, quantity } from './format.js';
import { api } from './api.js';
import { SCENARIOS, CONTROLLERS, claim, claimHolds, disagreement } from './claims.js';
import { errorBox, showError } from './errors.js';
import { traceFromCsv } from './trace.js';
import { blobDownload, downloads } from './download.js';
import { loadExamples } from './examples.js';

export const JOB_PREFIX = 'reproduce/';

// Local documents opened from disk, kept for the links to each run's plots.
export const localRuns = { summary: null, traces: new Map() };

export function reproductionTable(runs, linkFor) {
  const cell = (s, c) => {
    const r = runs.find((x) => x.scenario === s && x.controller === c);
    const holds = claimHolds(runs, s, c);
    if (!r || !r.metrics) return h('td.cell.missing', r && r.status ? r.status : 'not run');
    const m = r.metrics;
    const href = linkFor(r);
    // A disagreement carries its reason, where the reproduction found one.
    const why = holds === false ? disagreement(s, c) : null;
    return h('td.cell', { 'data-scenario': s, 'data-controller': c },
      h('div.metric', m.diverged ? 'diverged' : `max ${quantity(m.max_error_after_settle, metricUnit('max_error_after_settle'))}`),
      h('div.metric.muted', `rms ${quantity(m.rms_error_after_settle, metricUnit('rms_error_after_settle'))} · ${m.success ? 'success' : 'no success'}`),
      h('div.claim', 'source: ', claim(s, c)),
      h('div', { class: holds === null ? 'verdict' : holds ? 'verdict ok' : 'verdict bad' }, holds === null ? 'agreement: –' : holds ? '✔ agrees' : '✘ disagrees'),
      holds === false ? h('div.why', { 'data-role': 'disagreement' }, `Why: ${why ? why.short : 'no reason is recorded (docs/reproduction.md)'}.`,
        why ? h('details', h('summary', 'the measured reason'), h('p', why.long)) : null) : null,
      href ? h('a', { href, 'data-role': 'run-plots' }, 'plots') : null);
  };
  return h('table.data.repro',
    h('thead', h('tr', h('th', 'scenario'), CONTROLLERS.map((c) => h('th', c)))),
    h('tbody', SCENARIOS.map((s) => h('tr', h('th', s), CONTROLLERS.map((c) => cell(s, c))))));
}

// Newest finished simulate job per (scenario, controller) with its metrics.
async function serverRuns() {
  const list = await api.listJobs({ kind: 'simulate', limit: 500 });
  const runs = [];
  for (const s of SCENARIOS) for (const c of CONTROLLERS) {
    const jobs = (list.jobs || []).filter((j) => j.name === `${JOB_PREFIX}${s}/${c}`);
    const done = jobs.find((j) => j.status === 'succeeded');
    const any = done || jobs[0];
    if (!any) continue;
    const run = { scenario: s, controller: c, job: any, status: any.status };
    if (done) run.metrics = (await api.result(done.id)).metrics;
    runs.push(run);
  }
  return runs;
}

// The nine simulate jobs of the reproduction (also the first-run page's start).
export async function submitReproduction() {
  const examples = await loadExamples();
  for (const s of SCENARIOS) {
    const ex = examples.find((e) => e.id === `paper-${s}`);
    if (!ex) throw new Error(`no example for the ${s} scenario`);
    for (const c of CONTROLLERS) {
      const spec = structuredClone(ex.spec);
      spec.controller = { ...(spec.controller || {}), type: c };
      await api.submit('simulate', spec, `${JOB_PREFIX}${s}/${c}`);
    }
  }
}

async function submitAll(button) {
  button.disabled = true;
  try {
    await submitReproduction();
  } finally {
    button.disabled = false;
  }
}

export function reproductionView() {
  const headline = verdictLine(reproductionVerdict([]));
  const wrap = h('div.repro-view', h('h2', 'Reproduction: the source paper\'s 3 scenarios × 3 controllers'), headline);
  const serverBox = h('div', h('p.muted', 'loading…'));
  let timer = null, disposed = false;
  const refresh = async () => {
    clearTimeout(timer);
    if (disposed) return;
    try {
      const runs = await serverRuns();
      // Poll while any of the nine is still on its way.
      if (runs.some((r) => ['queued', 'running'].includes(r.status))) timer = setTimeout(refresh, 1000);
      headline.textContent = reproductionVerdict(judged(runs));
      // Once the nine are on the server, running them again only makes duplicates: say so on the button.
      const all = runs.length === SCENARIOS.length * CONTROLLERS.length;
      run.textContent = all ? 'Run the 9 simulations again' : 'Run the 9 simulations on the server';
      run.dataset.state = all ? 'done' : 'missing';
      runNote.textContent = all ? ' the nine runs are on the server (the table shows the newest finished one of each); a new run adds nine more jobs' : '';
      serverBox.replaceChildren(runs.length
        ? reproductionTable(runs, (r) => (r.job && r.metrics ? `#/job/${r.job.id}` : null))
        : h('p.muted', 'No reproduction jobs on the server yet.'));
      if (runs.length) serverBox.append(downloads(blobDownload('table JSON', 'reproduction.json',
        () => JSON.stringify(runs.map((r) => ({ scenario: r.scenario, controller: r.controller, job: r.job?.id, metrics: r.metrics ?? null,
          source_claim: claim(r.scenario, r.controller), claim_holds: claimHolds(runs, r.scenario, r.controller) })), null, 2), 'application/json')));
    } catch (e) {
      serverBox.replaceChildren(errorBox(e, 'reproduction jobs'));
    }
  };
  const run = h('button', { 'data-role': 'run-reproduction', onclick: async (ev) => {
    try { await submitAll(ev.currentTarget); await refresh(); } catch (e) { showError(e, 'submitting the reproduction'); }
  } }, 'Run the 9 simulations on the server');
  const runNote = h('span.muted', { 'data-role': 'run-reproduction-note' });
  wrap.append(section('From simulate jobs on this server', h('div.controls', run, h('button', { onclick: refresh }, 'Refresh'), runNote), serverBox));

  const localBox = h('div');
  const input = h('input', { type: 'file', multiple: true, accept: '.json,.csv', 'data-role': 'repro-files', onchange: async (ev) => {
    try {
      localRuns.traces.clear();
      localRuns.summary = null;
      for (const f of ev.target.files) {
        const text = await f.text();
        if (f.name.endsWith('.json')) localRuns.summary = JSON.parse(text);
        else localRuns.traces.set(f.name, text);
      }
      if (!Array.isArray(localRuns.summary)) throw new Error('choose the summary.json that `ftclab reproduce --out DIR` wrote (an array of runs)');
      drawLocal();
    } catch (e) { localBox.replaceChildren(errorBox(e, 'reading the reproduction files')); }
  } });
  const drawLocal = () => {
    const runs = localRuns.summary;
    localBox.replaceChildren(verdictLine(reproductionVerdict(judged(runs))), reproductionTable(runs, (r) => (localRuns.traces.has(r.trace) ? `#/reproduction/local/${r.scenario}/${r.controller}` : null)));
    const noted = runs.filter((r) => typeof r.claim_holds === 'boolean' && r.claim_holds !== claimHolds(runs, r.scenario, r.controller));
    if (noted.length) localBox.append(h('p.error.inline', `the page and the file disagree on ${noted.length} verdicts`));
  };
  if (Array.isArray(localRuns.summary)) drawLocal();
  wrap.append(section('From files written by ftclab reproduce --out DIR',
    h('p.muted', 'Choose summary.json and the nine trace CSVs together; the links then open each run\'s plots.'), input, localBox));
  refresh();
  wrap.dispose = () => { disposed = true; clearTimeout(timer); };
  return wrap;
}

// The trace of a run opened from disk, for the simulation view.
export function localTrace(scenario, controller) {
  const r = (localRuns.summary || []).find((x) => x.scenario === scenario && x.controller === controller);
  if (!r || !localRuns.traces.has(r.trace)) return null;
  return { run: r, trace: traceFromCsv(localRuns.traces.get(r.trace)) };
}

// Each cell of the 3 × 3 table with whether the source's claim holds (null: not judged yet).
const judged = (runs) => SCENARIOS.flatMap((s) => CONTROLLERS.map((c) => ({ scenario: s, controller: c, holds: claimHolds(runs, s, c) })));
