// The live jobs list: status, progress bar, rate and ETA, refreshed while
// jobs run; cancel, retry and delete.
import { h } from './dom.js';
import { duration, time, rateText, wallSeconds, pct } from './format.js';
import { api } from './api.js';
import { showError, errorBox } from './errors.js';
import { firstRunPanel } from './first-run.js';

const ACTIVE = new Set(['queued', 'running']);
const FINISHED = new Set(['succeeded', 'failed', 'cancelled', 'interrupted']);

export function progressCell(job) {
  const p = job.progress || {};
  const f = typeof p.fraction === 'number' ? Math.max(0, Math.min(1, p.fraction)) : job.status === 'succeeded' ? 1 : 0;
  return h('div.progress', { title: `${p.done ?? '?'} of ${p.total ?? '?'} ${p.unit || ''}` },
    h('div.bar', { style: `width:${(100 * f).toFixed(1)}%` }),
    h('span', `${pct(f, f > 0 && f < 0.1 ? 1 : 0)}${p.total ? ` · ${p.done ?? 0}/${p.total}` : ''}`));
}

export function errorMessage(err) {
  if (!err) return '';
  if (typeof err === 'string') return err;
  return `${err.code ? err.code + ': ' : ''}${err.message || JSON.stringify(err)}${err.path ? ` (${err.path})` : ''}`;
}

function actions(job, refresh) {
  const act = (label, role, fn, confirmText) => h('button.small', { 'data-role': role, onclick: async () => {
    if (confirmText && !window.confirm(confirmText)) return;
    try { await fn(job.id); } catch (e) { showError(e, `${label} job ${job.id}`); }
    refresh();
  } }, label);
  return [
    h('a.button.small', { href: `#/job/${job.id}`, 'data-role': 'open' }, 'open'),
    ACTIVE.has(job.status) && act('cancel', 'cancel', api.cancel),
    ['failed', 'cancelled', 'interrupted'].includes(job.status) && act('retry', 'retry', api.retry),
    FINISHED.has(job.status) && act('delete', 'delete', api.remove, `Delete job ${job.id} and its data?`),
  ];
}

export function jobsView({ highlight = null } = {}) {
  const filters = { status: '', kind: '' };
  const body = h('tbody');
  const info = h('p.muted', { 'data-role': 'list-info' });
  const errBox = h('div');
  // Open on a fresh server (no job at all); a click away otherwise.
  const starts = h('details.card.get-started', { 'data-role': 'get-started' }, h('summary', 'Get started: three one-click jobs'), firstRunPanel());
  let timer = null, disposed = false, firstList = true;

  const row = (j) => h(highlight !== null && String(j.id) === highlight ? 'tr.new' : 'tr', { 'data-job': j.id, 'data-status': j.status, 'data-kind': j.kind },
    h('td', j.id), h('td', j.name || ''), h('td', j.kind),
    h('td', h(`span.status.${j.status}`, j.status), j.error ? h('div.error-text', errorMessage(j.error)) : null),
    h('td', progressCell(j)),
    h('td', ACTIVE.has(j.status) ? rateText(j.progress) : '–'),
    // While it runs, the time left; once it ended, the time it took.
    h('td', ACTIVE.has(j.status) ? duration(j.progress?.eta_seconds) : Number.isFinite(wallSeconds(j)) ? `took ${duration(wallSeconds(j))}` : '–'),
    h('td', time(j.created_at ?? j.created)),
    h('td.actions', actions(j, refresh)));

  // Rows are kept per job and updated in place: a row whose status is
  // unchanged keeps its buttons, so a click that lands while the list
  // refreshes (every second while a job runs) is not lost on a slow machine.
  const rows = new Map();
  function place(jobs) {
    const wanted = jobs.map((j) => {
      const fresh = row(j), old = rows.get(j.id);
      if (!old || old.dataset.status !== j.status) { rows.set(j.id, fresh); return fresh; }
      const cells = [...fresh.children];
      for (let i = 0; i < cells.length - 1; i++) old.children[i].replaceWith(cells[i]);
      old.className = fresh.className;
      return old;
    });
    const kept = new Set(wanted);
    for (const [id, tr] of rows) if (!kept.has(tr)) rows.delete(id);
    const same = wanted.length === body.children.length && wanted.every((tr, i) => body.children[i] === tr);
    if (!same) body.replaceChildren(...wanted);
  }

  async function refresh() {
    if (disposed) return;
    clearTimeout(timer);
    let active = false;
    try {
      const q = { limit: 100 };
      if (filters.status) q.status = filters.status;
      if (filters.kind) q.kind = filters.kind;
      const { jobs = [], total = jobs.length } = await api.listJobs(q);
      place(jobs);
      const none = !jobs.length && !filters.status && !filters.kind;
      if (!jobs.length) body.append(h('tr', h('td', { colspan: 9 }, h('span.muted', none ? 'No jobs yet: start with one of the jobs above, or submit your own.' : 'No jobs match.'))));
      if (firstList) starts.open = none;
      firstList = false;
      info.textContent = `${jobs.length} of ${total} jobs, newest first · updated ${new Date().toLocaleTimeString()}`;
      errBox.replaceChildren();
      active = jobs.some((j) => ACTIVE.has(j.status));
    } catch (e) {
      errBox.replaceChildren(errorBox(e, 'listing jobs'));
    }
    if (!disposed) timer = setTimeout(refresh, active ? 1000 : 4000);
  }

  const select = (key, options) => h('select', { 'data-role': `filter-${key}`, onchange: (e) => { filters[key] = e.target.value; refresh(); } },
    options.map((o) => h('option', { value: o }, o || `any ${key}`)));
  const view = h('div.jobs-view',
    h('div.controls', h('h2', 'Jobs'),
      select('status', ['', 'queued', 'running', 'succeeded', 'failed', 'cancelled', 'interrupted']),
      select('kind', ['', 'simulate', 'montecarlo', 'tune', 'compare', 'falsify']),
      h('button', { onclick: refresh }, 'Refresh'), h('a.button.primary', { href: '#/submit' }, '+ New job')),
    errBox,
    starts,
    h('table.data.jobs', h('thead', h('tr', ['id', 'name', 'kind', 'status', 'progress', 'rate', 'ETA / wall', 'created', ''].map((c) => h('th', c)))), body),
    info);
  refresh();
  view.dispose = () => { disposed = true; clearTimeout(timer); };
  return view;
}
