// The report file in Debian's chromium (playwright-core): `ftclab report` of a
// real campaign and a real tuning run (small ones, made here by the CLI), each
// opened from file:// in a browser that is offline, with every request
// recorded. A request for anything but the file itself (or the blob: and
// data: URLs the page makes) fails the test, and so does a request the
// report's Content-Security-Policy refused (it would have left the file).
// Checked: the verdict sentence with the requirement's numbers, plots drawn,
// the spec, a replay the file holds and one it does not, downloads as blobs,
// and a string holding </script> that stays text.
//   node test/report-e2e.mjs --ftclab build/cli/ftclab --web build/web/dist --examples examples --out build/web/report-e2e
// Screenshots of each report in --out. Exit 0 passed, 1 failed.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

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
const tuneDir = path.join(outDir, 'tuning');
run(['tune', path.join(examples, 'tune', 'aftc-paper.json'), '--max-evaluations', '8', '--train-samples', '8',
  '--validation-samples', '16', '--quiet', '--out', tuneDir]);

const reports = [
  { name: 'campaign', dir: mcDir, plot: '#plot-ecdf', headline: /meets ‘error ≤ [0-9.]+ rad after [0-9.]+ s, no divergence’ in [0-9.]+% of \d+ runs/ },
  { name: 'tuning', dir: tuneDir, plot: '#plot-objective', headline: /aftc: .*max_error_after_settle .*→.* on \d+ validation samples/ },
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
    check(await page.locator('.job-view .js-plotly-plot').count() >= 2, `${r.name}: the view's plots are drawn`);
    check(/"campaign"|"controllers"/.test(await page.textContent('[data-role=report-spec]')), `${r.name}: the spec is in the report`);
    const hrefs = await page.$$eval('.job-view a.download', (as) => as.map((a) => a.href));
    check(hrefs.length > 0 && hrefs.every((h) => h.startsWith('blob:')), `${r.name}: downloads are blobs of the embedded documents`, hrefs.join(' '));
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
