import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { locate, pathAt, valueAt, schemasAt, propertyOptions, valueOptions, describe, hoverText } from '../../src/js/schema-assist.js';

// The server's own scenario schema (`ftclab schema scenario`).
const scenario = JSON.parse(fs.readFileSync(new URL('../fixtures/scenario.schema.json', import.meta.url), 'utf8'));
const names = (opts) => opts.map((o) => o.name);
// Text with a `|` where the cursor is.
const at = (t) => ({ text: t.replace('|', ''), pos: t.indexOf('|') });
const loc = (t) => { const { text, pos } = at(t); return locate(text, pos); };

// A campaign-like schema: the scenario under $defs, dispersions keyed on `distribution`.
const campaign = {
  $schema: 'https://json-schema.org/draft/2020-12/schema',
  type: 'object', additionalProperties: false,
  properties: {
    scenario: { $ref: '#/$defs/scenario', description: 'The nominal scenario.' },
    samples: { type: 'integer', minimum: 1, default: 100, description: 'How many samples.' },
    parallel: { type: 'boolean', description: 'Run in parallel.' },
    dispersions: {
      type: 'array',
      items: {
        type: 'object', additionalProperties: false,
        properties: { path: { type: 'string', description: 'A JSON Pointer.' }, distribution: { enum: ['uniform', 'normal'], default: 'uniform' } },
        allOf: [
          { if: { properties: { distribution: { const: 'uniform' } }, required: ['distribution'] },
            then: { properties: { low: { type: 'number', description: 'Lower bound.' }, high: { type: 'number' } } } },
          { if: { properties: { distribution: { const: 'normal' } }, required: ['distribution'] },
            then: { properties: { mean: { type: 'number' }, stddev: { type: 'number', description: 'Standard deviation.' } } } },
        ],
      },
    },
    output: { anyOf: [{ type: 'null' }, { $ref: '#/$defs/output' }], description: 'Where results go.' },
  },
  $defs: {
    scenario: scenario,
    output: { type: 'object', properties: { dir: { type: 'string' }, format: { const: 'csv' } } },
  },
};

test('locate: a new key in the top-level object, between keys and in a typed key', () => {
  let l = loc('{\n  "controller": {"type": "aftc"},\n  |\n  "faults": []\n}');
  assert.equal(l.kind, 'key');
  assert.deepEqual(l.path, []);
  assert.equal(l.from, l.to);
  assert.deepEqual(Object.keys(l.doc), ['controller', 'faults']);
  l = loc('{"controller": {"type": "aftc"}, "fa|"}');
  assert.equal(l.kind, 'key');
  assert.equal(l.key, 'fa');
  assert.equal(l.to - l.from, 4);
  assert.equal(l.colonAfter, false);
  l = loc('{"simu|lation": {}}');
  assert.equal(l.key, 'simulation');
  assert.equal(l.colonAfter, true);
  // Incomplete text: an unterminated key, no closing braces.
  l = loc('{"controller": {"type": "ntsmc", "ga|');
  assert.equal(l.kind, 'key');
  assert.deepEqual(l.path, ['controller']);
  assert.deepEqual(l.doc, { controller: { type: 'ntsmc' } });
});

test('locate: values in objects and arrays, nested paths', () => {
  let l = loc('{"controller": {"type": |}}');
  assert.equal(l.kind, 'value');
  assert.deepEqual(l.path, ['controller', 'type']);
  l = loc('{"controller": {"type": "nt|"}}');
  assert.deepEqual(l.path, ['controller', 'type']);
  assert.equal(l.to - l.from, 4);
  l = loc('{"faults": [{"kind": "step"}, {"kind": |');
  assert.deepEqual(l.path, ['faults', '1', 'kind']);
  l = loc('{"faults": [{}, {|}]}');
  assert.equal(l.kind, 'key');
  assert.deepEqual(l.path, ['faults', '1']);
  l = loc('{"a": [1, 2, |]}');
  assert.deepEqual(l.path, ['a', '2']);
  l = loc('{"a": tr|}');
  assert.equal(l.kind, 'value');
  assert.deepEqual(l.path, ['a']);
  assert.equal(loc('{"a"| : 1}').kind, null);
  assert.equal(loc('|').kind, 'value');
});

test('locate: keys of the object are seen after the cursor too, escapes decoded', () => {
  const l = loc('{| "a\\"b": 1, "c": {"d": 2}}');
  assert.deepEqual(l.doc, { 'a"b': 1, c: { d: 2 } });
  assert.equal(valueAt(l.doc, ['c', 'd']), 2);
  assert.equal(valueAt(l.doc, ['x', 'y']), undefined);
});

test('pathAt: the key or value under the cursor', () => {
  const { text, pos } = at('{"simulation": {"d|t": -1}}');
  assert.deepEqual(pathAt(text, pos).path, ['simulation', 'dt']);
  const v = at('{"simulation": {"dt": -|1}}');
  assert.deepEqual(pathAt(v.text, v.pos).path, ['simulation', 'dt']);
  const a = at('{"faults": [{"kind": "ra|mp"}]}');
  assert.deepEqual(pathAt(a.text, a.pos).path, ['faults', '0', 'kind']);
  const none = at('{"a": 1, |  "b": 2}');
  assert.equal(pathAt(none.text, none.pos), null);
});

test('scenario: top-level properties, the present ones left out', () => {
  const all = names(propertyOptions(scenario, [], {}));
  for (const k of ['faults', 'controller', 'simulation', 'robot', 'actuators']) assert.ok(all.includes(k), k);
  const some = names(propertyOptions(scenario, [], { controller: { type: 'aftc' }, faults: [] }));
  assert.ok(!some.includes('faults') && !some.includes('controller') && some.includes('simulation'));
  // The key being edited stays offered.
  assert.ok(names(propertyOptions(scenario, [], { faults: [] }, { except: 'faults' })).includes('faults'));
  const faults = propertyOptions(scenario, [], {}).find((o) => o.name === 'faults');
  assert.match(faults.description, /Actuator fault events/);
  assert.equal(faults.type, 'array');
});

test('scenario: the controller\'s gains follow its type (if/then on the sibling const)', () => {
  const ntsmc = names(propertyOptions(scenario, ['controller', 'gains'], { controller: { type: 'ntsmc', gains: {} } }));
  assert.ok(ntsmc.includes('sigma1') && ntsmc.includes('phi') && !ntsmc.includes('k1'), ntsmc.join());
  const aftc = names(propertyOptions(scenario, ['controller', 'gains'], { controller: { type: 'aftc', gains: { k1: 1 } } }));
  assert.ok(aftc.includes('lambda') && !aftc.includes('k1') && !aftc.includes('sigma1'), aftc.join());
  const k2 = propertyOptions(scenario, ['controller', 'gains'], { controller: { type: 'aftc' } }).find((o) => o.name === 'k2');
  assert.equal(k2.default, 0.2);
  assert.equal(k2.description, 'linear gain of chi');
  // No type: the default's (aftc) branch, `if: {not: {required: [type]}}`.
  assert.ok(names(propertyOptions(scenario, ['controller', 'gains'], { controller: {} })).includes('k1'));
});

test('scenario: values from enums, through array items', () => {
  const types = valueOptions(scenario, ['controller', 'type'], { controller: {} });
  assert.deepEqual(types.map((v) => v.value), ['aftc', 'ntsmc', 'ctc', 'pd']);
  assert.ok(types.find((v) => v.value === 'aftc').isDefault);
  const kinds = valueOptions(scenario, ['faults', '0', 'kind'], { faults: [{}] }).map((v) => v.value);
  assert.deepEqual(kinds, ['step', 'ramp', 'intermittent']);
  assert.ok(names(propertyOptions(scenario, ['faults', '0'], { faults: [{ kind: 'ramp' }] })).includes('duration'));
  // torque_limit: anyOf null | number | array.
  assert.deepEqual(valueOptions(scenario, ['actuators', 'torque_limit'], {}).map((v) => v.value), [null]);
  assert.deepEqual(valueOptions(scenario, ['simulation', 'dt'], {}), []);
});

test('scenario: descriptions for hover text', () => {
  const dt = describe(scenario, ['simulation', 'dt'], {});
  assert.equal(dt.description, 'RK4 step. Unit: s.');
  assert.equal(dt.type, 'number');
  assert.equal(dt.default, 0.001);
  assert.match(hoverText(dt), /RK4 step\. Unit: s\.\ntype: number; default: 0\.001/);
  assert.match(hoverText(describe(scenario, ['controller', 'type'], {})), /one of "aftc", "ntsmc", "ctc", "pd"/);
  const phi = describe(scenario, ['controller', 'gains', 'phi'], { controller: { type: 'ntsmc' } });
  assert.match(phi.description, /weight 1\/phi/);
  assert.equal(describe(scenario, ['nope'], {}), null);
  // A description that states the default is not repeated.
  assert.doesNotMatch(hoverText(describe(scenario, ['faults'], {})), /default:/);
  assert.equal(hoverText(null), '');
});

test('$ref to $defs, anyOf branches, if/then keyed on `distribution`', () => {
  assert.deepEqual(names(propertyOptions(campaign, [], { samples: 3 })), ['scenario', 'parallel', 'dispersions', 'output']);
  // Into the scenario through $ref.
  assert.ok(names(propertyOptions(campaign, ['scenario'], { scenario: {} })).includes('faults'));
  assert.match(describe(campaign, ['scenario', 'simulation', 'dt'], {}).description, /RK4/);
  assert.equal(describe(campaign, ['scenario'], {}).description, 'The nominal scenario.');
  const ntsmc = names(propertyOptions(campaign, ['scenario', 'controller', 'gains'], { scenario: { controller: { type: 'ntsmc' } } }));
  assert.ok(ntsmc.includes('sigma2'));
  // Dispersions.
  const doc = { dispersions: [{ distribution: 'normal', path: '/x' }, { distribution: 'uniform' }, {}] };
  assert.deepEqual(names(propertyOptions(campaign, ['dispersions', '0'], doc)), ['mean', 'stddev']);
  assert.deepEqual(names(propertyOptions(campaign, ['dispersions', '1'], doc)), ['path', 'low', 'high']);
  assert.deepEqual(names(propertyOptions(campaign, ['dispersions', '2'], doc)), ['path', 'distribution']);
  assert.equal(describe(campaign, ['dispersions', '0', 'stddev'], doc).description, 'Standard deviation.');
  assert.deepEqual(valueOptions(campaign, ['dispersions', '2', 'distribution'], doc).map((v) => v.value), ['uniform', 'normal']);
  assert.deepEqual(valueOptions(campaign, ['parallel'], {}).map((v) => v.value), [true, false]);
  // anyOf: the object branch (through $ref) gives the properties; const gives a value.
  assert.deepEqual(names(propertyOptions(campaign, ['output'], { output: {} })), ['dir', 'format']);
  assert.deepEqual(valueOptions(campaign, ['output', 'format'], { output: {} }).map((v) => v.value), ['csv']);
  assert.equal(schemasAt(campaign, ['nope', 'deeper'], {}).length, 0);
});

test('the editor\'s flow: text in, options out', () => {
  const { text, pos } = at('{\n  "controller": {"type": "ntsmc", "gains": {"a": 2, |}},\n  "faults": []\n}');
  const l = locate(text, pos);
  const opts = names(propertyOptions(scenario, l.path, l.doc, { except: l.key }));
  assert.ok(opts.includes('sigma1') && !opts.includes('a'), opts.join());
  const v = at('{"controller": {"type": "|"}}');
  const lv = locate(v.text, v.pos);
  assert.equal(valueOptions(scenario, lv.path, lv.doc).length, 4);
  assert.equal(propertyOptions(null, [], {}).length, 0);
});
