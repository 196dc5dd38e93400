import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { locate, pathAt, valueAt, schemasAt, propertyOptions, valueOptions, describe, hoverText } from '../../src/js/schema-assist.js';

// The server's own schemas (`ftclab schema KIND`).
const fixture = (kind) => JSON.parse(fs.readFileSync(new URL(`../fixtures/${kind}.schema.json`, import.meta.url), 'utf8'));
const scenario = fixture('scenario');
const served = { campaign: fixture('campaign'), tune: fixture('tune'), falsify: fixture('falsify'), compare: fixture('compare') };
const values = (opts) => opts.map((o) => o.value);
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
  // torque_limit: anyOf null | number | array | "urdf".
  assert.deepEqual(valueOptions(scenario, ['actuators', 'torque_limit'], {}).map((v) => v.value).sort(), [null, 'urdf'].sort());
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

test('a "__proto__" key is a key: the partial document keeps its prototype', () => {
  const l = loc('{"__proto__": {"polluted": 1}, "constructor": 2, "a": |}');
  assert.equal(Object.getPrototypeOf(l.doc), Object.prototype);
  assert.deepEqual(Object.keys(l.doc), ['__proto__', 'constructor']);
  assert.equal(l.doc.polluted, undefined);
  assert.equal(valueAt(l.doc, ['__proto__', 'polluted']), 1);
  assert.equal(Object.getPrototypeOf(loc('{"x": {"__proto__": []}, |}').doc.x), Object.prototype);
  // Inherited names are not the document's.
  assert.equal(valueAt({}, ['__proto__']), undefined);
  assert.equal(valueAt({}, ['constructor']), undefined);
  assert.equal(valueAt([], ['length']), undefined);
  assert.equal(schemasAt(scenario, ['constructor'], {}).length, 0);
  assert.ok(names(propertyOptions(scenario, [], { __proto__: null, toString: 1 })).includes('faults'));
  const p = JSON.parse('{"__proto__": {"x": 1}}');
  assert.equal(propertyOptions(scenario, ['__proto__'], p).length, 0);
});

test('served campaign: a dispersion is offered only the keys its distribution\'s propertyNames allow', () => {
  const { campaign } = served;
  const disp = (d, rest = {}) => names(propertyOptions(campaign, ['dispersions', '0'], { dispersions: [{ distribution: d, ...rest }] }));
  assert.deepEqual(disp('uniform'), ['high', 'low', 'path']);
  assert.deepEqual(disp('loguniform'), ['high', 'low', 'path']);
  assert.deepEqual(disp('normal'), ['high', 'low', 'mean', 'path', 'std']);
  assert.deepEqual(disp('choice'), ['path', 'values']);
  assert.deepEqual(disp('constant', { path: '/x' }), ['value']);
  // Through the editor's flow, with the key being typed.
  const { text, pos } = at('{"dispersions": [{"distribution": "uniform", "|"}]}');
  const l = locate(text, pos);
  assert.deepEqual(names(propertyOptions(campaign, l.path, l.doc, { except: l.key })), ['high', 'low', 'path']);
  // No distribution yet: nothing decided, everything offered.
  const open = names(propertyOptions(campaign, ['dispersions', '0'], { dispersions: [{}] }));
  assert.ok(open.includes('distribution') && open.includes('values') && open.includes('mean'), open.join());
  // The path's `not: {pattern}` and minLength: no values, a description, nothing thrown.
  const doc = { dispersions: [{ path: '/controller/type', distribution: 'uniform' }] };
  assert.deepEqual(valueOptions(campaign, ['dispersions', '0', 'path'], doc), []);
  assert.match(describe(campaign, ['dispersions', '0', 'path'], doc).description, /JSON Pointer/);
  assert.deepEqual(values(valueOptions(campaign, ['dispersions', '0', 'distribution'], { dispersions: [{}] })), ['uniform', 'normal', 'loguniform', 'choice', 'constant']);
});

test('served schemas: CLI-only keys are not offered, but hover describes them', () => {
  const { campaign, falsify, tune, compare } = served;
  const top = names(propertyOptions(campaign, [], {}));
  assert.ok(top.includes('scenario') && top.includes('dispersions') && !top.includes('scenario_file'), top.join());
  assert.ok(!names(propertyOptions(falsify, [], {})).includes('scenario_file'));
  for (const s of [tune, compare]) {
    const block = names(propertyOptions(s, ['campaign'], { campaign: {} }));
    assert.ok(block.includes('scenario') && !block.includes('scenario_file'), block.join());
  }
  assert.match(describe(campaign, ['scenario_file'], {}).description, /CLI only/);
  // The root's `not: {required: [scenario, scenario_file]}` throws nowhere.
  assert.ok(names(propertyOptions(campaign, [], { scenario_file: 'a.json' })).includes('samples'));
  assert.ok(names(propertyOptions(campaign, ['scenario'], { scenario: {}, scenario_file: 'a.json' })).includes('faults'));
});

test('served tune: a constraint with max is not offered min (oneOf of required), and the other way round', () => {
  const { tune, compare } = served;
  for (const s of [tune, compare]) {
    const opts = (c, o) => names(propertyOptions(s, ['constraints', '0'], { constraints: [c] }, o));
    assert.ok(!opts({ metric: 'iae', max: 1 }).includes('min') && opts({ max: 1 }).includes('aggregate'), opts({ max: 1 }).join());
    assert.ok(!opts({ min: 0 }).includes('max'));
    const none = opts({ metric: 'iae' });
    assert.ok(none.includes('max') && none.includes('min'), none.join());
    // Rewriting the key `max` itself: min is a choice again.
    const edit = opts({ max: 1 }, { except: 'max' });
    assert.ok(edit.includes('max') && edit.includes('min'), edit.join());
  }
});

test('oneOf and not with required keys, propertyNames, not on values (a made-up schema)', () => {
  const s = {
    type: 'object',
    properties: { a: {}, b: {}, c: {}, d: {}, mode: { enum: ['x', 'y', 'z'], not: { const: 'y' } } },
    oneOf: [{ required: ['a'] }, { required: ['b'], description: 'b' }, { required: ['c'], properties: { c: { type: 'number' } } }],
    not: { required: ['c', 'd'] },
    propertyNames: { pattern: '^[a-c]|mode' },
  };
  // propertyNames leaves out d (not matched); a present: b is left out, c is not of the form {required:[k]}.
  assert.deepEqual(names(propertyOptions(s, [], { a: 1 })), ['c', 'mode']);
  assert.deepEqual(names(propertyOptions(s, [], {})), ['a', 'b', 'c', 'mode']);
  assert.deepEqual(names(propertyOptions({ ...s, propertyNames: undefined }, [], { c: 1 })), ['mode']);
  assert.deepEqual(names(propertyOptions({ ...s, propertyNames: false }, [], {})), []);
  assert.deepEqual(values(valueOptions(s, ['mode'], {})), ['x', 'z']);
  // `if` decided by a pattern, a length and a bound (a `not` of them is decided too).
  const t = {
    type: 'object', properties: { path: { type: 'string' }, n: { type: 'number' } },
    allOf: [
      { if: { properties: { path: { not: { pattern: '^/controller/' } } }, required: ['path'] }, then: { properties: { plain: {} } }, else: { properties: { ctl: {} } } },
      { if: { properties: { n: { exclusiveMinimum: 0, maximum: 10 } }, required: ['n'] }, then: { properties: { small: {} } } },
    ],
  };
  assert.ok(names(propertyOptions(t, [], { path: '/plant/x' })).includes('plain'));
  assert.ok(names(propertyOptions(t, [], { path: '/controller/type' })).includes('ctl'));
  assert.ok(names(propertyOptions(t, [], { n: 5 })).includes('small'));
  assert.ok(!names(propertyOptions(t, [], { n: 0 })).includes('small'));
  assert.ok(!names(propertyOptions(t, [], { n: 11 })).includes('small'));
  // A pattern this engine cannot compile is taken as passed.
  assert.ok(names(propertyOptions({ properties: { a: {} }, patternProperties: { '(': {} }, propertyNames: { pattern: '(' } }, [], {})).includes('a'));
});

test('served schemas: each algorithm field offers its own list (global, local), log scale needs low > 0', () => {
  const { tune, falsify, compare } = served;
  const global = values(valueOptions(falsify, ['algorithm'], {}));
  assert.ok(global.includes('GN_DIRECT_L') && !global.includes('LN_BOBYQA'), global.join());
  assert.ok(valueOptions(falsify, ['algorithm'], {}).find((o) => o.value === 'GN_DIRECT_L').isDefault);
  for (const [s, at] of [[tune, []], [compare, ['contenders', '0']]]) {
    const local = values(valueOptions(s, ['local_algorithm'], {}));
    assert.ok(local.includes('LN_BOBYQA') && !local.includes('GN_DIRECT_L') && local.includes(null), local.join());
    const any = values(valueOptions(s, ['algorithm'], {}));
    assert.ok(any.includes('LN_BOBYQA') && any.includes('GN_DIRECT_L'));
    const robust = values(valueOptions(s, ['robust', 'falsify', 'algorithm'], { robust: { falsify: {} } }));
    assert.ok(robust.includes('GN_DIRECT_L') && !robust.includes('LN_BOBYQA'), robust.join());
    const robustLocal = values(valueOptions(s, ['robust', 'falsify', 'local_algorithm'], { robust: { falsify: {} } }));
    assert.ok(robustLocal.includes('LN_BOBYQA') && !robustLocal.includes('GN_DIRECT_L'));
    // A log-scale parameter (a compare's under its contender) or box entry: its if/then (low > 0) applies,
    // nothing thrown, keys and values as before.
    const tuned = { controller: 'ntsmc', parameters: [{ name: 'phi', scale: 'log', low: 0 }] };
    const doc = { ...(at.length ? { contenders: [tuned] } : tuned), robust: { falsify: { box: [{ path: '/x', scale: 'log' }] } } };
    const par = [...at, 'parameters', '0'];
    assert.deepEqual(names(propertyOptions(s, par, doc)), ['high', 'initial']);
    assert.deepEqual(values(valueOptions(s, [...par, 'scale'], doc)), ['linear', 'log']);
    assert.ok(values(valueOptions(s, [...par, 'name'], doc)).includes('sigma1'));
    assert.match(describe(s, [...par, 'low'], doc).description, /lower end/);
    assert.deepEqual(names(propertyOptions(s, ['robust', 'falsify', 'box', '0'], doc)), ['high', 'low']);
    assert.match(describe(s, ['robust', 'falsify', 'box', '0', 'path'], doc).description, /JSON Pointer/);
  }
  const fbox = names(propertyOptions(falsify, ['box', '0'], { box: [{ scale: 'log' }] }));
  assert.deepEqual(fbox, ['high', 'low', 'path']);
});

test('served campaign: a contender object is offered its keys, its type\'s gains and the registered types', () => {
  const { campaign } = served;
  const doc = { controllers: ['aftc', { name: 'ctc_stiff', type: 'ctc', gains: {} }, { name: 'a' }] };
  assert.deepEqual(names(propertyOptions(campaign, ['controllers', '2'], doc)).sort(), ['gains', 'type']);
  assert.deepEqual(names(propertyOptions(campaign, ['controllers', '1', 'gains'], doc)).sort(), ['kp', 'kv']);
  doc.controllers[1].type = 'aftc';
  assert.ok(names(propertyOptions(campaign, ['controllers', '1', 'gains'], doc)).includes('epsilon'));
  assert.deepEqual(values(valueOptions(campaign, ['controllers', '2', 'type'], doc)), ['aftc', 'ntsmc', 'ctc', 'pd']);
  // A plain name is still offered the registered names.
  assert.ok(values(valueOptions(campaign, ['controllers', '0'], doc)).includes('ntsmc'));
  // Through the editor's flow, the gain being typed.
  const { text, pos } = at('{"controllers": [{"name": "p", "type": "pd", "gains": {"|"}}]}');
  const l = locate(text, pos);
  assert.deepEqual(names(propertyOptions(campaign, l.path, l.doc, { except: l.key })).sort(), ['kd', 'kp']);
});
