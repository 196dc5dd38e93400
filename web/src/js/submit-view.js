// Submit: start from an example, edit the JSON (with the kind's JSON Schema
// for completion and hover text), see /api/v1/validate's error on the field it
// names, submit.
import { h } from './dom.js';
import { api, ApiError } from './api.js';
import { loadExamples } from './examples.js';
import { locatePointer, specPointer } from './jsonlocate.js';
import { errorBox } from './errors.js';
import { loadControllers, rangeText, unitText } from './controllers.js';
import { withUnitLabel } from './format.js';
import { createJsonEditor } from './json-editor.js';
import { loadSchema } from './schemas.js';
import { takeHandoff } from './handoff.js';

const KINDS = ['simulate', 'montecarlo', 'tune', 'compare', 'falsify'];
// The document each kind opens on (examples/index.json ids, from build.mjs).
export const DEFAULT_EXAMPLE = { simulate: 'paper-healthy', montecarlo: 'mc-paper-robustness', tune: 'tune-aftc', compare: 'compare-paper', falsify: 'falsify-aftc' };

export function submitView({ onSubmitted }) {
  const kind = h('select', { id: 'submit-kind', 'data-role': 'kind' }, KINDS.map((k) => h('option', { value: k }, k)));
  const example = h('select', { id: 'submit-example', 'data-role': 'example' }, h('option', { value: '' }, 'start from an example…'));
  const name = h('input', { id: 'submit-name', 'data-role': 'name', type: 'text', placeholder: 'name (optional)', size: 28 });
  const host = h('div.json-editor', { id: 'submit-spec', 'data-role': 'spec' });
  const status = h('div.validation', { 'data-role': 'validation', 'aria-live': 'polite' });
  const normalised = h('pre.normalised');
  const normBox = h('details', { 'data-role': 'normalised' }, h('summary', 'Normalised spec from the server (defaults filled in)'), normalised);
  normBox.hidden = true;
  let examples = [];
  let timer = null, seq = 0;
  const editor = createJsonEditor(host, { label: 'spec (JSON)', onChange: () => { clearTimeout(timer); timer = setTimeout(validate, 700); } });
  window.ftclabEditor = editor;  // for the e2e test and the console
  // The kind's schema for completion and hover text (none while the server has none).
  const useSchema = () => { const k = kind.value; loadSchema(k).then((s) => { if (kind.value === k) editor.setSchema(s); }); };

  // One error, placed: path, line, message; clicking selects the field.
  const setState = (st) => { status.dataset.state = st; };
  const showFieldError = (e, what) => {
    const ptr = specPointer(e.path);
    const loc = e.path ? locatePointer(editor.getText(), ptr) : null;
    status.className = 'validation bad';
    status.replaceChildren(h('div.field-error', { 'data-role': 'field-error', 'data-path': e.path || '' },
      h('strong', what), ' ',
      e.path ? h('code.path', { title: 'select this field in the editor', onclick: () => loc && editor.select(loc.start, loc.end) }, e.path) : null,
      loc ? h('span.muted', ` (line ${loc.line}${loc.exact ? '' : ', nearest existing field'})`) : null,
      h('div.message', e.message), e.code ? h('div.muted', `code ${e.code}${e.status ? ', HTTP ' + e.status : ''}`) : null));
    editor.setDiagnostics(loc ? [{ path: ptr, message: `${e.path}: ${e.message}` }] : []);
    normBox.hidden = true;
    setState('invalid');
  };

  const parse = () => {
    try {
      return { spec: JSON.parse(editor.getText()) };
    } catch (err) {
      const m = /position (\d+)/.exec(err.message);
      const pos = m ? Number(m[1]) : -1;
      const line = pos >= 0 ? editor.getText().slice(0, pos).split('\n').length : 0;
      status.className = 'validation bad';
      status.replaceChildren(h('div.field-error', { 'data-role': 'field-error' }, h('strong', 'Not JSON: '), err.message, line ? ` (line ${line})` : ''));
      editor.setDiagnostics([]);  // the editor marks the syntax error itself
      setState('invalid');
      return null;
    }
  };

  async function validate() {
    const p = parse();
    if (!p) return false;
    const mine = ++seq;
    status.className = 'validation';
    status.textContent = 'validating…';
    setState('busy');
    try {
      const res = await api.validate(kind.value, p.spec);
      if (mine !== seq) return false;
      status.className = 'validation good';
      status.replaceChildren(h('span', { 'data-role': 'valid' }, `✔ valid ${kind.value} spec`));
      editor.setDiagnostics([]);
      normalised.textContent = JSON.stringify(res && res.spec !== undefined ? res.spec : res, null, 2);
      normBox.hidden = false;
      setState('valid');
      return true;
    } catch (e) {
      if (mine !== seq) return false;
      if (e instanceof ApiError) showFieldError(e, 'Invalid:');
      else { status.replaceChildren(errorBox(e, 'validate')); setState('invalid'); }
      return false;
    }
  }

  async function submit(ev) {
    const button = ev.currentTarget;
    const p = parse();
    if (!p) return;
    button.disabled = true;
    ++seq;  // a validation still in flight must not overwrite this
    setState('busy');
    try {
      const job = await api.submit(kind.value, p.spec, name.value.trim() || undefined);
      status.className = 'validation good';
      status.replaceChildren(h('span', { 'data-role': 'submitted' }, `✔ submitted as job ${job.id}`));
      setState('submitted');
      onSubmitted(job);
    } catch (e) {
      if (e instanceof ApiError) showFieldError(e, 'Refused:');
      else { status.replaceChildren(errorBox(e, 'submit')); setState('invalid'); }
    } finally {
      button.disabled = false;
    }
  }

  // The text an example put in the editor: a kind change replaces it only while it is untouched.
  let loadedText = '';
  // A picked example names the job after itself; a kind's default document does not.
  const openExample = (ex, picked) => {
    example.value = ex.id;
    kind.value = ex.kind;
    editor.setText(loadedText = JSON.stringify(ex.spec, null, 2));
    useSchema();
    if (picked && (!name.value || examples.some((x) => x.title === name.value))) name.value = ex.title;
    else if (!picked && examples.some((x) => x.title === name.value)) name.value = '';
    validate();
  };
  const openDefault = () => {
    const ex = examples.find((x) => x.id === DEFAULT_EXAMPLE[kind.value]);
    const text = editor.getText();
    useSchema();
    if (ex && (text.trim() === '' || text === loadedText)) openExample(ex, false);
    else validate();
  };
  kind.addEventListener('change', openDefault);
  example.addEventListener('change', () => {
    const ex = examples.find((x) => x.id === example.value);
    if (ex) openExample(ex, true);
  });

  // What a spec may name in controller.type and controllers, from the registry.
  const controllersBox = h('details', { 'data-role': 'controllers' }, h('summary', 'Controllers on this server'));
  loadControllers().then((list) => {
    for (const c of list) {
      controllersBox.append(h('div.controller', { 'data-controller': c.name },
        h('div', h('strong', c.name), ` — ${c.description}`, c.source === 'built-in' ? null : h('span.muted', ` (${c.source})`)),
        h('table.gains', h('tr', h('th', 'gain'), h('th', 'unit'), h('th', 'default'), h('th', 'valid'), h('th', 'scale')),
          c.gains.map((g) => h('tr', { title: g.description }, h('td', g.kind === 'per_joint' ? `${g.name} (per joint)` : g.name),
            h('td', unitText(g.unit)), h('td', String(g.default)), h('td', rangeText(g)), h('td', g.log_scale ? 'log' : 'linear')))),
        c.estimates.length ? h('div.muted', `estimates: ${c.estimates.map((e) => withUnitLabel(e.metric, e.unit)).join(', ')}`) : null));
    }
  }).catch((e) => controllersBox.append(errorBox(e, 'loading the controllers')));

  const view = h('div.submit-view',
    h('h2', 'Submit a job'),
    h('div.controls', h('label', 'kind ', kind), example, name,
      h('button', { 'data-role': 'validate', onclick: validate }, 'Validate'),
      h('button.primary', { 'data-role': 'submit', onclick: submit }, 'Submit')),
    h('div.submit-grid', h('div.editor-wrap', host), h('div.side', status, normBox, controllersBox)));

  // The job kinds this server runs (GET /api/v1/health lists them).
  api.health().then((hl) => {
    if (!Array.isArray(hl?.kinds)) return;
    for (const o of kind.options) if (!hl.kinds.includes(o.value)) o.textContent = `${o.value} (not on this server)`;
  }).catch(() => { /* the header's health dot shows it */ });
  loadExamples().then((list) => {
    examples = list;
    for (const ex of list) example.append(h('option', { value: ex.id }, `${ex.title} (${ex.kind})`));
    const d = takeHandoff();
    if (d) {
      kind.value = d.kind;
      example.value = '';
      name.value = d.title;
      editor.setText(loadedText = JSON.stringify(d.spec, null, 2));
      useSchema();
      validate();
    } else openDefault();  // not an empty box: the selected kind's default document
  }).catch((e) => status.replaceChildren(errorBox(e, 'loading the examples')));
  useSchema();
  view.dispose = () => {
    clearTimeout(timer);
    editor.destroy();
    if (window.ftclabEditor === editor) window.ftclabEditor = null;
  };
  return view;
}
