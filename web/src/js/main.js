// The page's router: #/jobs, #/submit, #/job/ID, #/job/ID/sample/K?controller=C,
// #/reproduction, #/reproduction/local/SCENARIO/CONTROLLER.
import { h } from './dom.js';
import { api, getToken, setToken, url } from './api.js';
import { loadUnits } from './units.js';
import { showError, clearErrors, errorBox } from './errors.js';
import { jobsView } from './jobs-view.js';
import { submitView } from './submit-view.js';
import { jobView, sampleView } from './job-view.js';
import { reproductionView, localTrace } from './reproduction-view.js';
import { simulationView } from './simulation-view.js';

const main = document.getElementById('main');
let current = null;

function route() {
  const [path, query = ''] = location.hash.replace(/^#/, '').split('?');
  const parts = path.split('/').filter(Boolean).map(decodeURIComponent);
  const q = new URLSearchParams(query);
  if (parts[0] === 'submit') return { name: 'submit', make: () => submitView({ onSubmitted: (job) => { location.hash = `#/jobs?new=${encodeURIComponent(job.id)}`; } }) };
  if (parts[0] === 'job' && parts[1] && parts[2] === 'sample' && parts[3] !== undefined)
    return { name: 'sample', make: () => sampleView(parts[1], parts[3], q.get('controller') || '') };
  if (parts[0] === 'job' && parts[1]) return { name: 'job', make: () => jobView(parts[1]) };
  if (parts[0] === 'reproduction' && parts[1] === 'local') return { name: 'reproduction-run', make: () => localRunView(parts[2], parts[3]) };
  if (parts[0] === 'reproduction') return { name: 'reproduction', make: reproductionView };
  return { name: 'jobs', make: () => jobsView({ highlight: q.get('new') }) };
}

function localRunView(scenario, controller) {
  const found = localTrace(scenario, controller);
  if (!found) return h('div', errorBox('open the reproduction files first (the page keeps them only while it is open)', 'no local trace'), h('a', { href: '#/reproduction' }, '← reproduction'));
  const v = simulationView(found.trace, { title: `Reproduction: ${scenario} with ${controller}`, metrics: found.run.metrics, fileBase: `${scenario}-${controller}` });
  v.prepend(h('p', h('a', { href: '#/reproduction' }, '← reproduction')));
  requestAnimationFrame(() => v.draw().then(() => { v.dataset.state = 'ready'; }));
  return v;
}

function show() {
  if (current && current.dispose) current.dispose();
  clearErrors();
  const r = route();
  document.body.dataset.view = r.name;
  for (const a of document.querySelectorAll('nav a')) a.classList.toggle('active', a.dataset.nav === r.name || (r.name === 'job' && a.dataset.nav === 'jobs'));
  try {
    current = r.make();
  } catch (e) {
    current = errorBox(e, 'this view');
  }
  main.replaceChildren(current);
  window.scrollTo(0, 0);
}

// The bearer token, for a server started with --token. Hidden until the
// server is seen to need one: /api/v1/health says nothing about it (it never
// needs the token), so the page asks a guarded route without a token; 401 means
// authentication is on.
function tokenControl() {
  const input = h('input', { type: 'password', placeholder: 'API token', size: 12, value: getToken(), 'aria-label': 'API token', hidden: true });
  input.addEventListener('change', () => { setToken(input.value.trim()); show(); });
  fetch(url('/jobs', { limit: 1 })).then((r) => { input.hidden = r.status !== 401; document.body.dataset.auth = r.status === 401 ? 'on' : 'off'; },
    () => { input.hidden = false; });
  return input;
}

async function health() {
  const dot = document.getElementById('health');
  try {
    await api.health();
    dot.className = 'health ok';
    dot.title = 'server is up';
  } catch (e) {
    dot.className = 'health bad';
    dot.title = String(e);
  }
}

document.getElementById('token').replaceWith(tokenControl());
window.addEventListener('hashchange', show);
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason, 'unexpected'));
// The registry and the units first, so that each controller has its colour
// and each number its unit from the first plot on.
loadUnits().catch(() => { /* no server: the plots' own colours, no units */ }).finally(show);
health();
setInterval(health, 15000);
