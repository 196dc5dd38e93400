// The report file in Debian's chromium (playwright-core): `ftclab report` of a
// real campaign and a real tuning run (small ones, made here by the CLI), each
// opened from file:// in a browser that is offline, with every request
// recorded. A request for anything but the file itself (or the blob: and
// data: URLs the page makes) fails the test, and so does a request the
// report's Content-Security-Policy refused (it would have left the file).
// Also a falsify run, a comparison and one simulation. Checked: the verdict
// sentence with the requirement's numbers, plots drawn, the spec, a replay
// the file holds and one it does not, the falsify worst cases' runs held in
// the file, downloads as blobs, and a string holding </script> that stays
// text. The tuning run is the page's one-click tune start, which must
// improve with its constraint holding.
//   node test/report-e2e.mjs --ftclab build/cli/ftclab --web build/web/dist --examples examples --out build/web/report-e2e
// Screenshots of each report in --out. Exit 0 passed, 1 failed.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { tuneStart } from '../src/js/first-run-specs.js';

const DEADLINE_MS = 180000;  // bounds a failure only: every wait is for a state
const arg = (n, d) => { const i = process.argv.indexOf(n); return i > 0 && process.argv[i + 1] ? process.argv[i + 1] : d; };
const ftclab = arg('--ftclab', '');
const web = path.resolve(arg('--web', 'dist'));
const examples = path.resolve(arg('--examples', path.join('..', 'examples')));
const outDir = path.resolve(arg('--out', path.join(os.tmpdir(), 'ftclab-report-e2e')));
const chromiumPath = arg('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');
const t0 = Date.now();
const log = (...a) => console.log(`[${((Date.now() - t0) / 1000).toFixed(1)}s]`, ...a);
const checks = { passed: 0, failed: 0 };
function check(cond, what, detail = '') {
  if (cond) { checks.passed++; log(`ok   ${what}`); } else { checks.failed++; log(`FAIL ${what}${detail ? ': ' + detail : ''}`); }
  return cond;
}
for (const [need, what] of [[ftclab, '--ftclab BIN'], [path.join(web, 'report.html'), 'the built page (node build.mjs)'], [chromiumPath, 'chromium']]) {
  if (!need || !fs.existsSync(need)) { console.error(`report-e2e: missing ${what}`); process.exit(1); }
}
fs.rmSync(outDir, { recursive: true, force: true });
fs.mkdirSync(outDir, { recursive: true });

function run(args) {
  const r = spawnSync(ftclab, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`ftclab ${args.join(' ')} exited ${r.status}:\n${r.stdout}\n${r.stderr}`);
  return r;
}

// A string that would end the data element if the writer did not escape it.
const HOSTILE = '</script><script>window.__reportBroken = 1</script><!--';

// The result folders, as the CLI writes them.
const mcDir = path.join(outDir, 'campaign');
run(['mc', path.join(examples, 'mc', 'paper-robustness.json'), '--samples', '24', '--seed', '5', '--quiet', '--out', mcDir]);
{
  const f = path.join(mcDir, 'summary.json');
  const summary = JSON.parse(fs.readFileSync(f, 'utf8'));
  summary.note = HOSTILE;  // shown in the raw result JSON
  fs.writeFileSync(f, JSON.stringify(summary, null, 2));
}
// The tuning run is the page's one-click tune start (first-run-specs.js), run by the CLI: it must succeed.
const tuneDir = path.join(outDir, 'tuning');
{
  const example = JSON.parse(fs.readFileSync(path.join(examples, 'tune', 'aftc-paper.json'), 'utf8'));
  delete example.$schema;
  fs.writeFileSync(path.join(outDir, 'tune-start.json'), JSON.stringify(tuneStart(example), null, 2));
}
run(['tune', path.join(outDir, 'tune-start.json'), '--quiet', '--out', tuneDir]);
{
  const r = JSON.parse(fs.readFileSync(path.join(tuneDir, 'result.json'), 'utf8'));
  const cons = r.best.validation?.constraints || [];
  check(r.improvement.improved_on_validation === true && r.improvement.significant === true && r.improvement.validation > 0,
    'the one-click tune start improves AFTC on validation (ftclab tune)', JSON.stringify(r.improvement.verdict));
  check(cons.length > 0 && cons.every((c) => c.holds_with_confidence), 'the one-click tune start keeps its torque constraint with 95% confidence (ftclab tune)',
    JSON.stringify(cons.map((c) => [c.value, c.upper_95])));
}

const falsifyDir = path.join(outDir, 'falsify');
run(['falsify', path.join(examples, 'falsify', 'aftc-faults.json'), '--max-evaluations', '8', '--quiet', '--out', falsifyDir]);
const compareDir = path.join(outDir, 'compare');
run(['compare', path.join(examples, 'compare', 'paper-controllers.json'), '--max-evaluations', '3', '--train-samples', '4',
  '--validation-samples', '8', '--quiet', '--out', compareDir]);

const reports = [
  { name: 'campaign', dir: mcDir, plot: '#plot-ecdf', headline: /meets ‘error ≤ [0-9.]+ rad after [0-9.]+ s, no divergence’ in [0-9.]+% of \d+ runs/ },
  { name: 'tuning', dir: tuneDir, plot: '#plot-objective', headline: /^Tuning aftc improves cvar\(0\.9\) of max_error_after_settle \S+ rad → \S+ rad on 300 validation samples .*every constraint holds with 95% confidence/ },
  { name: 'falsify', dir: falsifyDir, plot: '#plot-falsify', plots: 1, headline: /^Worst case of aftc in \d+ evaluations.*max_error_after_settle \S+ rad.*‘error ≤ [0-9.]+ rad after [0-9.]+ s, no divergence’/ },
  { name: 'compare', dir: compareDir, plot: '#plot-compare-ecdf', headline: /^Ranking by success on ‘error ≤ [0-9.]+ rad after [0-9.]+ s, no divergence’ over 8 validation samples/ },
  { name: 'simulate', dir: path.join(examples, 'paper', 'fault2.json'), plot: '#plot-errors', headline: /^aftc (meets|misses) ‘error ≤ [0-9.]+ rad after [0-9.]+ s, no divergence’ in this run: max error after settling .* rad/ },
];
for (const r of reports) {
  r.file = path.join(outDir, `${r.name}-report.html`);
  const out = run(['report', r.dir, '--out', r.file]);
  log(out.stdout.trim());
}

const context = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(os.tmpdir(), 'ftclab-report-chromium-')), {
  executablePath: chromiumPath, headless: true, viewport: { width: 1280, height: 900 }, offline: true, acceptDownloads: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
context.setDefaultTimeout(DEADLINE_MS);
// Nothing may go to a network: any such request is refused here as well as recorded.
await context.route(/^(https?|wss?|ftp):/, (route) => route.abort());
try {
  for (const r of reports) {
    const fileUrl = pathToFileURL(r.file).href;
    const page = await context.newPage();
    const outside = [], refused = [], errors = [];
    page.on('request', (req) => { const u = req.url(); if (u !== fileUrl && !/^(data|blob):/.test(u)) outside.push(u); });
    page.on('console', (m) => { if (/Content Security Policy|Refused to/i.test(m.text())) refused.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(fileUrl);
    await page.waitForSelector('.job-view[data-state]');
    check(await page.getAttribute('.job-view', 'data-state') === 'ready', `${r.name}: the job view is drawn`);
    const headline = (await page.textContent('.job-view [data-role=headline]')) || '';
    check(r.headline.test(headline), `${r.name}: the verdict sentence states the requirement and the answer`, headline);
    check(await page.locator(`${r.plot} .main-svg`).count() > 0, `${r.name}: plot ${r.plot} is drawn`);
    check(await page.locator('.job-view .js-plotly-plot').count() >= (r.plots ?? 2), `${r.name}: the view's plots are drawn`);
    check(/"campaign"|"controllers"|"scenario"|"simulation"/.test(await page.textContent('[data-role=report-spec]')), `${r.name}: the spec is in the report`);
    const hrefs = await page.$$eval('.job-view a.download', (as) => as.map((a) => a.href));
    // A document the page assembles (a trace as CSV) becomes a blob when clicked: its link is the file's own '#' until then.
    check(hrefs.some((h) => h.startsWith('blob:')) && hrefs.every((h) => h.startsWith('blob:') || h === `${fileUrl}#`),
      `${r.name}: downloads are blobs of the embedded documents`, hrefs.join(' '));
    check(/ftclab report/.test(await page.title()), `${r.name}: the title names the report`, await page.title());

    if (r.name === 'campaign') {
      check(await page.evaluate(() => window.__reportBroken === undefined), 'campaign: a string holding </script> does not end the data element');
      check((await page.textContent('.job-view pre.raw')).includes(HOSTILE), 'campaign: that string is shown as text');
      // The requirement on the ECDF: the tolerance line and its label.
      check((await page.textContent('#plot-ecdf')).includes('tolerance 0.01 rad'), 'campaign: the ECDF marks the tolerance');
      // Units from the embedded registry and scenario schema, as on the page.
      const headers = await page.$$eval('.job-view th', (ths) => ths.map((t) => t.textContent));
      check(headers.some((t) => /\[rad\]/.test(t)) && headers.some((t) => /\[s\]/.test(t)),
        'campaign: table headers carry the units of metrics and fields', headers.slice(0, 30).join(' | '));
      const held = page.locator('button[data-role=replay]:not([disabled])');
      const notHeld = page.locator('button[data-role=replay][disabled]');
      check(await held.count() >= 3, 'campaign: the report holds the first worst samples\' replays', String(await held.count()));
      check(await notHeld.count() > 0 && /ftclab/.test(await notHeld.first().getAttribute('title')), 'campaign: a replay the file does not hold says where to replay it');
      await page.screenshot({ path: path.join(outDir, 'campaign-report.png'), fullPage: true });
      await held.first().click();
      await page.waitForSelector('.sample-view[data-state]');
      check(await page.getAttribute('.sample-view', 'data-state') === 'ready', 'campaign: a held replay opens as the page\'s sample view');
      check(await page.locator('#plot-errors .main-svg').count() > 0, 'campaign: the replay\'s error plot is drawn');
      await page.screenshot({ path: path.join(outDir, 'campaign-replay.png'), fullPage: false });
    } else if (r.name === 'falsify') {
      // The worst cases' runs are in the file (server/report.cpp): their buttons open them, no job is submitted.
      const result = JSON.parse(fs.readFileSync(path.join(falsifyDir, 'result.json'), 'utf8'));
      check(await page.locator('[data-role=simulate-worst]').count() === 0, 'falsify: no button submits a simulate job');
      await page.screenshot({ path: path.join(outDir, 'falsify-report.png'), fullPage: true });
      for (const [name, c] of [['worst', result.worst], ['random_worst', result.random_sampling?.worst]]) {
        if (!c?.found) continue;
        const link = page.locator(`a[data-role=show-${name}]`);
        if (!check(await link.count() === 1, `falsify: the report holds the run of ${name}`)) continue;
        await link.click();
        await page.waitForSelector('.sample-view[data-state]');
        check(await page.getAttribute('.sample-view', 'data-state') === 'ready', `falsify: the run of ${name} opens as the page's simulation view`);
        check(await page.locator('#plot-errors .main-svg').count() > 0, `falsify: the run of ${name} has its error plot`);
        // The run is the case: its metric equals the one the search recorded (the same scenario, the same dynamics).
        const shown = await page.textContent('.sample-view [data-role=headline]');
        const doc = await page.evaluate((k) => JSON.parse(document.getElementById('ftclab-report-data').textContent).traces[`${k}|`], name);
        check(doc && doc.metrics[result.metric] === c.value, `falsify: the run of ${name} reproduces the recorded case`,
          `${doc?.metrics?.[result.metric]} vs ${c.value}`);
        check(/‘error ≤ [0-9.]+ rad after [0-9.]+ s, no divergence’/.test(shown), `falsify: the run of ${name} states the requirement`, shown);
        await page.screenshot({ path: path.join(outDir, `falsify-${name}-run.png`), fullPage: false });
        await page.goBack();
        await page.waitForSelector('.job-view[data-state]');
      }
    } else {
      await page.screenshot({ path: path.join(outDir, `${r.name}-report.png`), fullPage: true });
    }
    check(outside.length === 0, `${r.name}: no request outside the file`, outside.join(' '));
    check(refused.length === 0, `${r.name}: nothing refused by the report's Content-Security-Policy`, refused.join(' | '));
    check(errors.length === 0, `${r.name}: no page error`, errors.join(' | '));
    await page.close();
  }
} finally {
  await context.close();
}
console.log(`report-e2e: ${checks.passed} passed, ${checks.failed} failed (screenshots in ${outDir})`);
process.exit(checks.failed ? 1 : 0);
