import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { clopperPearson, tailSpread } from '../../src/js/stats.js';
import { sci } from '../../src/js/format.js';
import { csvObjects } from '../../src/js/csv.js';
import { reliabilitySentence } from '../../src/js/reliability-view.js';

const fixture = (n) => fs.readFileSync(new URL(`../fixtures/${n}`, import.meta.url), 'utf8');

test('clopperPearson: the exact binomial interval', () => {
  // k = 0: [0, 1 − 0.025^(1/n)], about 3.69/n.
  const [lo, hi] = clopperPearson(0, 1000);
  assert.equal(lo, 0);
  assert.ok(Math.abs(hi - (1 - Math.pow(0.025, 1 / 1000))) < 1e-12);
  assert.ok(Math.abs(hi * 1000 - 3.68) < 0.01);
  // k = 5 of 100: [0.01643, 0.11284] (the beta quantiles; R's binom.test).
  const [a, b] = clopperPearson(5, 100);
  assert.ok(Math.abs(a - 0.016432) < 1e-5 && Math.abs(b - 0.112835) < 1e-5, `${a} ${b}`);
  assert.deepEqual(clopperPearson(10, 10).map((v) => v > 0.69 && v <= 1), [true, true]);
  // The defining tails: P(X ≥ k | lo) = 0.025 at k = 3 of 50, checked by summing the pmf.
  const [l3] = clopperPearson(3, 50);
  let tail = 0;
  for (let i = 3; i <= 50; i++) {
    let c = 1;
    for (let j = 0; j < i; j++) c = (c * (50 - j)) / (j + 1);
    tail += c * l3 ** i * (1 - l3) ** (50 - i);
  }
  assert.ok(Math.abs(tail - 0.025) < 1e-9, String(tail));
});

test('tailSpread: a dispersion the failure confines comes first', () => {
  const base = Array.from({ length: 200 }, (_, i) => ({ a: (i * 7919) % 200, b: i }));
  const tail = base.filter((r) => r.b > 180);
  const r = tailSpread(base, tail, ['a', 'b', 'none']);
  assert.deepEqual(r.map((d) => d.path), ['b', 'a']);
  assert.ok(r[0].ratio < 0.2 && r[1].ratio > 0.5);
});

test('sci: the number rule with two digits (engineering notation)', () => {
  assert.equal(sci(6.36e-7), '640·10⁻⁹');
  assert.equal(sci(2.6e7), '26·10⁶');
  assert.equal(sci(0.25), '0.25');
  assert.equal(sci(0), '0');
});

test('reliabilitySentence on the real subset campaign (make-reliability-fixtures.sh)', () => {
  const s = JSON.parse(fixture('campaign-subset-summary.json'));
  const rows = csvObjects(fixture('campaign-subset-samples.csv'));
  assert.ok(rows.length > 0 && 'level' in rows[0]);
  for (const [c, rel] of Object.entries(s.reliability)) {
    const text = reliabilitySentence(c, rel);
    assert.ok(text.startsWith(`${c}: `) && text.includes(`${rel.simulations} simulations`), text);
    if (rel.failure_probability > 0) assert.ok(text.includes(sci(rel.failure_probability)) && text.includes('plain Monte Carlo needs'), text);
    assert.equal(rows.filter((r) => r.controller === c).length, rel.simulations);
  }
});
