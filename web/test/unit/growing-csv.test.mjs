// A growing CSV read again and again (growing-csv.js): each record parsed once,
// rows in the document's order, new rows anywhere, quoted fields, a new document.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { GrowingCsv, recordSpans } from '../../src/js/growing-csv.js';
import { csvObjects } from '../../src/js/csv.js';
import { liveRow, liveSeries } from '../../src/js/live-progress.js';

const fixture = fs.readFileSync(new URL('../fixtures/campaign-samples.csv', import.meta.url), 'utf8');
const [headerLine, ...lines] = fixture.trim().split('\n');
const doc = (ls) => [headerLine, ...ls].join('\n') + '\n';

test('a campaign read as it grows: only the new rows are parsed, wherever they appear', () => {
  const g = new GrowingCsv();
  // Samples finish out of order: the service answers its rows in sample order, so new ones land in the middle.
  const first = lines.filter((_, i) => i % 3 !== 1);
  assert.deepEqual(g.update(doc(first)), csvObjects(doc(first)));
  assert.equal(g.parsed, first.length);
  const rowsBefore = g.rows;
  assert.deepEqual(g.update(doc(lines)), csvObjects(fixture), 'the same rows as parsing the whole document');
  assert.equal(g.parsed, lines.length - first.length, 'only the rows that were not there before');
  assert.ok(g.rows.includes(rowsBefore[0]), 'a row already read is the same object');
  g.update(doc(lines));
  assert.equal(g.parsed, 0, 'an unchanged document parses nothing');
});

test('live series from the kept rows equal those from the text', () => {
  const g = new GrowingCsv(liveRow);
  const rows = g.update(fixture);
  assert.deepEqual(liveSeries('montecarlo', rows), liveSeries('montecarlo', fixture));
  const history = 'evaluation,k1,objective,feasible\n0,0.15,0.02,true\n1,0.3,0.01,false\n';
  const h = new GrowingCsv(liveRow);
  h.update(history);
  const more = h.update(history + '2,0.2,0.015,true\n');
  assert.equal(h.parsed, 1);
  assert.deepEqual(liveSeries('tune', more), liveSeries('tune', history + '2,0.2,0.015,true\n'));
});

test('quoted fields: commas and newlines inside, quoted keys', () => {
  const text = 'contender,evaluation,objective,error\n' +
    '"pd, fast",0,0.5,\n"pd, fast",1,0.25,"line one\nline ""two"", with a comma"\naftc,0,0.1,\r\n';
  assert.deepEqual(recordSpans(text).length, 4);
  const g = new GrowingCsv();
  assert.deepEqual(g.update(text), csvObjects(text));
  assert.equal(g.rows[1].error, 'line one\nline "two", with a comma');
  assert.equal(g.rows[2].objective, '0.1', 'a CRLF line ends before its \\r');
  g.update(text + 'aftc,1,0.05,\n');
  assert.equal(g.parsed, 1, 'the quoted rows are known again by their parsed key');
  assert.equal(g.rows.length, 4);
});

test('another header or fewer rows: the document is read afresh', () => {
  const g = new GrowingCsv();
  g.update('a,b,c\n1,x,2\n2,y,3\n');
  assert.deepEqual(g.update('a,b,c\n2,y,3\n').map((r) => r.a), ['2'], 'a row no longer in the document is gone');
  assert.equal(g.parsed, 0);
  g.update('a,b,d\n2,y,3\n');
  assert.equal(g.parsed, 1, 'a new header parses every row again');
  assert.deepEqual(g.rows, [{ a: '2', b: 'y', d: '3' }]);
  assert.deepEqual(g.update(''), []);
});
