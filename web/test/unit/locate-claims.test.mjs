import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { locatePointer, specPointer, placeDiagnostics } from '../../src/js/jsonlocate.js';
import { claim, claimHolds, SCENARIOS, CONTROLLERS } from '../../src/js/claims.js';
import { num, pct, duration, interval } from '../../src/js/format.js';
import './service-units.mjs';

const fixture = (n) => fs.readFileSync(new URL(`../fixtures/${n}`, import.meta.url), 'utf8');

test('the editor\'s marks: by path or by offsets, clamped; an entry with neither skipped', () => {
  const text = '{"a": 1, "b": {"c": 2}}';
  const at = placeDiagnostics(text, [{ path: '/b/c', message: 'bad' }])[0];
  assert.equal(text.slice(at.from, at.to), '2');
  assert.deepEqual({ severity: at.severity, message: at.message, source: at.source }, { severity: 'error', message: 'bad', source: 'server' });
  // A missing field: the start of its nearest existing one.
  const near = placeDiagnostics(text, [{ path: '/b/zz', message: 'm' }])[0];
  assert.equal(near.from, text.indexOf('{"c"'));
  assert.equal(near.to, near.from + 1);
  // No path: the offsets, clamped to the text; to defaults to from and is never before it.
  assert.deepEqual(placeDiagnostics(text, [{ from: -5, to: 1e9, message: 'm' }]).map((d) => [d.from, d.to]), [[0, text.length]]);
  assert.deepEqual(placeDiagnostics(text, [{ from: 3, message: 'm' }, { from: 9, to: 2, message: 'm' }]).map((d) => [d.from, d.to]), [[3, 3], [9, 9]]);
  // Neither a usable path nor a numeric from (Decoration.range would throw on undefined): skipped.
  const none = placeDiagnostics(text, [{ message: 'no place' }, { from: NaN, message: 'm' }, { from: '3', message: 'm' },
    { path: null, message: 'm' }, null, { path: '/x', message: 'm' }]);
  assert.deepEqual(none.map((d) => [d.from, d.to]), [[0, 1]]);  // only /x, at its nearest field (the root)
  assert.deepEqual(placeDiagnostics('{"a": [1,', [{ path: '/a', message: 'm' }]), []);  // text the scan cannot read
  assert.deepEqual(placeDiagnostics(text, undefined), []);
});

test('locate a JSON Pointer in pretty JSON text', () => {
  const text = JSON.stringify({ a: 1, dispersions: [{ path: '/x', low: 0.2, high: 1.3 }], 'b/c': { '~k': true } }, null, 2);
  const loc = locatePointer(text, '/dispersions/0/high');
  assert.equal(text.slice(loc.start, loc.end), '1.3');
  assert.equal(loc.line, text.split('\n').findIndex((l) => l.includes('"high"')) + 1);
  assert.ok(loc.exact);
  assert.equal(text.slice(...Object.values(locatePointer(text, '/b~1c/~0k')).slice(0, 2)), 'true');
  const near = locatePointer(text, '/dispersions/0/nope');
  assert.ok(!near.exact && text.slice(near.start, near.end).startsWith('{'));
  assert.equal(locatePointer('{"a": ', '/a'), null);
  assert.equal(locatePointer(text, '').line, 1);
});

test('server paths name the request body: /spec/... maps to the editor', () => {
  assert.equal(specPointer('/spec/dispersions/0/low'), '/dispersions/0/low');
  assert.equal(specPointer('/spec'), '');
  assert.equal(specPointer('/kind'), '/kind');
  assert.equal(specPointer(undefined), '');
});

test('claims and verdicts agree with ftclab reproduce', () => {
  const runs = JSON.parse(fixture('reproduction.json'));
  assert.equal(runs.length, 9);
  for (const s of SCENARIOS) for (const c of CONTROLLERS) {
    const r = runs.find((x) => x.scenario === s && x.controller === c);
    assert.equal(claim(s, c), r.source_claim, `${s}/${c}`);
    assert.equal(claimHolds(runs, s, c), r.claim_holds, `${s}/${c}`);
  }
  assert.equal(claimHolds([], 'fault2', 'ntsmc'), null);
});

test('number formats', () => {
  assert.equal(num(0.000123, 3), '123·10⁻⁶');
  assert.equal(num(12.3456), '12.3');
  assert.equal(num(null), '–');
  assert.equal(num(true), 'yes');
  assert.equal(pct(0.5), '50.0%');
  assert.equal(interval([0.1, 0.2]), '[10.0%, 20.0%]');
  assert.equal(duration(75), '1 min 15 s');
  assert.equal(duration(undefined), '–');
});
