// The report file's entry (build.mjs bundles it, with plotly and style.css, into
// dist/report.html): one job's view, exactly as the page shows it at #/job/ID,
// drawn from the documents embedded in the file (report-api.js), then the spec.
// Routes: #/job/ID (the view) and #/job/ID/sample/K?controller=C (a replay the
// file holds). Controls that need the server are hidden or say so.
import { h, section } from './dom.js';
import { time } from './format.js';
import { loadControllers } from './controllers.js';
import { loadUnits } from './units.js';
import { jobView, sampleView } from './job-view.js';
import { WORST_CASES, worstCaseRunView } from './falsify-view.js';
import { errorBox } from './errors.js';
import { reportData, hasTrace } from './report-api.js';

const main = document.getElementById('main');
let current = null;

function reportHeader(data) {
  const g = data.generated || {};
  return h('div.report-header', { 'data-role': 'report-header' },
    h('p.muted', `Report made by ${g.by || 'ftclab'} on ${time(g.at)}${g.from ? ` from ${g.from}` : ''}. `,
      'A file that opens offline: the figures are drawn in the browser from the documents it holds; ',
      'what needs the service (submitting, a replay the file does not hold) says so.'));
}

function specSection(job) {
  if (!job?.spec) return null;
  return section('Spec (normalised: every field explicit, as the job ran)',
    h('pre.raw', { 'data-role': 'report-spec' }, JSON.stringify(job.spec, null, 2)));
}

// A falsify job's "Simulate the worst case" submits a job: in the file, it
// opens the case's run that the file holds instead.
function markWorstCases(root) {
  for (const [name, c] of Object.entries(WORST_CASES)) {
    for (const b of root.querySelectorAll(`button[data-role="${c.role}"]`)) {
      if (!hasTrace(name, '')) {
        b.disabled = true;
        b.title = 'this report does not hold the run of this case: open the job in ftclab to simulate it';
        continue;
      }
      b.replaceWith(h('a.button', { href: `#/job/${reportData.job.id}/case/${name}`, 'data-role': `show-${name}` }, `Show the run of ${c.title.toLowerCase()}`));
    }
  }
  // Changed once: a change is a mutation, which calls this again.
  const said = ' (its run is in this report: time series, fault marks and the requirement)';
  for (const note of root.querySelectorAll('[data-role="simulate-note"]')) if (note.textContent !== said) note.textContent = said;
}

function worstCaseRoute(id, name) {
  const back = h('p', h('a', { href: `#/job/${id}` }, '← the report'));
  const doc = reportData.traces?.[`${name}|`];
  if (!WORST_CASES[name] || !doc) return h('div', back, errorBox(`this report does not hold the run of case ${name}`, 'worst case'));
  const view = h('div.sample-view', back);
  const sim = worstCaseRunView(reportData.job, reportData.result, name, doc);
  view.append(sim);
  // Plotly sizes a plot in the document: drawn once the route is shown.
  requestAnimationFrame(() => sim.draw().then(() => { view.dataset.state = 'ready'; }, (e) => { view.append(errorBox(e, 'worst case')); view.dataset.state = 'error'; }));
  return view;
}

// A replay button whose sample the file does not hold opens nothing: it says where to replay it.
function markReplays(root) {
  markWorstCases(root);
  for (const b of root.querySelectorAll('button[data-role="replay"]')) {
    if (b.dataset.reportChecked) continue;
    b.dataset.reportChecked = '1';
    if (hasTrace(b.dataset.sample, b.dataset.controller)) continue;
    b.disabled = true;
    b.textContent = 'in ftclab';
    b.title = `this report holds the replays of the first samples of each table; open the job in ftclab to replay sample ${b.dataset.sample}`;
  }
}

function route() {
  const [path, query = ''] = location.hash.replace(/^#/, '').split('?');
  const parts = path.split('/').filter(Boolean).map(decodeURIComponent);
  const id = reportData.job.id;
  if (parts[0] === 'job' && parts[2] === 'case' && parts[3]) return worstCaseRoute(id, parts[3]);
  if (parts[0] === 'job' && parts[2] === 'sample' && parts[3] !== undefined) {
    const controller = new URLSearchParams(query).get('controller') || '';
    if (hasTrace(parts[3], controller)) return sampleView(id, parts[3], controller);
    return h('div', h('p', h('a', { href: `#/job/${id}` }, '← the report')),
      errorBox(`this report does not hold sample ${parts[3]}${controller ? ` with ${controller}` : ''}: open the job in ftclab to replay it`, 'replay'));
  }
  return h('div', reportHeader(reportData), jobView(id), specSection(reportData.job));
}

function show() {
  if (current && current.dispose) current.dispose();
  current = route();
  main.replaceChildren(current);
  window.scrollTo(0, 0);
}

if (!reportData || !reportData.job) {
  main.replaceChildren(h('p.error.inline', 'This is the report template: `ftclab report RESULT_DIR` and GET /api/v1/jobs/{id}/report.html fill it with a job.'));
} else {
  const j = reportData.job;
  document.title = `ftclab report — ${j.kind} ${j.id}${j.name ? ' — ' + j.name : ''}`;
  new MutationObserver(() => markReplays(main)).observe(main, { childList: true, subtree: true });
  window.addEventListener('hashchange', show);
  // The registry first, so that each controller has the colour the page gives it.
  // Colours and units first, as the page's router waits for them (an older report without them: none).
  Promise.allSettled([loadControllers(), loadUnits()]).finally(show);
}
