// The page's one number rule and its unit lookups: metrics and estimates by
// name from the registry document, scenario fields by JSON Pointer from the
// schema's x-unit (fixtures from the real CLI).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { registry, scenarioSchema } from './service-units.mjs';
import { num, sci, metricUnit, gainUnit, fieldUnit, columnUnit, withUnitLabel, quantity, setUnits } from '../../src/js/format.js';

test('one number rule: significant digits, plain from 10⁻³ to 10⁵, engineering notation outside', () => {
  assert.equal(num(0.00563), '0.00563');
  assert.equal(num(6.8e-4), '680·10⁻⁶');
  assert.equal(num(6.804e-4, 2), '680·10⁻⁶');
  assert.equal(num(1.23e-7), '123·10⁻⁹');
  assert.equal(num(9.996e-4), '0.001');  // rounded first, then placed
  assert.equal(num(12.3456), '12.3');
  assert.equal(num(12345), '12345');     // a whole number in range stays whole
  assert.equal(num(123456), '123·10³');
  assert.equal(num(2.6e7), '26·10⁶');
  assert.equal(num(999.96e3), '1·10⁶');  // the mantissa stays below 1000
  assert.equal(num(-2.3e-5), '-23·10⁻⁶');
  assert.equal(num(3.659e15), '3.66·10¹⁵');
  assert.equal(num(0), '0');
  assert.equal(num(Infinity), '∞');
  assert.equal(num(NaN), '–');
  // Every exponent is a multiple of three.
  for (let k = -15; k <= 15; k++) {
    const m = /·10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)$/.exec(num(4.2 * 10 ** k));
    if (!m) continue;
    const e = Number(m[1].replace(/[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]/g, (c) => '-0123456789'['⁻⁰¹²³⁴⁵⁶⁷⁸⁹'.indexOf(c)]));
    assert.equal(Math.abs(e % 3), 0, `4.2e${k}`);
  }
  // Probabilities and counts follow the same rule, with two digits.
  assert.equal(sci(6.36e-7), '640·10⁻⁹');
  assert.equal(sci(0.25), '0.25');
});

test('metric and estimate units come from the registry document', () => {
  assert.ok(Array.isArray(registry.metrics) && registry.metrics.length >= 17);
  assert.equal(metricUnit('max_error_after_settle'), 'rad');
  assert.equal(metricUnit('max_torque'), 'N m');
  assert.equal(metricUnit('control_energy'), 'N² m² s');
  assert.equal(metricUnit('itae'), 'rad s²');
  assert.equal(metricUnit('diverged_at'), 's');
  assert.equal(metricUnit('k_hat_final'), 'N m');   // an AFTC estimate
  assert.equal(metricUnit('b_hat_final'), '');      // a pure number
  assert.equal(metricUnit('no_such_metric'), '');
  for (const m of registry.metrics) assert.equal(typeof m.unit, 'string', `${m.name} states its unit`);
  assert.equal(withUnitLabel('max_torque', metricUnit('max_torque')), 'max_torque [N m]');
  assert.equal(withUnitLabel('success', metricUnit('success')), 'success');
  assert.equal(quantity(0.0123, 'rad'), '0.0123 rad');
  assert.equal(quantity(null, 'rad'), '–');
});

test('a JSON Pointer column takes the unit of its scenario field', () => {
  assert.equal(fieldUnit('/faults/0/start'), 's');
  assert.equal(fieldUnit('/faults/12/effectiveness'), '');
  assert.equal(fieldUnit('/plant/link_mass_scale/1'), '');
  assert.equal(fieldUnit('/disturbance/amplitude/0'), 'N m');
  assert.equal(fieldUnit('/robot/links/1/inertia'), 'kg m²');
  assert.equal(fieldUnit('/robot/base/mass'), 'kg');
  assert.equal(fieldUnit('/initial/joint_rates/0'), 'rad/s');
  assert.equal(fieldUnit('/actuators/torque_limit/1'), 'N m');
  assert.equal(fieldUnit('/evaluation/tolerance'), 'rad');
  assert.equal(fieldUnit('/no/such/field'), '');
  // A gain's unit when every controller type with that gain agrees: AFTC's lambda; kp is 1/s² in CTC and N m/rad in PD.
  assert.equal(fieldUnit('/controller/gains/lambda'), '1/s');
  assert.equal(fieldUnit('/controller/gains/kp'), '');
  assert.equal(columnUnit('/faults/1/start'), 's');
  assert.equal(gainUnit('ctc', 'kp'), '1/s²');
  assert.equal(gainUnit('pd', 'kp'), 'N m/rad');
  assert.equal(gainUnit('ntsmc', 'alpha'), '');  // rad^(a−1): the law fixes none
  assert.equal(columnUnit('max_error_after_settle'), 'rad');
  // The lookup reads the schema it is given, not a copy in the page.
  assert.equal(fieldUnit('/faults/0/start', { properties: { faults: { items: { properties: { start: { 'x-unit': 'min' } } } } } }), 'min');
  assert.ok(scenarioSchema.properties.simulation.properties.dt['x-unit'] === 's');
});

test('without the service the page shows no unit rather than a guess', () => {
  setUnits(null, null);
  assert.equal(metricUnit('max_torque'), '');
  assert.equal(fieldUnit('/faults/0/start'), '');
  setUnits(registry, scenarioSchema);
  assert.equal(metricUnit('max_torque'), 'N m');
});
