// End-to-end test of the results page in Debian's chromium (playwright-core,
// no downloaded browser). Against the real server:
//   node test/e2e.mjs --ftclab build/cli/ftclab --web build/web/dist --out build/web/e2e
// or against the mock (test/mock-server.mjs): node test/e2e.mjs --mock --web dist --out /tmp/e2e
// Exit 0 passed, 1 failed, 77 skipped (the ftclab binary has no `serve`).
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { normaliseTrace, faultTimes, rowAt } from '../src/js/trace.js';
import { scaleColor, SUCCESS_SCALE } from '../src/js/plots.js';
import { paretoFixtureSpec, paretoCompareFixtureSpec } from './fixtures/pareto-fixture-spec.mjs';
import { compareEnergySpec } from './fixtures/compare-fixture-spec.mjs';
import { subsetFixtureSpec, importanceFixtureSpec, sobolFixtureSpec } from './fixtures/reliability-fixture-spec.mjs';
import { csvObjects } from '../src/js/csv.js';
import { num, sci, interval } from '../src/js/format.js';
import { shownInterval } from '../src/js/reliability-view.js';

const here = path.dirname(fileURLToPath(import.meta.url));
// Every wait ends at the state it waits for; this deadline only bounds a
// failure, so it is long enough for a machine loaded several times over.
const DEADLINE_MS = 180000;
const arg = (n, d) => { const i = process.argv.indexOf(n); return i > 0 && process.argv[i + 1] ? process.argv[i + 1] : d; };
const useMock = process.argv.includes('--mock');
const ftclab = arg('--ftclab', '');
// Controller plugins for the real server (`ftclab serve --plugin`, repeatable): their controllers must be listed and run.
const plugins = useMock ? [] : process.argv.flatMap((a, i) => (a === '--plugin' && process.argv[i + 1] ? [process.argv[i + 1]] : []));
const web = path.resolve(arg('--web', path.join(here, '..', 'dist')));
const outDir = path.resolve(arg('--out', path.join(os.tmpdir(), 'ftclab-web-e2e')));
const chromiumPath = arg('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');
const SKIP = 77;
const t0 = Date.now();
const log = (...a) => console.log(`[${((Date.now() - t0) / 1000).toFixed(1)}s]`, ...a);
const checks = { passed: 0, failed: 0 };
function check(cond, what, detail = '') {
  if (cond) { checks.passed++; log(`ok   ${what}`); } else { checks.failed++; log(`FAIL ${what}${detail ? ': ' + detail : ''}`); }
  return cond;
}

if (!fs.existsSync(path.join(web, 'index.html'))) { console.error(`e2e: no built page in ${web} (run node build.mjs)`); process.exit(1); }
if (!fs.existsSync(chromiumPath)) { console.error(`e2e: no chromium at ${chromiumPath} (scripts/install-deps installs Debian's chromium)`); process.exit(1); }

const freePort = () => new Promise((resolve, reject) => {
  const s = net.createServer();
  s.on('error', reject);
  s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
});

// The server: the real `ftclab serve` on a free port with a temporary data folder, or the mock.
async function startServer() {
  if (useMock) {
    const { startMock } = await import('./mock-server.mjs');
    const m = await startMock({ web });
    return { url: m.url, stop: m.close, kindMock: true };
  }
  if (!ftclab) { console.error('e2e: give --ftclab BIN or --mock'); process.exit(1); }
  // Without the subcommand, CLI11 prints the main help (exit 0) or refuses (exit 109): look for serve's own usage line.
  const help = spawnSync(ftclab, ['serve', '--help'], { encoding: 'utf8' });
  if (help.status !== 0 || !/Usage: \S+ serve\b/.test(help.stdout)) {
    console.log(`SKIP: ${ftclab} has no \`serve\` subcommand yet (\`ftclab serve --help\` exited ${help.status} ` +
      'without serve\'s usage); the page is checked against the mock server by the web_e2e_mock test meanwhile');
    process.exit(SKIP);
  }
  const data = fs.mkdtempSync(path.join(os.tmpdir(), 'ftclab-e2e-data-'));
  const port = await freePort();
  const serverLog = fs.openSync(path.join(outDir, 'server.log'), 'w');
  const proc = spawn(ftclab, ['serve', '--host', '127.0.0.1', '--port', String(port), '--data', data, '--web', web, '--workers', '1',
    ...plugins.flatMap((p) => ['--plugin', p])],
    { stdio: ['ignore', serverLog, serverLog] });
  const url = `http://127.0.0.1:${port}`;
  let exited = null;
  proc.on('exit', (code, sig) => { exited = `exit ${code ?? sig}`; });
  for (let i = 0; ; i++) {
    const fail = (why) => { if (!exited) proc.kill('SIGKILL'); fs.rmSync(data, { recursive: true, force: true }); return new Error(why); };
    if (exited) throw fail(`ftclab serve stopped before it was ready (${exited}); see ${outDir}/server.log`);
    try { if ((await fetch(`${url}/api/v1/health`)).ok) break; } catch { /* not yet */ }
    if (i > 300) throw fail('ftclab serve not ready after 30 s');
    await new Promise((r) => setTimeout(r, 100));
  }
  log(`ftclab serve on ${url}, data in ${data}`);
  return {
    url,
    stop: async () => {
      if (!exited) { proc.kill('SIGTERM'); await new Promise((r) => { const k = setTimeout(() => { proc.kill('SIGKILL'); r(); }, 5000); proc.on('exit', () => { clearTimeout(k); r(); }); }); }
      fs.rmSync(data, { recursive: true, force: true });
    },
  };
}

// What a Plotly graph div holds: trace count and points per trace.
const plotData = (page, id) => page.evaluate((pid) => {
  const gd = document.getElementById(pid);
  if (!gd || !gd.data) return null;
  const len = (a) => (Array.isArray(a) ? a.length : a && a.length) || 0;
  return {
    traces: gd.data.map((t) => ({ type: t.type, name: t.name, x: len(t.x), y: len(t.y),
      z: Array.isArray(t.z) ? [t.z.length, len(t.z[0])] : null,
      zFilled: Array.isArray(t.z) ? t.z.flat().filter((v) => v !== null && Number.isFinite(v)).length : 0,
      dims: t.dimensions ? t.dimensions.map((d) => len(d.values)) : null,
      finiteY: Array.isArray(t.y) ? t.y.filter((v) => v !== null && Number.isFinite(v)).length : 0 })),
    faultMarks: (gd.layout.shapes || []).filter((s) => s.line && s.line.dash === 'dash').length,
    // The plot's labelled marks (the requirement's settle time, tolerance, thresholds): shape names and annotation texts.
    shapeNames: (gd.layout.shapes || []).map((s) => s.name).filter(Boolean),
    labels: (gd.layout.annotations || []).map((a) => a.text),
  };
}, id);

// A screenshot's pixels, decoded by the page itself: distinct colours, the
// share of pixels far from the top-left one's colour (the background) and a hash.
const pixels = (page, png) => page.evaluate(async (b64) => {
  const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const bmp = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
  const g = new OffscreenCanvas(bmp.width, bmp.height).getContext('2d');
  g.drawImage(bmp, 0, 0);
  const d = g.getImageData(0, 0, bmp.width, bmp.height).data;
  const colours = new Set();
  let ink = 0, hash = 2166136261;
  for (let i = 0; i < d.length; i += 4) {
    const v = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
    colours.add(v);
    if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 100) ink++;
    hash = Math.imul(hash ^ v, 16777619) >>> 0;
  }
  return { colours: colours.size, ink: ink / (d.length / 4), hash };
}, png.toString('base64'));

// The trace a simulate job's view shows: in its result, or as its sample 0.
async function jobTrace(id) {
  const result = await (await fetch(`${server.url}/api/v1/jobs/${id}/result`)).json();
  return normaliseTrace(result.trace ? result.trace : await (await fetch(`${server.url}/api/v1/jobs/${id}/samples/0/trace`)).json());
}

// The robot view of the open simulation (`trace` is what it shows): drawn, a
// new picture at another slider time with every plot's cursor there, the
// faulty joint's colour turning at the first fault time, play and pause; in
// 3-D, orbiting with the mouse.
async function checkRobotView(page, kind, trace, name) {
  const sel = `[data-role=robot-view][data-kind=${kind}]`;
  await page.waitForSelector(`${sel}:not([data-state=loading])`, { timeout: DEADLINE_MS });
  const state = await page.getAttribute(sel, 'data-state');
  if (!check(state === 'ready', `${name}: the ${kind} robot view is drawn`, `${state}: ${await page.textContent(sel)}`)) return;
  const stage = await page.$(`${sel} [data-role=robot-stage]`);
  const setRow = async (i) => {
    await page.fill(`${sel} [data-role=robot-time]`, String(i));
    await page.waitForFunction((s) => {
      const t = Number(document.querySelector(s).dataset.t);
      const plots = [...document.querySelectorAll('.sim-view .js-plotly-plot')];
      return plots.length > 0 && plots.every((gd) => (gd.layout.shapes || []).at(-1)?.x0 === t);
    }, sel, { timeout: DEADLINE_MS }).catch(() => null);
    const plotsAt = await page.evaluate((s) => {
      const t = Number(document.querySelector(s).dataset.t);
      return [...document.querySelectorAll('.sim-view .js-plotly-plot')].map((gd) => (gd.layout.shapes || []).at(-1)?.x0 === t);
    }, sel);
    await stage.evaluate((e) => e.scrollIntoView({ block: 'center' }));  // clear of the sticky header
    const png = await stage.screenshot({ animations: 'disabled' });
    return { png, px: await pixels(page, png), t: Number(await page.getAttribute(sel, 'data-t')),
      colors: (await page.getAttribute(sel, 'data-colors')).split(','), plotsAt };
  };
  const first = faultTimes(trace).sort((x, y) => x.t - y.t)[0];
  const last = trace.data.t.length - 1;
  const after = first ? rowAt(trace, first.t) : last;
  const a = await setRow(0);
  check(a.px.colours > 16 && a.px.ink > 0.003, `${name}: the robot is drawn (not blank)`, JSON.stringify(a.px));
  const b = await setRow(first ? after - 1 : Math.round(last / 2));
  check(b.px.hash !== a.px.hash, `${name}: the picture changes with the slider`, `t ${a.t} and ${b.t}`);
  check(b.plotsAt.length >= 5 && b.plotsAt.every(Boolean), `${name}: every plot's cursor follows the slider to t = ${b.t}`, JSON.stringify(b.plotsAt));
  fs.writeFileSync(path.join(outDir, `${name}-robot-before-fault.png`), b.png);
  if (first) {
    const c = await setRow(after);
    fs.writeFileSync(path.join(outDir, `${name}-robot-after-fault.png`), c.png);
    const j = first.joint - 1;
    check(b.colors[j] === scaleColor(SUCCESS_SCALE, 1) && c.colors[j] === scaleColor(SUCCESS_SCALE, first.to) && c.px.hash !== b.px.hash,
      `${name}: joint ${first.joint} turns from healthy to ρ = ${first.to} at the fault time ${first.t} s`, `${b.colors[j]} at ${b.t} s, ${c.colors[j]} at ${c.t} s`);
    if (kind === 'planar') {
      const fill = await page.getAttribute(`${sel} [data-role=robot-joint][data-joint="${j}"]`, 'fill');
      check(fill === c.colors[j], `${name}: the joint's marker is drawn in that colour`, fill);
    }
  }
  // Play, then pause from inside the page on the first frame that moved the time, and watch two more
  // frames: no step of this depends on how fast the machine draws (at 0.25x one frame never spans the trace).
  await page.fill(`${sel} [data-role=robot-time]`, '0');
  await page.selectOption(`${sel} [data-role=robot-speed]`, '0.25');
  const played = await page.evaluate((s) => new Promise((resolve) => {
    const root = document.querySelector(s), button = root.querySelector('[data-role=robot-play]');
    const start = Number(root.dataset.index);
    const deadline = setTimeout(() => resolve({ start, index: Number(root.dataset.index), note: 'no frame in 120 s' }), 120000);
    const watch = new MutationObserver(() => {
      if (Number(root.dataset.index) === start) return;
      watch.disconnect();
      const wasPlaying = root.dataset.playing;
      button.click();
      const paused = { start, index: Number(root.dataset.index), wasPlaying, playing: root.dataset.playing };
      requestAnimationFrame(() => requestAnimationFrame(() => { clearTimeout(deadline); resolve({ ...paused, later: Number(root.dataset.index) }); }));
    });
    watch.observe(root, { attributes: true, attributeFilter: ['data-index'] });
    button.click();
  }), sel);
  check(played.index > played.start && played.wasPlaying === 'true' && played.playing === 'false' && played.later === played.index,
    `${name}: play advances the time, pause stops it`, JSON.stringify(played));
  if (kind === 'spatial') {
    await stage.evaluate((e) => e.scrollIntoView({ block: 'center' }));
    const box = await stage.boundingBox();
    const before = await pixels(page, await stage.screenshot());
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 160, box.y + box.height / 2 + 40, { steps: 8 });
    await page.mouse.up();
    const orbited = await stage.screenshot();
    fs.writeFileSync(path.join(outDir, `${name}-robot-orbited.png`), orbited);
    check((await pixels(page, orbited)).hash !== before.hash, `${name}: dragging orbits the camera`);
  }
  log(`${name}: robot view screenshots in ${outDir}`);
}

// A job view opens with one sentence: the requirement with its numbers, the answer with its confidence (verdict.js).
async function checkHeadline(page, scope, patterns, what) {
  const text = await page.$eval(`${scope} [data-role=headline]`, (e) => e.textContent).catch(() => '');
  const first = await page.$eval(scope, (v, sel) => {
    const el = v.querySelector(sel);
    // Nothing but the view's title may stand before it.
    return !!el && [...v.children].slice(0, 2).includes(el);
  }, '[data-role=headline]').catch(() => false);
  check(first && patterns.every((re) => re.test(text)), `${what} opens with its requirement and verdict`, text);
  return text;
}

async function shot(page, name, fullPage = true) {
  const file = path.join(outDir, `${name}.png`);
  await page.screenshot({ path: file, fullPage });
  log(`screenshot ${file}`);
}

async function waitReady(page, sel, timeout = DEADLINE_MS) {
  await page.waitForSelector(`${sel}[data-state]`, { timeout });
  const state = await page.getAttribute(sel, 'data-state');
  if (state !== 'ready') throw new Error(`${sel} ended in state ${state}: ${await page.textContent(sel)}`);
}

// A running job's live history (live-progress.js): at least 2 points drawn while it runs, then
// more, with the rate in its progress unit; cancelled, its view shows the wall time.
async function checkLiveGrowth(page, kind, spec, unit, what) {
  const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ kind, name: `e2e live ${kind}`, spec }) });
  const job = await res.json();
  if (!check(res.status === 201, `a long ${kind} job is accepted`, JSON.stringify(job))) return;
  await page.goto(`${server.url}/#/job/${job.id}`);
  const live = () => page.evaluate(() => {
    const p = document.querySelector('[data-role=live-progress]'), gd = document.getElementById('plot-live');
    if (!p || !gd || !gd.data) return null;
    return { status: p.dataset.status, points: Number(p.dataset.points), drawn: Math.max(0, ...gd.data.map((t) => (t.x || []).length)),
      parsed: Number(p.dataset.parsed), reads: Number(p.dataset.reads) };
  });
  const grown = (min) => page.waitForFunction((n) => {
    const p = document.querySelector('[data-role=live-progress]'), gd = document.getElementById('plot-live');
    return p && gd && gd.data && p.dataset.status === 'running' && Number(p.dataset.points) >= n && gd.data.some((t) => (t.x || []).length >= 2);
  }, min, { timeout: DEADLINE_MS, polling: 200 }).then(() => true, () => false);
  const first = (await grown(2)) ? await live() : null;
  check(first && first.status === 'running' && first.drawn >= 2, `${kind}: the live history shows ≥ 2 points while the job runs`, JSON.stringify(first));
  const second = first && (await grown(first.points + 1)) ? await live() : null;
  check(second && second.status === 'running' && second.points > first.points, `${kind}: the live history grows (${first?.points} → ${second?.points} ${what})`, JSON.stringify(second));
  // Each read parses only the rows it has not seen (growing-csv.js): the last read parsed fewer rows than it drew.
  check(second && second.reads >= 2 && second.parsed < second.points, `${kind}: a read parses only the new rows`, JSON.stringify(second));
  const rate = await page.textContent('[data-role=job-rate]').catch(() => '');
  check(new RegExp(`^rate [\\d.e+-]+ ${unit}/s · ETA`).test(rate), `${kind}: the rate is in ${unit}/s`, rate);
  await shot(page, `05c-live-${kind}`, false);
  await fetch(`${server.url}/api/v1/jobs/${job.id}/cancel`, { method: 'POST' });
  await page.waitForSelector('.job-view:is([data-state=ready], [data-state=error])', { timeout: DEADLINE_MS });
  const wall = await page.textContent('[data-role=job-wall]').catch(() => '');
  check(/^wall time (<1 s|\d)/.test(wall) && await page.textContent('[data-role=job-status]') === 'cancelled',
    `${kind}: the cancelled job shows its wall time`, wall);
}

// The Submit view's editor (CodeMirror), through its test hook window.ftclabEditor.
const specText = (page) => page.evaluate(() => window.ftclabEditor?.getText() ?? '');
const waitSpec = (page, re) => page.waitForFunction((src) => new RegExp(src).test(window.ftclabEditor?.getText() ?? ''), re.source);
const setSpec = (page, text) => page.evaluate((t) => window.ftclabEditor.setText(t), text);

// Loads an example into the form, edits it with `edit`, and returns the text.
async function loadExample(page, id, edit) {
  await page.goto(`${server.url}/#/submit`);
  await page.waitForSelector(`[data-role=example] option[value="${id}"]`, { state: 'attached' });
  await waitSpec(page, /.{10}/s);  // the default document, before the example replaces it
  await page.selectOption('[data-role=example]', id);
  const spec = JSON.parse(await specText(page));
  if (edit) { edit(spec); await setSpec(page, JSON.stringify(spec, null, 2)); }
  return spec;
}

const settled = (page) => page.waitForSelector('[data-role=validation]:is([data-state=valid], [data-state=invalid], [data-state=submitted])');
const fieldError = async (page) => (await page.$('[data-role=field-error]')) ? page.textContent('[data-role=field-error]') : null;

// Validates, then submits through the form; returns {id} from the jobs list it lands on, or {error}.
async function validateAndSubmit(page, name) {
  await page.click('[data-role=validate]');
  await settled(page);
  if (await page.getAttribute('[data-role=validation]', 'data-state') !== 'valid') return { error: await fieldError(page) };
  await page.fill('[data-role=name]', name);
  await page.click('[data-role=submit]');
  await Promise.race([page.waitForFunction(() => location.hash.startsWith('#/jobs?new=')), settled(page)]);
  const hash = await page.evaluate(() => location.hash);
  if (!hash.startsWith('#/jobs?new=')) return { error: await fieldError(page) };
  return { id: decodeURIComponent(hash.split('=')[1]) };
}

async function waitJobInList(page, id, timeout = 180000) {
  if (!(await page.evaluate(() => location.hash)).startsWith('#/jobs')) await page.goto(`${server.url}/#/jobs`);
  await page.waitForSelector(`tr[data-job="${id}"]`, { timeout: DEADLINE_MS });
  await page.waitForFunction((jid) => {
    const tr = document.querySelector(`tr[data-job="${jid}"]`);
    return tr && ['succeeded', 'failed', 'cancelled', 'interrupted'].includes(tr.dataset.status);
  }, id, { timeout, polling: 250 });
  return page.getAttribute(`tr[data-job="${id}"]`, 'data-status');
}

fs.mkdirSync(outDir, { recursive: true });
let server, context, userData;
const pageErrors = [];
try {
  server = await startServer();
  userData = fs.mkdtempSync(path.join(os.tmpdir(), 'ftclab-e2e-chromium-'));
  context = await chromium.launchPersistentContext(userData, {
    executablePath: chromiumPath, headless: true, viewport: { width: 1280, height: 800 },
    // --enable-unsafe-swiftshader: WebGL (the 3-D robot view) on the CPU, with no GPU; playwright adds it too.
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  context.setDefaultTimeout(DEADLINE_MS);  // every wait without its own deadline (playwright's default is 30 s)
  context.setDefaultNavigationTimeout(DEADLINE_MS);
  // Every hover the page draws, recorded as plotly receives it: none may use plotly's
  // own number formats (%{y:.4g}), only labels the page formatted (num() and the unit).
  const plotlyFormats = [];
  await context.exposeFunction('ftclabPlotlyFormat', (f) => { plotlyFormats.push(f); });
  await context.addInitScript(() => {
    let plotly;
    Object.defineProperty(window, 'Plotly', {
      configurable: true,
      get: () => plotly,
      set: (p) => {
        plotly = p;
        const react = p.react.bind(p);
        p.react = (gd, traces, ...rest) => {
          for (const t of traces || []) {
            if (typeof t.hovertemplate === 'string' && /%\{[^}]*:[^}]*\}/.test(t.hovertemplate)) window.ftclabPlotlyFormat(`${gd.id}: ${t.hovertemplate}`);
          }
          return react(gd, traces, ...rest);
        };
      },
    });
  });
  const page = context.pages()[0] || await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  const notFound = [];
  page.on('response', (r) => { if (r.status() === 404 && !/\/api\//.test(r.url())) notFound.push(r.url()); });
  page.on('dialog', (d) => d.accept());
  log(`chromium ${context.browser()?.version() ?? ''} up`);

  // 1. The jobs list, empty.
  await page.goto(`${server.url}/#/jobs`);
  await page.waitForSelector('table.jobs tbody tr');
  check(await page.isVisible('text=No jobs yet'), 'empty jobs list says so');
  // A fresh server greets with three one-click starts (tried at the end, from the Jobs view).
  const starts = await page.$$eval('[data-role=get-started][open] [data-role^=start-]', (b) => b.map((x) => x.dataset.role));
  check(JSON.stringify(starts) === '["start-reproduce","start-campaign","start-tune"]', 'a fresh server shows the three one-click starts', starts.join(','));
  await shot(page, '00-first-run', false);
  check(await page.getAttribute('#health', 'class') !== 'health bad', 'health indicator not red');
  // The page's icon is inline: no request for /favicon.ico, no 404 for any file of the page.
  check(/^data:image\/svg\+xml,/.test(await page.getAttribute('link[rel=icon]', 'href') || '') && notFound.length === 0,
    'an inline icon, and no file of the page answered 404', notFound.join(', '));
  // The token box only when the server needs a token (it answers 401 without one).
  await page.waitForFunction(() => document.body.dataset.auth);
  check(await page.getAttribute('body', 'data-auth') === 'off' && await page.isHidden('input[aria-label="API token"]'),
    'authentication off: no API token box');
  await page.route('**/api/v1/jobs?limit=1', (r) => r.fulfill({ status: 401, contentType: 'application/json',
    body: JSON.stringify({ error: { code: 'unauthorized', message: 'this server needs a bearer token', path: '' } }) }));
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.auth === 'on');
  check(await page.isVisible('input[aria-label="API token"]'), 'authentication on (401 without a token): the API token box is shown');
  await page.unroute('**/api/v1/jobs?limit=1');
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.auth === 'off');

  // The submit page opens on the selected kind's default document, not an empty box, and follows the kind while untouched.
  await page.goto(`${server.url}/#/submit`);
  await waitSpec(page, /.{10}/s);
  check(await page.inputValue('[data-role=example]') === 'paper-healthy', 'simulate opens on the paper\'s scenario',
    await page.inputValue('[data-role=example]'));
  await page.selectOption('[data-role=kind]', 'tune');
  await waitSpec(page, /"parameters"/);
  check(await page.inputValue('[data-role=example]') === 'tune-aftc', 'tune opens on the AFTC tuning example');
  await settled(page);
  check(await page.getAttribute('[data-role=validation]', 'data-state') === 'valid', 'the default tune document is valid');

  // The editor's schema assistance (the scenario's JSON Schema from GET /api/v1/schemas/scenario).
  await page.selectOption('[data-role=kind]', 'simulate');
  await waitSpec(page, /"controller"/);
  await page.waitForFunction(() => window.ftclabEditor?.getSchema()?.properties?.faults);
  await setSpec(page, '{\n  "controller": {"type": "aftc"},\n  \n  "simulation": {"duration": 20.0, "dt": 0.001}\n}');
  await page.click('.cm-content .cm-line:nth-child(3)');
  await page.keyboard.press('End');
  await page.keyboard.type('"');  // a key's quote opens the completion
  await page.waitForSelector('.cm-tooltip-autocomplete li');
  const offered = await page.$$eval('.cm-tooltip-autocomplete li .cm-completionLabel', (els) => els.map((e) => e.textContent));
  check(offered.includes('faults') && !offered.includes('controller'), 'completion in the top-level object offers faults (not the keys it has)', offered.join(','));
  await shot(page, '01-submit-completion', false);
  await page.keyboard.type('fau');
  await page.waitForFunction(() => document.querySelector('.cm-tooltip-autocomplete li[aria-selected] .cm-completionLabel')?.textContent === 'faults');
  await page.keyboard.press('Enter');
  check(/\n {2}"faults": \n/.test(await specText(page)), 'picking a property inserts its key', await specText(page));
  // Ctrl-Space in the gains of an ntsmc controller: ntsmc's gains (if/then on the controller's type).
  const gains = '{\n  "controller": {"type": "ntsmc", "gains": {}}\n}';
  await setSpec(page, gains);
  await page.evaluate((pos) => { const v = window.ftclabEditor.view; v.focus(); v.dispatch({ selection: { anchor: pos } }); }, gains.indexOf('{}') + 1);
  await page.keyboard.press('Control+Space');
  await page.waitForSelector('.cm-tooltip-autocomplete li');
  const gainNames = await page.$$eval('.cm-tooltip-autocomplete li .cm-completionLabel', (els) => els.map((e) => e.textContent));
  check(gainNames.includes('sigma1') && !gainNames.includes('k1'), 'Ctrl-Space in an ntsmc controller\'s gains offers ntsmc\'s gains', gainNames.join(','));
  await page.keyboard.press('Escape');
  // A campaign's schema holds the scenario under $defs: completion follows the $ref (when the server has it).
  const schemaKinds = (await (await fetch(`${server.url}/api/v1/schemas`)).json()).schemas.map((x) => x.kind);
  if (schemaKinds.includes('campaign')) {
    await page.selectOption('[data-role=example]', 'mc-paper-robustness');
    await page.waitForFunction(() => window.ftclabEditor?.getSchema()?.properties?.dispersions);
    const mc = '{\n  "scenario": {"controller": {"type": "ntsmc", "gains": {}}},\n  "samples": 10\n}';
    await setSpec(page, mc);
    await page.evaluate((pos) => { const v = window.ftclabEditor.view; v.focus(); v.dispatch({ selection: { anchor: pos } }); }, mc.indexOf('{}') + 1);
    await page.keyboard.press('Control+Space');
    await page.waitForSelector('.cm-tooltip-autocomplete li');
    const mcGains = await page.$$eval('.cm-tooltip-autocomplete li .cm-completionLabel', (els) => els.map((e) => e.textContent));
    check(mcGains.includes('sigma1'), 'in a campaign, completion follows the $ref to the scenario (ntsmc\'s gains)', mcGains.join(','));
    await page.keyboard.press('Escape');
    // A uniform dispersion is offered what its distribution's propertyNames allow; the CLI-only scenario_file is never offered.
    const disp = '{\n  "dispersions": [{"distribution": "uniform", }],\n  "samples": 10\n}';
    const offeredAt = async (pos) => {
      await page.evaluate((p) => { const v = window.ftclabEditor.view; v.focus(); v.dispatch({ selection: { anchor: p } }); }, pos);
      await page.keyboard.press('Control+Space');
      await page.waitForSelector('.cm-tooltip-autocomplete li');
      const labels = await page.$$eval('.cm-tooltip-autocomplete li .cm-completionLabel', (els) => els.map((e) => e.textContent));
      await page.keyboard.press('Escape');
      return labels;
    };
    await setSpec(page, disp);
    const dispKeys = await offeredAt(disp.indexOf('}]'));
    check(dispKeys.slice().sort().join() === 'high,low,path', 'a uniform dispersion is offered path, low and high only (propertyNames)', dispKeys.join(','));
    const topKeys = await offeredAt(1);
    check(topKeys.includes('scenario') && !topKeys.includes('scenario_file'), 'the CLI-only scenario_file is not offered', topKeys.join(','));
    await page.selectOption('[data-role=example]', 'paper-healthy');
    await page.waitForFunction(() => window.ftclabEditor?.getSchema()?.properties?.faults);
  } else log(`the server has no campaign schema (schemas: ${schemaKinds.join(', ')}): the campaign completion is not checked`);
  // The server's error on /simulation/dt as a lint mark on that line, with its message at the line's end.
  const badDt = JSON.stringify({ controller: { type: 'aftc' }, simulation: { duration: 20.0, dt: -1 }, faults: [] }, null, 2);
  await setSpec(page, badDt);
  await page.click('[data-role=validate]');
  await settled(page);
  const dtLine = badDt.split('\n').findIndex((l) => /"dt": -1/.test(l)) + 1;
  await page.waitForSelector('.cm-lintRange-error');
  const lint = await page.evaluate(() => {
    const v = window.ftclabEditor.view;
    const lineOf = (el) => el && v.state.doc.lineAt(v.posAtDOM(el)).number;
    const marker = document.querySelector('.cm-gutter-lint .cm-lint-marker-error')?.closest('.cm-gutterElement');
    const r = marker?.getBoundingClientRect();
    const beside = r && v.posAtCoords({ x: v.contentDOM.getBoundingClientRect().left + 4, y: (r.top + r.bottom) / 2 });
    return { range: lineOf(document.querySelector('.cm-lintRange-error')), marker: beside == null ? null : v.state.doc.lineAt(beside).number,
      inline: document.querySelector('[data-role=inline-error]')?.textContent || '' };
  });
  check(lint.range === dtLine && lint.marker === dtLine && /simulation\/dt/.test(lint.inline),
    'the server\'s error is a lint mark on the dt line (range, gutter, message)', `${JSON.stringify(lint)}, want line ${dtLine}`);
  // Hovering a key shows its description from the schema.
  const dtBox = await page.evaluate((pos) => { const c = window.ftclabEditor.view.coordsAtPos(pos); return { x: c.left, y: (c.top + c.bottom) / 2 }; }, badDt.indexOf('"dt"') + 2);
  await page.mouse.move(dtBox.x, dtBox.y);
  await page.waitForSelector('.cm-schema-hover', { timeout: DEADLINE_MS }).catch(() => null);
  const hoverText = (await page.$('.cm-schema-hover')) ? await page.textContent('.cm-schema-hover') : '';
  check(/RK4 step/.test(hoverText), 'hovering a key shows its schema description', hoverText);
  await shot(page, '01-submit-lint', false);
  // A JSON syntax error is marked where the parse stops (line 2: the trailing comma's '}').
  await setSpec(page, '{\n  "simulation": {"dt": 0.001,}\n}');
  const synLine = await page.waitForFunction(() => {
    const v = window.ftclabEditor.view, el = document.querySelector('.cm-lintRange-error');
    return el && v.state.doc.lineAt(v.posAtDOM(el)).number;
  }, null, { timeout: DEADLINE_MS }).then((r) => r.jsonValue()).catch(() => null);
  check(synLine === 2, 'a JSON syntax error is a lint mark on its line', `line ${synLine}`);
  // A diagnostic with neither a path nor offsets is skipped, not thrown on; offsets past the end are clamped.
  const diagErr = await page.evaluate(() => {
    try { window.ftclabEditor.setDiagnostics([{ message: 'nowhere' }, { from: 1e9, message: 'past the end' }]); return ''; } catch (e) { return String(e); }
  });
  check(diagErr === '', 'setDiagnostics skips an entry without a place and clamps offsets', diagErr);
  await page.evaluate(() => window.ftclabEditor.setDiagnostics([]));

  // The submit page lists the server's controllers from GET /api/v1/controllers.
  await page.goto(`${server.url}/#/submit`);
  await page.waitForSelector('[data-role=controllers] [data-controller=pd]', { state: 'attached' });
  const listed = await page.$$eval('[data-role=controllers] [data-controller]', (els) => els.map((e) => e.dataset.controller));
  const builtIn = ['aftc', 'ntsmc', 'ctc', 'pd'];
  check(JSON.stringify(listed.slice(0, 4)) === JSON.stringify(builtIn), 'the page lists the registry\'s built-in controllers', listed.join(','));
  // A plugin's controllers follow, with their gains and the file they came from; one of them joins the campaign below.
  const pluginControllers = listed.slice(4);
  check(plugins.length === 0 || pluginControllers.length > 0, 'the page lists the plugin controllers', listed.join(','));
  for (const name of pluginControllers) {
    const box = `[data-role=controllers] [data-controller="${name}"]`;
    const gainRows = await page.$$eval(`${box} table.gains tr`, (rows) => rows.length - 1);
    const text = await page.textContent(box);
    check(gainRows > 0 && plugins.some((p) => text.includes(p)), `plugin controller ${name} shows its gains and its file`, text);
  }
  const pluginInCampaign = pluginControllers[0];

  // 2. Submit form: a validation error lands next to its field, then a small campaign.
  const campaign = await loadExample(page, 'mc-paper-robustness', (s) => {
    s.dispersions[0].high = 1.3;
    if (pluginInCampaign) s.controllers.push(pluginInCampaign);
    // A contender object beside the names: its name is its key in every view (the mock's canned summary has none).
    if (!useMock) s.controllers.push({ name: 'ctc_stiff', type: 'ctc', gains: { kp: 2 } });
  });
  await page.click('[data-role=validate]');
  await settled(page);
  const errPath = await page.getAttribute('[data-role=field-error]', 'data-path');
  const errText = await page.textContent('[data-role=field-error]');
  check(/dispersions\/0\/high/.test(errPath), 'validate error names the field', `path=${errPath} text=${errText}`);
  check(/line \d+/.test(errText), 'validate error shows its line in the editor', errText);
  await shot(page, '02-submit-validation-error', false);
  const samples = 24;
  await setSpec(page, JSON.stringify({ ...campaign, dispersions: campaign.dispersions.map((d, i) => (i === 0 ? { ...d, high: 1.0 } : d)), samples }, null, 2));
  const sub = await validateAndSubmit(page, 'e2e campaign');
  if (!check(sub.id, 'campaign submitted through the form', sub.error)) throw new Error('cannot go on without a campaign');
  await page.waitForSelector(`tr[data-job="${sub.id}"] .progress`);
  check(true, 'campaign shows in the jobs list with a progress bar');
  const status = await waitJobInList(page, sub.id);
  check(status === 'succeeded', 'campaign succeeded in the jobs list', status);
  const progressText = await page.textContent(`tr[data-job="${sub.id}"] .progress`);
  check(/100%/.test(progressText), 'finished campaign shows 100%', progressText);
  const wallCell = await page.textContent(`tr[data-job="${sub.id}"] td:nth-child(7)`);
  check(/^took (<1 s|\d+ s|\d+ min \d+ s)$/.test(wallCell), 'a finished job in the list shows the time it took', wallCell);

  // 3. The campaign view: every plot holds data.
  await page.click(`tr[data-job="${sub.id}"] [data-role=open]`);
  await waitReady(page, '.job-view');
  {
    const wall = await page.textContent('[data-role=job-wall]').catch(() => '');
    check(/^wall time (<1 s|\d+ s|\d+ min \d+ s)$/.test(wall) && !(await page.$('[data-role=job-rate]')), 'a finished job\'s header shows its wall time, not rate and ETA', wall);
  }
  const ctrls = campaign.controllers.length;
  const nDisp = campaign.dispersions.length;
  if (!useMock) {
    const names = await page.$$eval('.campaign-view table tr td:first-child', (tds) => tds.map((td) => td.textContent));
    check(names.includes('ctc_stiff'), 'the contender object is listed under its name', names.join(','));
  }
  {
    const summary = await (await fetch(`${server.url}/api/v1/jobs/${sub.id}/result`)).json();
    const first = campaign.controllers.map((c) => (typeof c === 'string' ? c : c.name))[0];
    const C = summary.controllers[first];
    await checkHeadline(page, '.campaign-view', [
      new RegExp(`^${first} meets ‘error ≤ ${num(campaign.scenario.evaluation?.tolerance ?? 0.01)} rad after ${num(campaign.scenario.evaluation?.settle_time ?? 5)} s, no divergence’`),
      new RegExp(`in ${(100 * C.success_rate).toFixed(1)}% of ${C.runs} runs \\(≥ \\d+\\.\\d% at 95%\\)`)], 'the campaign view');
  }
  const success = await plotData(page, 'plot-success');
  check(success && success.traces[0].y === ctrls && success.traces[0].finiteY === ctrls, 'success-rate plot has a bar per controller', JSON.stringify(success));
  const ecdf = await plotData(page, 'plot-ecdf');
  // (runs per controller from the legend: the mock serves a canned 40-sample campaign)
  {
    const tol = campaign.scenario.evaluation?.tolerance ?? 0.01;
    check(ecdf && ecdf.shapeNames.includes(`tolerance ${num(tol)} rad`) && ecdf.labels.includes(`tolerance ${num(tol)} rad`),
      'the campaign\'s error ECDF marks and labels the tolerance', JSON.stringify(ecdf && ecdf.labels));
  }
  check(ecdf && ecdf.traces.length === ctrls && ecdf.traces.every((t) => t.x > 0 && t.x <= Number(/\((\d+) runs\)/.exec(t.name)[1])) &&
    (useMock || ecdf.traces.every((t) => t.name.includes(`(${samples} runs)`))), 'ECDF plot has a curve per controller with points', JSON.stringify(ecdf));
  const map = await plotData(page, 'plot-robustness');
  {
    // As many bins as about ten samples fill: ⌊√(n/10)⌋ per axis, 2 to 12 (mapBins); empty bins marked ✕.
    const n = Number(/(\d+) runs\)/.exec(ecdf.traces[0].name)[1]);
    const bins = Math.max(2, Math.min(12, Math.floor(Math.sqrt(n / 10))));
    check(map && map.traces[0].z && map.traces[0].z[0] === bins && map.traces[0].z[1] === bins && map.traces[0].zFilled > 0 &&
      map.traces[1].name === 'no samples' && map.traces[1].x === bins * bins - map.traces[0].zFilled,
    `robustness map has ${bins} x ${bins} bins for ${n} samples, the empty ones marked`, JSON.stringify(map));
  }
  await page.selectOption('[data-role=map-y]', '/faults/0/start');
  await page.waitForFunction(() => /samples\.csv/.test(document.querySelector('#plot-robustness').closest('section').textContent));
  const map2 = await plotData(page, 'plot-robustness');
  check(map2 && map2.traces[0].zFilled > 0, 'robustness map re-binned over another dispersion', JSON.stringify(map2));
  const sens = await plotData(page, 'plot-sensitivity');
  check(sens && sens.traces.length === ctrls && sens.traces.every((t) => t.y === nDisp), 'sensitivity bars per controller and dispersion', JSON.stringify(sens));
  const paired = await plotData(page, 'plot-paired');
  check(paired && paired.traces.length === 3 && paired.traces[0].y === (ctrls * (ctrls - 1)) / 2, 'paired comparison plot has every pair', JSON.stringify(paired));
  const dl = await page.evaluate(async () => Promise.all([...document.querySelectorAll('a.download[href^="/api/"]')].map(async (a) => {
    const r = await fetch(a.getAttribute('href'));
    return { href: a.getAttribute('href'), status: r.status, bytes: (await r.text()).length };
  })));
  check(dl.length === 2 && dl.every((d) => d.status === 200 && d.bytes > 100), 'downloads (summary.json, samples.csv) are served', JSON.stringify(dl));
  if (!useMock) {  // the report file (docs/web.md, "Report file"; report-e2e.mjs renders one)
    const rep = await page.evaluate(async () => {
      const r = await fetch(document.querySelector('[data-role=report-download] a').getAttribute('href'));
      return { status: r.status, type: r.headers.get('content-type'), filled: (await r.text()).includes('"samples_csv"') };
    });
    check(rep.status === 200 && /^text\/html/.test(rep.type) && rep.filled, 'the job view links its report file, served with the job\'s documents', JSON.stringify(rep));
  }
  const worstRows = await page.$$eval('table.worst tbody tr', (r) => r.length);
  check(worstRows >= ctrls, 'worst-samples tables have rows', String(worstRows));
  {
    // The replay button is the first column; a seed is the exact integer of samples.csv, never 3.659e+15.
    const firstCells = await page.$$eval('table.worst tbody tr td:first-child', (tds) => tds.map((td) => !!td.querySelector('[data-role=replay]')));
    check(firstCells.length > 0 && firstCells.every(Boolean), 'the worst samples\' replay button is their first column');
    const seeds = await page.$$eval('table.worst [data-path="/simulation/seed"]', (els) => els.map((e) => e.textContent));
    const csvText = await (await fetch(`${server.url}/api/v1/jobs/${sub.id}/samples.csv`)).text();
    const csvSeeds = new Set(csvObjects(csvText).map((r) => r['/simulation/seed']));
    check((seeds.length > 0 || !csvText.includes('/simulation/seed')) && seeds.every((t) => /^\d+$/.test(t) && csvSeeds.has(t)), 'seeds are shown as the exact integers of samples.csv', JSON.stringify(seeds.slice(0, 3)));
  }
  {
    // Headers carry the units the service states: the metric's, and each dispersed field's from the scenario schema's x-unit.
    const heads = await page.$$eval('table.worst thead th', (ths) => ths.map((t) => t.textContent));
    check(heads.includes('max error [rad]') && heads.includes('faults/0/start [s]') && heads.includes('disturbance/amplitude/1 [N m]') &&
      heads.includes('plant/link_mass_scale/1') && heads.includes('faults/0/effectiveness'),
    'worst-samples headers show units (a pure number none)', JSON.stringify(heads));
    const titles = await page.$$eval('.campaign-view section h3', (hs) => hs.map((x) => x.textContent));
    const mapY = await page.$eval('[data-role=map-y] option:checked', (o) => o.textContent);
    check(titles.includes('max_error_after_settle [rad]') && mapY === '/faults/0/start [s]', 'the error statistics and the robustness map\'s axes name their units', JSON.stringify({ titles, mapY }));
  }
  if (useMock) {
    const slurm = await page.$eval('[data-role=executor]', (e) => e.textContent).catch(() => '');
    check(/on Slurm: 4 shards · Slurm jobs 41, 42/.test(slurm), 'a campaign on Slurm shows its shards and Slurm jobs', slurm);
  }
  await shot(page, '03-campaign');
  await page.screenshot({ path: path.join(outDir, '03-campaign-top.png') });

  // 4. Replay the worst AFTC sample: its time series.
  const replay = await page.$('table.worst [data-role=replay][data-controller=aftc]') || await page.$('table.worst [data-role=replay]');
  const k = await replay.getAttribute('data-sample'), ctrl = await replay.getAttribute('data-controller');
  const worstError = Number((await replay.evaluate((b) => b.closest("tr").children[2].querySelector('[data-value]')?.dataset.value ?? b.closest("tr").children[2].textContent)));
  await replay.click();
  await waitReady(page, '.sample-view');
  await checkHeadline(page, '.sample-view .sim-view', [/^\w+ (meets|misses) ‘error ≤ [\d.]+ rad after [\d.]+ s, no divergence’ in this run/, /(max error after settling [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad|diverged)/],
    'the replayed sample');
  const expectRows = Math.round(campaign.scenario.simulation.duration / campaign.scenario.simulation.dt / (campaign.scenario.simulation.record_every || 10));
  for (const id of ['plot-angles', 'plot-errors', 'plot-errors-log', 'plot-torques', 'plot-base', ...(ctrl === 'aftc' ? ['plot-aftc'] : []), 'plot-rho']) {
    const d = await plotData(page, id);
    check(d && d.traces.length > 0 && d.traces.every((t) => t.x > 50 && t.x === t.y), `replay ${id} holds time series`, JSON.stringify(d));
    if (id === 'plot-angles') check(d && d.traces.length === 4, 'joint angles: q1, q1_ref, q2, q2_ref', JSON.stringify(d));
    if (id === 'plot-errors') check(d && d.faultMarks >= 1, 'fault times marked on the plots', JSON.stringify(d));
    if (id === 'plot-errors' || id === 'plot-errors-log') {
      const settle = campaign.scenario.evaluation?.settle_time ?? 5, tol = campaign.scenario.evaluation?.tolerance ?? 0.01;
      check(d && d.shapeNames.includes('settle time') && d.shapeNames.includes('tolerance') && d.labels.includes(`settle time ${num(settle)} s`) &&
        d.labels.includes(id === 'plot-errors' ? `tolerance ±${num(tol)} rad` : `tolerance |e| ≤ ${num(tol)} rad`),
      `${id}: the settle time and the tolerance band are marked and labelled`, JSON.stringify(d && d.labels));
    }
  }
  const traceInfo = await page.evaluate(() => {
    const gd = document.getElementById('plot-errors');
    let max = 0;
    for (const t of gd.data) t.x.forEach((x, i) => { if (x >= 5) max = Math.max(max, Math.abs(t.y[i])); });
    return { max, tEnd: gd.data[0].x[gd.data[0].x.length - 1] };
  });
  check(Math.abs(traceInfo.tEnd - campaign.scenario.simulation.duration) < 1e-6, 'replayed trace runs to the end of the scenario', JSON.stringify(traceInfo));
  check(Number.isFinite(worstError) ? traceInfo.max <= worstError * 1.0001 && traceInfo.max >= worstError * 0.7 : true,
    'replayed tracking error matches the worst-samples table', `trace max |e| after 5 s ${traceInfo.max}, table ${worstError}`);
  log(`replayed sample ${k} with ${ctrl} (${expectRows} rows expected at most, decimated for plotting)`);
  // The replayed document's robot geometry is drawn; a document without one (an older server) has no robot view.
  const replayDoc = await (await fetch(server.url + await page.getAttribute('.sample-view a.download[href*="/samples/"]', 'href'))).json();
  if (replayDoc.robot) await checkRobotView(page, replayDoc.robot.kind, normaliseTrace(replayDoc), '04-replay');
  else check(!(await page.$('[data-role=robot-view]')), 'a replay without robot geometry shows no robot view');
  await shot(page, '04-replay-worst-sample');

  // 5. A tuning job's view (or, when the server has no tune kind, a simulation).
  const kinds = (await (await fetch(`${server.url}/api/v1/health`)).json()).kinds;
  log(`job kinds on this server: ${kinds ? kinds.join(', ') : '(not listed)'}`);
  await loadExample(page, 'tune-aftc', (s) => { s.max_evaluations = 6; s.train_samples = 4; s.validation_samples = 8; });
  const tune = await validateAndSubmit(page, 'e2e tuning');
  if (kinds && !kinds.includes('tune')) check(!tune.id, 'a tune job is refused by a server without the tune kind', tune.error);
  if (tune.id) {
    const st = await waitJobInList(page, tune.id, 300000);
    check(st === 'succeeded', 'tuning job succeeded', st);
    await page.click(`tr[data-job="${tune.id}"] [data-role=open]`);
    await waitReady(page, '.job-view');
    const obj = await plotData(page, 'plot-objective');
    check(obj && obj.traces.length === 2 && obj.traces[0].y > 0 && obj.traces[0].y === obj.traces[1].y, 'objective per evaluation and best so far', JSON.stringify(obj));
    const pc = await plotData(page, 'plot-parcoords');
    check(pc && pc.traces[0].dims && pc.traces[0].dims.length >= 2 && pc.traces[0].dims.every((n) => n === obj.traces[0].y), 'parallel coordinates over the evaluated gains', JSON.stringify(pc));
    await checkHeadline(page, '.tuning-view', [/max_error_after_settle [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad → [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad on \d+ validation samples/, /success [\d.]+% \(≥ [\d.]+% at 95%\)/], 'the tuning view');
    const table = await page.textContent('.tuning-view table');
    check(/initial/.test(table) && /best/.test(table) && /validation/.test(table), 'initial vs best table with train and validation');
    if (!useMock) {
      const verdict = await page.textContent('.tuning-view [data-role=verdict]');
      check(/on validation: (.*better|no improvement|lower, but)/.test(verdict), 'the validation verdict is shown', verdict);
      check(/≥ \d/.test(table), 'validation success with its 95% lower bound', table);
    }
    await shot(page, '05-tuning');
    // "Use these gains": Submit opens on a campaign of the tuning campaign with the best gains on its scenario's controller.
    const tuneResult = await (await fetch(`${server.url}/api/v1/jobs/${tune.id}/result`)).json();
    await page.click('.tuning-view [data-role=use-gains]');
    await page.waitForFunction(() => location.hash === '#/submit');
    await waitSpec(page, /"gains"/);
    await settled(page);
    const tunedCampaign = JSON.parse(await specText(page));
    check(await page.inputValue('[data-role=kind]') === 'montecarlo' && tunedCampaign.samples === tuneResult.spec.validation_samples &&
      Object.entries(tuneResult.best.gains).every(([g, v]) => tunedCampaign.scenario.controller.gains[g] === v),
    'the tuning view\'s "use these gains" opens Submit with a campaign on the best gains', JSON.stringify(tunedCampaign.scenario?.controller));
    if (!useMock) check(await page.getAttribute('[data-role=validation]', 'data-state') === 'valid', 'that campaign spec is valid', await page.textContent('[data-role=validation]'));
  } else {
    log(`NOTE: the server refused the tune job (${tune.error}); the tuning view is checked against the mock only, ` +
      'and a simulation job\'s view below (reproduction) stands in');
  }

  // 5p. A multi-objective (Pareto) tune's view, on the tiny spec the fixture was made with: the front
  // with every evaluation, the knee, a clicked point's details, "use these gains" and the hypervolume.
  if (!kinds || kinds.includes('tune')) {
    const spec = paretoFixtureSpec(JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'tune', 'aftc_pareto.json'), 'utf8')));
    const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'tune', name: 'e2e pareto', spec }) });
    const job = await res.json();
    if (check(res.status === 201 && job.id, 'a Pareto tune job is accepted', JSON.stringify(job))) {
      await page.goto(`${server.url}/#/jobs`);
      const st = await waitJobInList(page, job.id, 300000);
      check(st === 'succeeded', 'the Pareto tune job succeeded', st);
      await page.goto(`${server.url}/#/job/${job.id}`);
      await waitReady(page, '.job-view');
      const result = await (await fetch(`${server.url}/api/v1/jobs/${job.id}/result`)).json();
      const evaluations = (await (await fetch(`${server.url}/api/v1/jobs/${job.id}/history.csv`)).text()).trim().split('\n').length - 1;
      const front = result.pareto.length;
      await checkHeadline(page, '.pareto-view', [new RegExp(`^${front} front points for \\w+; the suggested knee \\(evaluation \\d+\\) (keeps|does not keep) every constraint with 95% confidence on \\d+ validation samples`),
        /max_torque ≤ [\d.]+ N m (holds|is not confirmed|blocked it)/, / rad/], 'the Pareto view');
      const fp = await page.evaluate(() => {
        const gd = document.getElementById('plot-pareto');
        if (!gd || !gd.data) return null;
        const by = Object.fromEntries(gd.data.map((t) => [t.name, t]));
        const n = (name) => (by[name] ? by[name].x.length : -1);
        const v = by['front on validation (95% interval)'];
        return { all: n('every evaluation (training)') + n('violates a constraint'), train: n('front on training'), validation: v ? v.x.length : -1,
          bars: v ? v.error_x.array.length + v.error_y.array.length : 0, knee: n('knee (suggested)'),
          titles: [gd.layout.xaxis.title.text, gd.layout.yaxis.title.text] };
      });
      check(fp && fp.all === evaluations && evaluations === result.evaluations, `the front plot shows every evaluation (${evaluations})`, JSON.stringify(fp));
      check(fp && fp.train === front && fp.validation === front && fp.bars === 2 * front,
        `the front's ${front} points on training and on validation with 95% error bars`, JSON.stringify(fp));
      check(fp && fp.knee === (result.knee ? 1 : 0), 'the knee is marked', JSON.stringify(fp));
      check(fp && /quantile\(0\.95\) of max_error_after_settle \[rad\]/.test(fp.titles[0]) && /mean of control_energy \[N² m² s\]/.test(fp.titles[1]),
        'the axes name metric, aggregate and unit', JSON.stringify(fp?.titles));
      // Click the knee's training point (in the plot's own coordinates): its details open.
      const k = result.knee ? result.knee.index : 0;
      await page.$eval('#plot-pareto', (e) => e.scrollIntoView({ block: 'center' }));
      const at = await page.evaluate((idx) => {
        const gd = document.getElementById('plot-pareto');
        const t = gd.data.find((d) => d.name === 'front on training');
        const i = t.customdata.indexOf(idx), xa = gd._fullLayout.xaxis, ya = gd._fullLayout.yaxis, r = gd.getBoundingClientRect();
        return { x: r.left + xa._offset + xa.l2p(xa.d2l(t.x[i])), y: r.top + ya._offset + ya.l2p(ya.d2l(t.y[i])) };
      }, k);
      await page.mouse.move(at.x - 3, at.y - 3);
      await page.mouse.move(at.x, at.y);
      await page.mouse.click(at.x, at.y);
      const opened = await page.waitForSelector(`[data-role=pareto-details][data-index="${k}"]`, { timeout: DEADLINE_MS }).then(() => true, () => false);
      if (check(opened, `clicking front point ${k} in the plot opens its details`)) {
        const text = await page.textContent('[data-role=pareto-details]');
        const names = result.spec.parameters.map((q) => q.name);
        check(names.every((nm) => text.includes(nm)) && /success rate/.test(text) && /≥ \d/.test(text) &&
          /max_torque/.test(text) && /(holds|not shown to hold) with 95% confidence/.test(text) && /Use these gains/.test(text),
        'the details show the gains, success with its 95% lower bound and each constraint with its confidence', text);
      }
      const hv = await plotData(page, 'plot-hypervolume');
      check(hv && hv.traces.length === 1 && hv.traces[0].finiteY === result.hypervolume.per_generation.length,
        `hypervolume per generation (${result.hypervolume.per_generation.length} generations)`, JSON.stringify(hv));
      check(/reference point \((derived|given)\): .*max_error_after_settle = [-\d.e+·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad/.test(await page.textContent('[data-role=hv-reference]')),
        'the hypervolume\'s reference point is stated with units', await page.textContent('[data-role=hv-reference]'));
      await shot(page, '05p-pareto');
      await page.$eval('#plot-pareto', (e) => e.scrollIntoView({ block: 'start' }));
      await page.evaluate(() => window.scrollBy(0, -60));  // clear of the sticky header
      await shot(page, '05p-pareto-front', false);
      if (opened) {
        await page.click('[data-role=use-gains]');
        await page.waitForFunction(() => location.hash === '#/submit');
        await waitSpec(page, /"gains"/);
        await settled(page);
        const campaign = JSON.parse(await specText(page));
        const gains = result.pareto[k].gains;
        check(await page.inputValue('[data-role=kind]') === 'montecarlo' &&
          Object.entries(gains).every(([g, v]) => campaign.scenario.controller.gains[g] === v) && campaign.scenario.controller.type === result.controller,
        '"use these gains" opens Submit with a campaign on those gains', JSON.stringify(campaign.scenario?.controller));
        check(await page.getAttribute('[data-role=validation]', 'data-state') === 'valid', 'that campaign spec is valid',
          await page.textContent('[data-role=validation]'));
        // Back on the front: the table's details button, then a trace of the point (a simulate job of the nominal scenario).
        await page.goto(`${server.url}/#/job/${job.id}`);
        await waitReady(page, '.job-view');
        await page.click(`[data-role=pick-point] >> nth=${k}`);
        await page.waitForSelector(`[data-role=pareto-details][data-index="${k}"]`);
        await page.click('[data-role=simulate-gains]');
        await page.waitForFunction((id) => /^#\/job\/\d+$/.test(location.hash) && location.hash !== `#/job/${id}`, job.id);
        await waitReady(page, '.job-view', DEADLINE_MS);
        const angles = await plotData(page, 'plot-angles');
        check(angles && angles.traces.length > 0 && angles.traces.every((t) => t.x > 10), 'a front point\'s nominal scenario runs as a simulate job with its time series', JSON.stringify(angles));
      }
    }
  }

  // 5q. Three objectives: the three pairs side by side, each with the whole front and the knee.
  if (!kinds || kinds.includes('tune')) {
    const spec = paretoFixtureSpec(JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'tune', 'aftc_pareto.json'), 'utf8')), true);
    const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'tune', name: 'e2e pareto 3', spec }) });
    const job = await res.json();
    if (check(res.status === 201 && job.id, 'a three-objective Pareto tune job is accepted', JSON.stringify(job))) {
      await page.goto(`${server.url}/#/jobs`);
      check(await waitJobInList(page, job.id, 300000) === 'succeeded', 'the three-objective tune succeeded');
      await page.goto(`${server.url}/#/job/${job.id}`);
      await waitReady(page, '.job-view');
      const result = await (await fetch(`${server.url}/api/v1/jobs/${job.id}/result`)).json();
      const pairs = await page.evaluate(() => {
        const gd = document.getElementById('plot-pareto');
        const axes = [...new Set(gd.data.map((t) => `${t.xaxis || 'x'}${t.yaxis || 'y'}`))];
        return { axes, front: gd.data.filter((t) => t.name === 'front on training').map((t) => t.x.length),
          knee: gd.data.filter((t) => t.name === 'knee (suggested)').map((t) => t.x.length),
          titles: ['xaxis', 'yaxis', 'xaxis2', 'yaxis2', 'xaxis3', 'yaxis3'].map((a) => gd.layout[a]?.title?.text) };
      });
      check(pairs.axes.length === 3 && pairs.front.every((n) => n === result.pareto.length) && pairs.front.length === 3 &&
        pairs.knee.every((n) => n === 1) && /control_energy/.test(pairs.titles[4]) && /torque_variation \[N m\]/.test(pairs.titles[5]),
      'three objectives: a plot per pair with the whole front and the knee', JSON.stringify(pairs));
      await page.$eval('#plot-pareto', (e) => e.scrollIntoView({ block: 'start' }));
      await page.evaluate(() => window.scrollBy(0, -60));
      await shot(page, '05q-pareto-three-objectives', false);
      // And all three together in a 3-D scatter: every evaluation faint or a violator, the front, the knee.
      const p3 = await page.evaluate(() => {
        const gd = document.getElementById('plot-pareto-3d');
        if (!gd || !gd.data) return null;
        const by = (n) => gd.data.find((t) => t.name === n);
        return { types: [...new Set(gd.data.map((t) => t.type))], front: by('front on training')?.z.length, valid: by('front on validation')?.z.length,
          all: by('every evaluation (training)')?.z.length, bad: by('violates a constraint')?.z.length, knee: by('knee (suggested)')?.z.length,
          z: gd.layout.scene?.zaxis?.title?.text, canvas: !!gd.querySelector('canvas') };
      });
      check(p3 && p3.types.join() === 'scatter3d' && p3.front === result.pareto.length && p3.valid === result.pareto.length &&
        p3.all + p3.bad === result.evaluations && p3.knee === 1 && /torque_variation \[N m\]/.test(p3.z) && p3.canvas,
      'three objectives: a 3-D scatter of every evaluation, the front on training and validation, and the knee', JSON.stringify(p3));
      await page.$eval('#plot-pareto-3d', (e) => e.scrollIntoView({ block: 'start' }));
      await page.evaluate(() => window.scrollBy(0, -60));
      await shot(page, '05q-pareto-3d', false);
    }
  }

  // 5r. Rare-event campaigns (issue 28), on the tiny specs the fixtures were made with: a subset
  // simulation's reliability panel per controller (the sentence, the estimate against plain Monte
  // Carlo, a bar per level, the scatter coloured by level) and a Sobol' design's indices.
  if (!kinds || kinds.includes('montecarlo')) {
    const example = (name) => JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'mc', name), 'utf8'));
    const submitCampaign = async (name, spec) => {
      const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
        body: JSON.stringify({ kind: 'montecarlo', name, spec }) });
      const job = await res.json();
      if (!check(res.status === 201 && job.id, `${name}: the campaign is accepted`, JSON.stringify(job))) return null;
      await page.goto(`${server.url}/#/jobs`);
      const st = await waitJobInList(page, job.id, 300000);
      if (!check(st === 'succeeded', `${name}: the campaign succeeded`, st)) return null;
      await page.goto(`${server.url}/#/job/${job.id}`);
      await waitReady(page, '.job-view', DEADLINE_MS);
      return { job, summary: await (await fetch(`${server.url}/api/v1/jobs/${job.id}/result`)).json(),
        csv: await (await fetch(`${server.url}/api/v1/jobs/${job.id}/samples.csv`)).text() };
    };
    for (const [method, make] of [['subset', subsetFixtureSpec], ['importance', importanceFixtureSpec]]) {
      const sub = await submitCampaign(`e2e ${method}`, make(example('paper-subset.json')));
      if (!sub) continue;
      const ctrls = Object.keys(sub.summary.reliability || {});
      check(ctrls.length === 2, `the ${method} campaign has an estimate per controller`, JSON.stringify(ctrls));
      {
        const ls = sub.summary.reliability[ctrls[0]].limit_state;
        await checkHeadline(page, '.campaign-view', [new RegExp(`^Failure ‘${ls.metric} > ${num(ls.threshold)} rad’ has probability ${ctrls[0]} `), /95% interval/], `the ${method} campaign`);
      }
      const panels = await page.$$eval('.reliability-panel', (els) => els.map((e) => e.dataset.controller));
      check(JSON.stringify(panels) === JSON.stringify(ctrls), 'a reliability panel per controller', JSON.stringify(panels));
      const rows = csvObjects(sub.csv);
      for (const c of ctrls) {
        const rel = sub.summary.reliability[c];
        const text = await page.textContent(`.reliability-panel[data-controller="${c}"] [data-role=reliability-sentence]`);
        const p = rel.failure_probability;
        check(text.includes(`${rel.simulations} simulations`) && (p > 0
          ? text.includes(`≈ ${sci(p)}`) && text.includes(interval(shownInterval(rel), sci)) && text.includes(`needs ≈ ${sci(rel.monte_carlo_equivalent_simulations)} simulations`)
          : /no failure reached/.test(text)),
        `${c}: the sentence gives the estimate, its interval, the simulations and plain Monte Carlo's`, text);
        const cmp = await plotData(page, `plot-reliability-${c}`);
        check(cmp && cmp.traces.length === (p > 0 ? 2 : 1) && cmp.traces.at(-1).y === 2,
          `${c}: the estimate beside plain Monte Carlo's exact interval`, JSON.stringify(cmp));
        const steps = (method === 'subset' ? rel.levels : rel.stages).length;
        const lv = await plotData(page, `plot-levels-${c}`);
        check(lv && lv.labels.includes(`limit state ${num(rel.limit_state.threshold)} rad`), `${c}: the limit state's threshold is labelled with its unit`, JSON.stringify(lv && lv.labels));
        check(lv && lv.traces[0].x === steps, `${c}: a bar per ${method === 'subset' ? 'level' : 'stage'} (${steps})`, JSON.stringify(lv));
        const mine = rows.filter((r) => r.controller === c);
        const levels = new Set(mine.map((r) => r.level)).size;
        if (!mine.length) {
          // The service and the mock keep every row of an estimator campaign (the mock serves the CLI's,
          // make-reliability-fixtures.sh); a result without rows (an older server's) must say so.
          log(`NOTE: the server's samples.csv has no row of ${c} (${rel.simulations} simulations): no scatter to check`);
          check(await page.$(`.reliability-panel[data-controller="${c}"] [data-role=no-level-rows]`) !== null,
            `${c}: the panel says samples.csv has none of its rows`);
          continue;
        }
        const sc = await plotData(page, `plot-level-scatter-${c}`);
        check(sc && sc.traces.length === levels + 1 && sc.traces.slice(0, -1).reduce((n, t) => n + t.x, 0) === mine.length,
          `${c}: the scatter shows every one of its ${mine.length} samples, one series per level (${levels})`, JSON.stringify(sc));
        check(/standard deviation ratio|design point/.test(await page.textContent(`.reliability-panel[data-controller="${c}"] [data-role=scatter-rule]`)),
          `${c}: the scatter says how its two dispersions were chosen`);
      }
      await page.$eval('.reliability-panel', (e) => e.scrollIntoView({ block: 'start' }));
      await page.evaluate(() => window.scrollBy(0, -40));
      await shot(page, `05r-reliability-${method}`, false);
      if (await page.$(`#plot-level-scatter-${ctrls[0]}`)) {
        await page.$eval(`#plot-level-scatter-${ctrls[0]}`, (e) => e.scrollIntoView({ block: 'center' }));
        await shot(page, `05r-reliability-${method}-scatter`, false);
      }
    }
    const sob = await submitCampaign('e2e sobol', sobolFixtureSpec(example('paper-sobol.json')));
    if (sob) {
      const ctrls = Object.keys(sob.summary.sobol || {});
      await checkHeadline(page, '.campaign-view', [/meets ‘error ≤ [\d.]+ rad after [\d.]+ s, no divergence’ in [\d.]+% of \d+ runs \(≥ [\d.]+% at 95%\)/], 'the Sobol\' campaign');
      check(ctrls.length === 2, 'the Sobol campaign has indices per controller', JSON.stringify(ctrls));
      for (const c of ctrls) {
        const m = sob.summary.sobol[c].max_error_after_settle;
        const paths = Object.keys(m).filter((q) => q.startsWith('/'));
        const bars = await page.evaluate((id) => {
          const gd = document.getElementById(id);
          return gd && gd.data ? gd.data.map((t) => ({ name: t.name, y: t.y, x: t.x, err: t.error_x.array.length })) : null;
        }, `plot-sobol-${c}`);
        const sorted = paths.slice().sort((a, b) => m[b].total - m[a].total);
        check(bars && bars.length === 2 && bars.every((b) => b.y.length === paths.length && b.err === paths.length) &&
          JSON.stringify(bars[1].y) === JSON.stringify(sorted),
        `${c}: first and total bars with intervals for the ${paths.length} dispersions, sorted by total`, JSON.stringify(bars));
        const sum = await page.textContent(`[data-role=sobol-sum][data-controller="${c}"]`);
        check(sum.includes(`Σ first-order = ${num(m.sum_first, 3)}`) && sum.includes(`1 − Σ = ${num(1 - m.sum_first, 3)}`),
          `${c}: the sum of first-order indices and the interactions`, sum);
      }
      await page.$eval('.sobol-panel', (e) => e.scrollIntoView({ block: 'start' }));
      await page.evaluate(() => window.scrollBy(0, -90));
      await shot(page, '05s-sobol', false);
    }
  }

  // 5a. A fair comparison's view (real server only: the mock has no compare job).
  if (!useMock && kinds && kinds.includes('compare')) {
    const spec = JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'compare', 'paper-controllers.json'), 'utf8'));
    Object.assign(spec, { max_evaluations: 4, train_samples: 4, validation_samples: 12 });
    spec.contenders = spec.contenders.filter((c) => c.controller === 'aftc' || c.controller === 'pd');
    const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'compare', name: 'e2e compare', spec }) });
    const cmp = await res.json();
    check(res.status === 201 && cmp.id, 'compare job submitted', JSON.stringify(cmp));
    await page.goto(`${server.url}/#/jobs`);
    const st = await waitJobInList(page, cmp.id, 300000);
    check(st === 'succeeded', 'compare job succeeded', st);
    await page.click(`tr[data-job="${cmp.id}"] [data-role=open]`);
    await waitReady(page, '.job-view');
    const verdicts = await page.$$eval('.compare-view [data-role=verdicts] li', (els) => els.map((e) => e.textContent));
    check(verdicts.length === 1 && /aftc|pd/.test(verdicts[0]), 'compare view shows the verdict of the pair', JSON.stringify(verdicts));
    await checkHeadline(page, '.compare-view', [/^Ranking by success on ‘error ≤ [\d.]+ rad after [\d.]+ s, no divergence’ over 12 validation samples, tuned gains/,
      /1\. (aftc|pd) [\d.]+% \(≥ [\d.]+%\).*2\. (aftc|pd)/, /(aftc vs pd|pd vs aftc): (not )?significant/], 'the compare view');
    const conv = await plotData(page, 'plot-compare-convergence');
    check(conv && conv.traces.length === 2 && conv.traces.every((t) => t.y > 0), 'a convergence curve per contender', JSON.stringify(conv));
    const ec = await plotData(page, 'plot-compare-ecdf');
    check(ec && ec.labels.some((l) => /^tolerance [\d.]+ rad$/.test(l)), 'the compare ECDF marks and labels the tolerance', JSON.stringify(ec && ec.labels));
    check(ec && ec.traces.length === 4 && ec.traces.every((t) => t.x === 12), 'ECDFs: initial and tuned per contender on the 12 validation samples', JSON.stringify(ec));
    const pairedRows = await page.$$eval('.compare-view table.paired tr', (rows) => rows.length - 1);
    check(pairedRows === 2, 'the paired table has the pair, initial and tuned', String(pairedRows));
    await shot(page, '05a-compare');
    // The gains, initial and tuned, of every contender; "use these gains" opens a campaign of the tuned contenders.
    const cmpResult = await (await fetch(`${server.url}/api/v1/jobs/${cmp.id}/result`)).json();
    const gainCells = await page.$$eval('.compare-view table.gains tbody tr', (rows) => rows.map((r) => [...r.children].map((c) => c.textContent)));
    const tunedNames = spec.contenders.flatMap((c) => c.parameters.map((p) => `${c.controller}/${p.name}`));
    check(JSON.stringify(gainCells.map((r) => `${r[0]}/${r[1]}`)) === JSON.stringify(tunedNames) &&
      gainCells.every((r) => { const c = cmpResult.contenders.find((x) => x.controller === r[0]); return r[2] === num(c.initial.gains[r[1]], 4) && r[3] === num(c.tuned.gains[r[1]], 4); }),
    'the compare view shows every contender\'s initial and tuned gains', JSON.stringify(gainCells));
    await page.click('.compare-view [data-role=use-gains]');
    await page.waitForFunction(() => location.hash === '#/submit');
    await waitSpec(page, /_tuned/);
    await settled(page);
    const both = JSON.parse(await specText(page));
    check(await page.inputValue('[data-role=kind]') === 'montecarlo' && both.samples === 12 &&
      JSON.stringify(both.controllers) === JSON.stringify(cmpResult.contenders.map((c) => c.contender)) &&
      JSON.stringify(both.controllers.map((c) => c.name)) === '["aftc_tuned","pd_tuned"]',
    '"use these gains" of a compare opens Submit with one campaign of the tuned contenders, named', JSON.stringify(both.controllers));
    check(await page.getAttribute('[data-role=validation]', 'data-state') === 'valid', 'the server accepts that campaign spec', await page.textContent('[data-role=validation]'));
    await shot(page, '05a-compare-use-gains', false);

    // A compare tuned for control energy: pd's objective improves while its success falls, and the view warns.
    const energy = compareEnergySpec(JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'compare', 'paper-controllers.json'), 'utf8')));
    const er = await (await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'compare', name: 'e2e compare energy', spec: energy }) })).json();
    await page.goto(`${server.url}/#/job/${er.id}`);
    await waitReady(page, '.job-view', DEADLINE_MS);
    const warned = await page.$$eval('.compare-view [data-role=tuning-warnings] li', (els) => els.map((e) => ({ c: e.dataset.controller, t: e.textContent })));
    check(warned.length === 1 && warned[0].c === 'pd' && /^pd: tuning lowered the validation success rate from [\d.]+% .* to [\d.]+% .* while the objective improved/.test(warned[0].t),
      'the compare view warns where tuning lowered a success rate while the objective improved (pd, not aftc)', JSON.stringify(warned));
    await page.evaluate(() => { document.querySelector('[data-role=tuning-warnings]').scrollIntoView(); window.scrollBy(0, -60); });
    await shot(page, '05a-compare-warning', false);

    // A compare with "objectives": every contender's front on one plot, coloured by contender, the combined front ringed.
    const pc = paretoCompareFixtureSpec(JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'compare', 'paper-controllers.json'), 'utf8')),
      JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'tune', 'aftc_pareto.json'), 'utf8')));
    const pr = await (await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'compare', name: 'e2e compare fronts', spec: pc }) })).json();
    if (check(pr.id, 'a compare with objectives is accepted', JSON.stringify(pr))) {
      await page.goto(`${server.url}/#/jobs`);
      check(await waitJobInList(page, pr.id, 300000) === 'succeeded', 'the compare with objectives succeeded');
      await page.goto(`${server.url}/#/job/${pr.id}`);
      await waitReady(page, '.job-view');
      const res = await (await fetch(`${server.url}/api/v1/jobs/${pr.id}/result`)).json();
      const fronts = await page.evaluate(() => {
        const gd = document.getElementById('plot-compare-pareto');
        if (!gd || !gd.data) return null;
        const by = (n) => gd.data.find((t) => t.name === n);
        return { aftc: by('aftc front (training)')?.x.length, pd: by('pd front (training)')?.x.length,
          colours: ['aftc', 'pd'].map((c) => by(`${c} front (training)`)?.marker?.color),
          validation: ['aftc', 'pd'].map((c) => by(`${c} on validation (95% interval)`)?.error_y?.array?.length),
          combined: by('combined front (training)')?.x.length, x: gd.layout.xaxis?.title?.text };
      });
      check(fronts && fronts.aftc === res.contenders[0].pareto.length && fronts.pd === res.contenders[1].pareto.length &&
        fronts.colours[0] && fronts.colours[0] !== fronts.colours[1] && fronts.combined === res.combined.points.length &&
        fronts.validation[0] === res.contenders[0].pareto.length && /max_error_after_settle \[rad\]/.test(fronts.x),
      'the compare view draws both fronts, one colour each, with validation intervals and the combined front ringed', JSON.stringify(fronts));
      await checkHeadline(page, '.pareto-compare-view', [/^Combined front of 2 contenders on the same training samples: \d+ points, aftc \d+ \(hypervolume/], 'the compare fronts view');
      const perContender = await page.$$eval('.pareto-compare-view table.fronts tbody tr', (rows) => rows.map((r) => r.children[0].textContent));
      check(perContender.join() === 'aftc,pd', 'the compare fronts view has a row per contender', JSON.stringify(perContender));
      const combinedRows = await page.$$eval('.pareto-compare-view table.combined tbody tr', (rows) => rows.map((r) => r.children[0].textContent));
      check(combinedRows.length === res.combined.points.length && combinedRows.every((c) => c === 'aftc' || c === 'pd'),
        'the combined front table names each point\'s contender', JSON.stringify(combinedRows));
      await page.$eval('#plot-compare-pareto', (e) => e.scrollIntoView({ block: 'start' }));
      await page.evaluate(() => window.scrollBy(0, -60));
      await shot(page, '05a-compare-pareto', false);
    }
  }

  // 5b. A worst-case search's view (real server only: the mock has no falsify job),
  // and its worst case replayed as a simulate job.
  if (!useMock && kinds && kinds.includes('falsify')) {
    const spec = JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'falsify', 'aftc-faults.json'), 'utf8'));
    spec.scenario.simulation.duration = 10;
    spec.box = spec.box.filter((b) => !b.path.endsWith('/start'));  // faults at 5 and 8 s stay inside the run
    spec.algorithm = 'GN_DIRECT_L';
    spec.max_evaluations = 10;
    const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'falsify', name: 'e2e worst case', spec }) });
    const falsify = await res.json();
    if (check(res.status === 201, 'a falsify job is accepted', JSON.stringify(falsify))) {
      await page.goto(`${server.url}/#/job/${falsify.id}`);
      await waitReady(page, '.job-view', DEADLINE_MS);
      const d = await plotData(page, 'plot-falsify');
      check(d && d.traces.length === 3 && d.traces[0].finiteY === 10 && d.traces[1].y === 10 && d.traces[2].y === 2,
        'falsify plot: 10 evaluations, the worst so far, random sampling\'s worst', JSON.stringify(d));
      // The requirement at a glance: the tolerance on the plot, each case against it in the table.
      check(d && d.labels.some((l) => /^tolerance [\d.]+ rad$/.test(l)), 'the falsify plot marks the tolerance', JSON.stringify(d?.labels));
      const against = await page.$$eval('.falsify-view section.card table.data tbody tr', (rs) => rs.map((r) => r.cells[2]?.textContent || ''));
      check(against.length === 3 && against.every((t) => /^(met, margin \S+ rad|broken by \S+ rad|broken: diverged)$/.test(t)),
        'the worst-cases table sets each case against the requirement', JSON.stringify(against));
      await checkHeadline(page, '.falsify-view', [/^Worst case of \w+ in 10 evaluations and 10 random draws: max_error_after_settle [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad/,
        /(the search's worst case is the worse one: [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad, [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad above random sampling's [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad|random sampling's worst case is the worse one: [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad, [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad above the search's [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad|equally bad)/],
      'the falsify view');
      const fr = await (await fetch(`${server.url}/api/v1/jobs/${falsify.id}/result`)).json();
      {
        // The headline names the worse of the two with the positive difference, in rad: no sign to decode.
        const headline = await page.textContent('.falsify-view [data-role=headline]');
        const [sv, rv] = [fr.worst.value, fr.random_sampling.worst.value];
        const winner = sv > rv ? 'search' : sv < rv ? 'sampling' : 'tie';
        check(await page.getAttribute('[data-role=falsify-verdict]', 'data-winner') === winner &&
          headline.includes(`${num(Math.abs(sv - rv), 3)} rad above`) === (winner !== 'tie') && headline.includes(`max_error_after_settle ${num(Math.max(sv, rv), 4)} rad`),
        `the falsify headline says which is worse (${winner}) and by how much in rad`, headline);
      }
      const cases = await page.textContent('.falsify-view table');
      check(/search worst/.test(cases) && /random sampling worst/.test(cases) && /nominal/.test(cases) && /\/faults\/0\/effectiveness/.test(cases),
        'worst cases table with the box coordinates');
      check(/random sampling/i.test(await page.textContent('[data-role=falsify-verdict]')), 'the verdict against random sampling is shown');
      await shot(page, '05b-falsify');
      await page.click('[data-role=simulate-worst]');
      await page.waitForFunction((fid) => /^#\/job\/\d+$/.test(location.hash) && location.hash !== `#/job/${fid}`, falsify.id);
      await waitReady(page, '.job-view', DEADLINE_MS);
      const angles = await plotData(page, 'plot-angles');
      check(angles && angles.traces.length > 0 && angles.traces.every((t) => t.x > 50) && angles.faultMarks >= 1,
        'the worst case replayed as a simulate job: time series with its fault times marked', JSON.stringify(angles));
      // Both worst cases replay: each simulate job gives its case's metric bit for bit.
      const replayed = async (role) => {
        await page.goto(`${server.url}/#/job/${falsify.id}`);
        await waitReady(page, '.job-view');
        await page.click(`[data-role=${role}]`);
        await page.waitForFunction((fid) => /^#\/job\/\d+$/.test(location.hash) && location.hash !== `#/job/${fid}`, falsify.id);
        await waitReady(page, '.job-view', DEADLINE_MS);
        const id = (await page.evaluate(() => location.hash)).split('/')[2];
        return (await (await fetch(`${server.url}/api/v1/jobs/${id}/result`)).json()).metrics;
      };
      const searchRun = await replayed('simulate-worst');
      check(searchRun.max_error_after_settle === fr.worst.value, 'the search\'s worst case replays to its value', `${searchRun.max_error_after_settle} vs ${fr.worst.value}`);
      const randomRun = await replayed('simulate-random-worst');
      check(randomRun.max_error_after_settle === fr.random_sampling.worst.value, 'random sampling\'s worst case replays to its value',
        `${randomRun.max_error_after_settle} vs ${fr.random_sampling.worst.value}`);
      await shot(page, '05b-falsify-random-worst-replayed');
    }
  }

  // 5c. Live progress (real server): the history grows on the page while the job runs. Budgets far
  // beyond what the test waits for keep each job running; it is cancelled once the growth was seen.
  if (!useMock) {
    const example = (p) => { const d = JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', ...p.split('/')), 'utf8')); delete d.$schema; return d; };
    // No tolerance stops the tune: COBYLA's default xtol_abs ended it after 43 evaluations, before a second look.
    const tuneLong = { ...example('tune/aftc-paper.json'), max_evaluations: 5000, train_samples: 8, validation_samples: 8, xtol_abs: 0, ftol_rel: 0 };
    const cmpLong = { ...example('compare/paper-controllers.json'), max_evaluations: 5000, train_samples: 4, validation_samples: 8 };
    const falsifyLong = { ...example('falsify/aftc-faults.json'), max_evaluations: 50000 };
    const mcLong = { ...example('mc/paper-robustness.json'), samples: 100000 };
    for (const [kind, spec, unit, what] of [['tune', tuneLong, 'evaluations', 'evaluations'], ['compare', cmpLong, 'evaluations', 'evaluations'],
      ['falsify', falsifyLong, 'evaluations', 'evaluations'], ['montecarlo', mcLong, 'samples', 'runs']]) {
      if (kinds && !kinds.includes(kind)) continue;
      await checkLiveGrowth(page, kind, spec, unit, what);
    }
  }

  // 6. Reproduction: nine simulate jobs, the 3x3 table beside the claims, one run's plots.
  await page.goto(`${server.url}/#/reproduction`);
  await page.click('[data-role=run-reproduction]');
  await page.waitForFunction(() => document.querySelectorAll('table.repro td.cell[data-scenario]').length === 9, null, { timeout: DEADLINE_MS, polling: 500 })
    .catch(async () => {
      for (let i = 0; i < 120 && (await page.$$('table.repro td.cell[data-scenario]')).length < 9; i++) { await page.click('text=Refresh'); await page.waitForTimeout(1000); }
    });
  const cells = await page.$$eval('table.repro td.cell[data-scenario]', (c) => c.length);
  check(cells === 9, 'reproduction table has 9 runs', String(cells));
  await page.waitForSelector('[data-role=run-reproduction][data-state=done]', { timeout: DEADLINE_MS }).catch(() => null);
  check(await page.textContent('[data-role=run-reproduction]') === 'Run the 9 simulations again' && /nine more jobs/.test(await page.textContent('[data-role=run-reproduction-note]')),
    'once the nine ran, the button says a new run adds nine more', await page.textContent('[data-role=run-reproduction]'));
  const verdicts = await page.$$eval('table.repro .verdict', (v) => v.map((x) => x.textContent));
  check(verdicts.length === 9 && verdicts.every((v) => /agrees|disagrees/.test(v)), 'each run is set beside the source\'s claim', verdicts.join(' | '));
  {
    const agree = verdicts.filter((v) => /agrees/.test(v) && !/disagrees/.test(v)).length;
    await checkHeadline(page, '.repro-view', [new RegExp(`^${agree} of 9 runs agree with the source's claims \\(‘error within 0\\.01 rad’`)], 'the reproduction view');
  }
  // Every disagreement says why; NTSMC under fault 1 with the reason docs/reproduction.md measured.
  {
    const why = await page.$$eval('table.repro td.cell', (cs) => cs.map((c) => ({ cell: `${c.dataset.scenario}/${c.dataset.controller}`,
      disagrees: /disagrees/.test(c.querySelector('.verdict')?.textContent || ''), why: c.querySelector('[data-role=disagreement]')?.textContent || '' })));
    check(why.every((c) => c.disagrees === (c.why !== '')), 'a reason is shown under every disagreement, and only there', JSON.stringify(why.filter((c) => c.disagrees || c.why)));
    const ntsmc = why.find((c) => c.cell === 'fault1/ntsmc');
    if (ntsmc?.disagrees) {
      check(/source reports instability.*exact model/.test(ntsmc.why), 'NTSMC\'s fault-1 disagreement shows its reason', ntsmc.why);
      check(/disagree: .*fault1\/ntsmc \(the source reports instability/.test(await page.textContent('.repro-view [data-role=headline]')), 'the headline gives the reason too');
    }
  }
  await shot(page, '06-reproduction');
  await page.click('table.repro td.cell[data-scenario=fault2][data-controller=aftc] [data-role=run-plots]');
  await waitReady(page, '.job-view');
  check(await page.getAttribute('[data-role=back-to-reproduction]', 'href') === '#/reproduction', 'a reproduction run leads back to the table');
  for (const id of ['plot-angles', 'plot-errors', 'plot-errors-log', 'plot-torques', 'plot-base', 'plot-aftc']) {
    const d = await plotData(page, id);
    check(d && d.traces.length > 0 && d.traces.every((t) => t.x > 50), `simulation ${id} holds time series`, JSON.stringify(d));
  }
  check((await plotData(page, 'plot-angles')).faultMarks === 2, 'fault 2 scenario: two fault times marked');
  check(!(await page.$('#plot-base-quat')) && !(await page.$('#plot-base-rpy')), 'a planar robot\'s base attitude is θ0 alone');
  await checkHeadline(page, '.job-view .sim-view', [/^aftc meets ‘error ≤ 0\.01 rad after 5 s, no divergence’ in this run: max error after settling [-\d.e·⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+ rad ≤ 0\.01 rad/], 'a simulate job');
  // The server describes the paper's planar 2-link robot with the run: it is animated beside the plots.
  const fault2Id = (await page.evaluate(() => location.hash)).split('/')[2];
  await checkRobotView(page, 'planar', await jobTrace(fault2Id), '07-fault2-aftc');
  await shot(page, '07-simulation-fault2-aftc');

  // 6. A ramp fault's mark names its end value and its interval (the real server runs it; the mock's simulate
  // result is the fault 2 steps, whose marks name their new values).
  {
    const scenario = JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'examples', 'paper', 'fault1.json'), 'utf8'));
    scenario.simulation.duration = 12;
    scenario.faults = [{ actuator: 1, start: 8, effectiveness: 0.4, kind: 'ramp', duration: 2 }];
    const res = await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'simulate', name: 'e2e ramp fault', spec: scenario }) });
    const job = await res.json();
    if (check(res.status === 201 && job.id, 'a simulate job with a ramp fault is accepted', JSON.stringify(job))) {
      await page.goto(`${server.url}/#/jobs`);
      check(await waitJobInList(page, job.id) === 'succeeded', 'the ramp fault simulation succeeded');
      await page.goto(`${server.url}/#/job/${job.id}`);
      await waitReady(page, '.job-view');
      const d = await plotData(page, 'plot-errors');
      const want = useMock ? /^fault j2 ρ→0\.32$/ : /^fault j2 ρ 1→0\.4 over 8(\.0\d*)?–10(\.0\d*)? s$/;
      check(d && d.labels.some((l) => want.test(l)), useMock ? 'a step fault\'s mark names its new value' : 'a ramp fault\'s mark names its end value and its interval',
        JSON.stringify(d && d.labels));
      await page.$eval('#plot-errors', (e) => e.scrollIntoView({ block: 'center' }));
      await shot(page, '07r-ramp-fault', false);
    }
  }

  // 6a. A spatial robot in 3-D: the page's dual-arm example (URDF), shortened to run in about a second with its
  // faults moved inside the run (the mock answers a job named *spatial* with its own 3-joint arm).
  await loadExample(page, 'urdf-dual-arm', (s) => {
    s.simulation = { duration: 4.0, dt: 0.002 };
    s.evaluation.settle_time = 2;
    s.faults.forEach((f, i) => { f.start = 1.5 + i; });
  });
  const spatial = await validateAndSubmit(page, 'e2e spatial dual arm');
  if (check(spatial.id, 'the dual-arm example (URDF) submitted through the form', spatial.error)) {
    const st = await waitJobInList(page, spatial.id);
    check(st === 'succeeded', 'the dual-arm simulation succeeded', st);
    await page.click(`tr[data-job="${spatial.id}"] [data-role=open]`);
    await waitReady(page, '.job-view');
    await checkRobotView(page, 'spatial', await jobTrace(spatial.id), '07a-spatial');
    await shot(page, '07a-simulation-spatial');
    // A spatial base's attitude: the quaternion's components and roll, pitch, yaw, continuous; no θ0 plot.
    const att = await page.evaluate(() => {
      const q = document.getElementById('plot-base-quat'), e = document.getElementById('plot-base-rpy');
      const steps = (ys) => ys.slice(1).map((v, i) => Math.abs(v - ys[i]));
      const dots = q?.data ? q.data[0].y.slice(1).map((_, i) => q.data.reduce((d, t) => d + t.y[i] * t.y[i + 1], 0)) : [];
      return { quat: q?.data?.map((t) => t.name), rpy: e?.data?.map((t) => t.name), rows: e?.data?.[0]?.y.length ?? 0,
        maxStep: e?.data ? Math.max(...e.data.flatMap((t) => steps(t.y))) : NaN, minDot: Math.min(...dots), theta: !!document.getElementById('plot-base') };
    });
    check(JSON.stringify(att.quat) === '["qw","qx","qy","qz"]' && JSON.stringify(att.rpy) === '["roll","pitch","yaw"]' && !att.theta && att.rows > 50,
      'a spatial robot\'s base attitude: quaternion components and roll, pitch, yaw, no θ0 plot', JSON.stringify(att));
    check(att.maxStep < 0.5 && att.minDot > 0.9, 'the spatial attitude curves have no sign or 2π jumps', JSON.stringify(att));
    await page.evaluate(() => { document.getElementById('plot-base-quat').scrollIntoView(); window.scrollBy(0, -80); });
    await shot(page, '07a-spatial-attitude', false);
  }

  // 6b. Mock only: a result without geometry (a job named *legacy*) has no robot view; without WebGL a message instead.
  if (useMock && spatial.id) {
    const legacy = (await (await fetch(`${server.url}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ kind: 'simulate', name: 'e2e legacy result', spec: {} }) })).json()).id;
    await waitJobInList(page, legacy);
    // No WebGL: the page's canvases refuse it (set in the page, kept across the hash change).
    await page.evaluate(() => {
      const own = HTMLCanvasElement.prototype.getContext;
      window.ftclabRestoreGetContext = () => { HTMLCanvasElement.prototype.getContext = own; };
      HTMLCanvasElement.prototype.getContext = function (type, ...rest) { return /webgl/.test(type) ? null : own.call(this, type, ...rest); };
    });
    await page.goto(`${server.url}/#/job/${legacy}`);
    await waitReady(page, '.job-view');
    check(!(await page.$('[data-role=robot-view]')) && (await plotData(page, 'plot-angles'))?.traces.length === 4,
      'a result without robot geometry: plots and no robot view');
    await page.goto(`${server.url}/#/job/${spatial.id}`);
    await waitReady(page, '.job-view');
    const noGl = await page.$eval('[data-role=robot-view]', (e) => ({ state: e.dataset.state, text: e.querySelector('.robot-message')?.textContent || '' }));
    check(noGl.state === 'no-webgl' && /needs WebGL/.test(noGl.text) && (await plotData(page, 'plot-angles'))?.traces.length === 6,
      'without WebGL the 3-D view says so, and the plots are drawn', JSON.stringify(noGl));
    await page.evaluate(() => window.ftclabRestoreGetContext());
  }

  // 6c. The same table from the files `ftclab reproduce --out DIR` writes, opened from disk.
  if (ftclab && !useMock) {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'ftclab-e2e-repro-'));
    const r = spawnSync(ftclab, ['reproduce', '--out', dir], { encoding: 'utf8' });
    if (check(r.status === 0, 'ftclab reproduce wrote its files', r.stderr)) {
      await page.goto(`${server.url}/#/reproduction`);
      await page.setInputFiles('[data-role=repro-files]', fs.readdirSync(dir).map((f) => path.join(dir, f)));
      await page.waitForFunction(() => document.querySelectorAll('table.repro').length === 2 &&
        document.querySelectorAll('table.repro')[1].querySelectorAll('td.cell[data-scenario]').length === 9);
      const local = await page.$$eval('table.repro', (t) => t[1].querySelectorAll('.verdict').length);
      check(local === 9, 'reproduction files from disk: 3x3 table with verdicts', String(local));
      await page.click('table.repro >> nth=1 >> td.cell[data-scenario=fault1][data-controller=ntsmc] [data-role=run-plots]');
      await page.waitForSelector('.sim-view[data-state=ready]');
      const d = await plotData(page, 'plot-errors');
      check(d && d.traces.length === 2 && d.traces[0].x > 1000, 'a reproduction run from disk opens its plots', JSON.stringify(d));
    }
    fs.rmSync(dir, { recursive: true, force: true });
  }

  // 7. Jobs list actions: cancel, retry, delete on a long campaign.
  await loadExample(page, 'mc-paper-robustness', (s) => { s.samples = 200000; });
  const long = await validateAndSubmit(page, 'e2e long campaign');
  check(long.id, 'long campaign submitted', long.error);
  await page.waitForSelector(`tr[data-job="${long.id}"] [data-role=cancel]`);
  // Running, with some progress: the bar, the rate and the ETA are live.
  const live = await page.waitForFunction((id) => {
    const tr = document.querySelector(`tr[data-job="${id}"]`);
    return tr && tr.dataset.status === 'running' && /· [1-9]\d*\//.test(tr.querySelector('.progress').textContent) && / (runs|samples)\/s$/.test(tr.children[5].textContent) && tr.children[6].textContent !== '–';
  }, long.id, { timeout: DEADLINE_MS, polling: 250 }).then(() => true, () => false);
  check(live, 'a running job shows progress, rate and ETA', await page.textContent(`tr[data-job="${long.id}"]`));
  await shot(page, '01-jobs-running', false);
  // The list refreshes every second while a job runs; the button under the
  // pointer must survive a refresh (else a click is lost on a slow machine).
  const cancelButton = await page.$(`tr[data-job="${long.id}"] [data-role=cancel]`);
  const updated = await page.textContent('[data-role=list-info]');
  await page.waitForFunction((before) => document.querySelector('[data-role=list-info]').textContent !== before, updated, { timeout: DEADLINE_MS });
  check(await cancelButton.evaluate((b) => b.isConnected), 'a refresh of the jobs list keeps the running job\'s buttons');
  await page.click(`tr[data-job="${long.id}"] [data-role=cancel]`);
  await page.waitForSelector(`tr[data-job="${long.id}"][data-status=cancelled]`, { timeout: DEADLINE_MS });
  check(true, 'cancel button cancels a running job');
  const retry = await page.$(`tr[data-job="${long.id}"] [data-role=retry]`);
  if (retry) {
    await retry.click();
    await page.waitForSelector(`tr[data-job="${long.id}"][data-status=queued], tr[data-job="${long.id}"][data-status=running]`, { timeout: DEADLINE_MS })
      .then(() => check(true, 'retry button queues the job again'))
      .catch(async () => check(false, 'retry button queues the job again', await page.textContent('#errors')));
    await page.click(`tr[data-job="${long.id}"] [data-role=cancel]`);
    await page.waitForSelector(`tr[data-job="${long.id}"][data-status=cancelled]`, { timeout: DEADLINE_MS });
  } else log('NOTE: no retry button on a cancelled job');
  await page.click(`tr[data-job="${long.id}"] [data-role=delete]`);
  await page.waitForSelector(`tr[data-job="${long.id}"]`, { state: 'detached', timeout: DEADLINE_MS });
  check(true, 'delete button removes the job');
  await shot(page, '08-jobs', false);

  // 8. The one-click starts stay reachable from the Jobs view; each creates its jobs and opens its live view.
  for (const [start, view] of [['tune', '.job-view'], ['campaign', '.job-view'], ['reproduce', null]]) {
    await page.goto(`${server.url}/#/jobs`);
    await page.waitForSelector('table.jobs tbody tr[data-job]');
    if (!(await page.$('[data-role=get-started][open]'))) await page.click('[data-role=get-started] > summary');
    const before = (await (await fetch(`${server.url}/api/v1/jobs?limit=1`)).json()).total;
    await page.click(`[data-role=start-${start}]`);
    if (view) {
      await page.waitForFunction(() => /^#\/job\/\d+$/.test(location.hash));
      await waitReady(page, view, DEADLINE_MS);
      check(true, `the ${start} start opens its job's view`);
    } else {
      await page.waitForFunction(() => location.hash === '#/reproduction');
      await page.waitForFunction(() => document.querySelectorAll('table.repro td.cell[data-scenario]').length === 9, null, { timeout: DEADLINE_MS, polling: 500 });
      check(true, 'the reproduce start opens the reproduction view with its nine runs');
    }
    const after = (await (await fetch(`${server.url}/api/v1/jobs?limit=1`)).json()).total;
    check(after - before === (start === 'reproduce' ? 9 : 1), `the ${start} start created its jobs`, `${before} -> ${after}`);
  }
  const tuned = await page.evaluate(async () => (await (await fetch('/api/v1/jobs?kind=tune&limit=1')).json()).jobs[0]);
  check(tuned && tuned.name === 'first run: tune AFTC' && tuned.progress.total === 20, 'the tune start runs on a small budget', JSON.stringify(tuned?.progress));
  // The demo succeeds: the tuned gains improve on validation, significantly, with every constraint holding with 95% confidence.
  if (!useMock && tuned) {
    const st = await waitJobInList(page, tuned.id, DEADLINE_MS);
    const r = st === 'succeeded' ? await (await fetch(`${server.url}/api/v1/jobs/${tuned.id}/result`)).json() : null;
    const cons = r?.best?.validation?.constraints || [];
    check(r && r.improvement?.improved_on_validation === true && r.improvement.significant === true && r.improvement.validation > 0,
      'the tune start improves AFTC on its validation samples', JSON.stringify(r?.improvement ?? st));
    check(cons.length > 0 && cons.every((c) => c.holds_with_confidence === true), 'the tune start keeps its torque constraint with 95% confidence on validation',
      JSON.stringify(cons.map((c) => ({ value: c.value, upper_95: c.upper_95, holds: c.holds_with_confidence }))));
    await page.goto(`${server.url}/#/job/${tuned.id}`);
    await waitReady(page, '.job-view');
    const headline = (await page.textContent('.job-view [data-role=headline]')) || '';
    check(/^Tuning aftc improves .* every constraint holds with 95% confidence/.test(headline), 'the tune start\'s view says the improvement holds', headline);
    const best = await page.$$eval('.tuning-view section.card table.data tbody tr', (rs) => rs.map((r) => r.lastElementChild.textContent));
    check(/ \(bound [\d.]+\) ✔ holds$/.test(best[1] || ''), 'the initial-versus-best table shows the best gains\' torque constraint on validation, held', JSON.stringify(best));
    await shot(page, '08-first-run-tune');
  }

  // 9. API errors are shown, not swallowed.
  await page.goto(`${server.url}/#/job/999999`);
  await page.waitForSelector('.error');
  check(/404/.test(await page.textContent('.error')), 'a missing job shows the API\'s 404');
  await page.goto(`${server.url}/#/job/${sub.id}/sample/0/?controller=nope`);
  await page.waitForSelector('.sample-view[data-state]');
  check(/HTTP 4\d\d/.test(await page.textContent('.sample-view')), 'a bad replay shows the API\'s error', await page.textContent('.sample-view'));

  // The Pareto view's plots (plot-pareto, plot-hypervolume) have their own hovers.
  const formats = plotlyFormats.filter((f) => !/^plot-(pareto|hypervolume)/.test(f));
  check(formats.length === 0, 'every plot hover is in the page\'s number rule with its unit (no plotly number format)', [...new Set(formats)].slice(0, 8).join(' | '));
  check(pageErrors.length === 0, 'no uncaught error in the page', pageErrors.join('\n'));
} catch (e) {
  checks.failed++;
  log(`FAIL ${e.stack || e}`);
  if (context) {
    const p = context.pages()[0];
    if (p) await p.screenshot({ path: path.join(outDir, 'failure.png'), fullPage: true }).catch(() => {});
  }
} finally {
  if (context) await context.close().catch(() => {});
  if (server) await server.stop().catch(() => {});
  if (userData) fs.rmSync(userData, { recursive: true, force: true });
}
log(`${useMock ? 'mock' : 'ftclab serve'} e2e: screenshots in ${outDir}`);
console.log(`${checks.passed} passed, ${checks.failed} failed`);
process.exit(checks.failed ? 1 : 0);
