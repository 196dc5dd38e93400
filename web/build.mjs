// Builds the static page: copies src/ and plotly (from node_modules, no CDN)
// into the output folder, and gathers the submit form's examples from the
// repository's examples/ into examples/index.json.
//   node build.mjs [--out DIR] [--examples DIR]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const arg = (name, def) => {
  const i = process.argv.indexOf(name);
  return i > 0 && process.argv[i + 1] ? path.resolve(process.argv[i + 1]) : def;
};
const out = arg('--out', path.join(here, 'dist'));
const examplesDir = arg('--examples', path.join(here, '..', 'examples'));

const plotly = path.join(here, 'node_modules', 'plotly.js-dist-min', 'plotly.min.js');
if (!fs.existsSync(plotly)) {
  console.error(`build.mjs: ${plotly} is missing: run \`npm ci\` in ${here} first`);
  process.exit(1);
}

// Written next to the final folder, then swapped in: a failed build leaves the old page.
const tmp = `${out}.tmp-${process.pid}`;
fs.rmSync(tmp, { recursive: true, force: true });
fs.cpSync(path.join(here, 'src'), tmp, { recursive: true });
fs.mkdirSync(path.join(tmp, 'vendor'), { recursive: true });
fs.copyFileSync(plotly, path.join(tmp, 'vendor', 'plotly.min.js'));
fs.copyFileSync(path.join(here, 'node_modules', 'plotly.js-dist-min', 'LICENSE'), path.join(tmp, 'vendor', 'plotly.LICENSE'));

// A spec that names a file (scenario_file, campaign_file) gets it inlined:
// the server refuses paths over HTTP.
function inline(doc, dir) {
  if (Array.isArray(doc)) return doc.map((d) => inline(d, dir));
  if (!doc || typeof doc !== 'object') return doc;
  const outDoc = {};
  for (const [k, v] of Object.entries(doc)) {
    const m = /^(.*)_file$/.exec(k);
    if (m && typeof v === 'string') {
      const file = path.resolve(dir, v);
      outDoc[m[1]] = inline(JSON.parse(fs.readFileSync(file, 'utf8')), path.dirname(file));
    } else outDoc[k] = inline(v, dir);
  }
  return outDoc;
}

const wanted = [
  { id: 'paper-healthy', title: 'Paper scenario: healthy', kind: 'simulate', files: ['paper/healthy.json'] },
  { id: 'paper-fault1', title: 'Paper scenario: fault 1', kind: 'simulate', files: ['paper/fault1.json'] },
  { id: 'paper-fault2', title: 'Paper scenario: fault 2', kind: 'simulate', files: ['paper/fault2.json'] },
  { id: 'mc-paper-robustness', title: 'Campaign: paper robustness', kind: 'montecarlo', files: ['mc/paper-robustness.json'] },
  // The optimizer's own example when it exists; else the page's copy of issue 4's spec.
  { id: 'tune-aftc', title: 'Tuning: AFTC gains', kind: 'tune', files: ['tune/aftc-paper.json', path.join(here, 'examples', 'aftc-tune.json')] },
  { id: 'compare-paper', title: 'Comparison: the four laws tuned on equal budgets', kind: 'compare', files: ['compare/paper-controllers.json'] },
  { id: 'falsify-aftc', title: 'Worst case: AFTC under faults and disturbances', kind: 'falsify', files: ['falsify/aftc-faults.json'] },
  { id: 'tune-aftc-robust', title: 'Tuning: AFTC with adversarial rounds', kind: 'tune', files: ['tune/aftc-robust.json'] },
];
const examples = [];
for (const w of wanted) {
  const file = w.files.map((f) => path.resolve(examplesDir, f)).find((f) => fs.existsSync(f));
  if (!file) {
    console.warn(`build.mjs: no example for ${w.id} (looked for ${w.files.join(', ')})`);
    continue;
  }
  const spec = inline(JSON.parse(fs.readFileSync(file, 'utf8')), path.dirname(file));
  examples.push({ id: w.id, title: w.title, kind: w.kind, source: path.relative(path.join(here, '..'), file), spec });
}
fs.mkdirSync(path.join(tmp, 'examples'), { recursive: true });
fs.writeFileSync(path.join(tmp, 'examples', 'index.json'), JSON.stringify(examples, null, 2) + '\n');

fs.rmSync(out, { recursive: true, force: true });
fs.renameSync(tmp, out);
console.log(`build.mjs: page in ${out} (${examples.length} examples)`);
