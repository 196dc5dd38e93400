// The rows of a CSV document that grows while its job runs (a campaign's
// samples.csv, a search's history.csv), each record parsed once. The routes
// answer the whole document on every read (docs/api.md: no offset, Range is
// ignored), so a read scans the new text record by record (indexOf, no
// per-character work) and parses only the records it has not seen. A record
// is known by its first two fields (sample and controller; evaluation and the
// first gain; contender and evaluation), which the service never repeats in
// one document. New records may appear anywhere, not only at the end: a
// campaign's rows are in sample order and its samples finish out of order.
import { csvRecords } from './csv.js';

// [start, end) of each non-empty record of `text` (end at its '\n'). Quotes
// come in pairs within a record: after an odd count, a newline is inside a
// field. `nextQuote` only moves forward, so the scan is linear.
export function recordSpans(text) {
  const spans = [];
  const n = text.length;
  let nextQuote = text.indexOf('"');
  const quotesBefore = (to) => {
    let count = 0;
    while (nextQuote >= 0 && nextQuote < to) { count++; nextQuote = text.indexOf('"', nextQuote + 1); }
    return count;
  };
  for (let i = 0; i < n;) {
    let end = text.indexOf('\n', i);
    if (end < 0) end = n;
    let quotes = quotesBefore(end);
    while (quotes % 2 === 1 && end < n) {
      const next = text.indexOf('\n', end + 1);
      end = next < 0 ? n : next;
      quotes += quotesBefore(end);
    }
    const last = end > i && text[end - 1] === '\r' ? end - 1 : end;
    if (last > i) spans.push([i, last]);
    i = end + 1;
  }
  return spans;
}

// A record's key as written (its first two fields), or null when the text
// there holds a quote: then the key comes from its parsed fields, apart from
// every raw key (which holds no quote).
function rawKey(text, s, e) {
  const c1 = text.indexOf(',', s);
  const c2 = c1 < 0 || c1 >= e ? -1 : text.indexOf(',', c1 + 1);
  const key = text.slice(s, c2 < 0 || c2 > e ? e : c2);
  return key.includes('"') ? null : key;
}
// Built from the parsed fields: a new string, which holds no reference to the read's text.
const fieldsKey = (fields, quoted) => (quoted ? `"${JSON.stringify(fields.slice(0, 2))}` : `${fields[0]},${fields[1] ?? ''}`);

export class GrowingCsv {
  // toRow(header, fields): the row kept for a record (by default an object of its cells).
  constructor(toRow = (header, fields) => Object.fromEntries(header.map((name, k) => [name, fields[k] ?? '']))) {
    this.toRow = toRow;
    this.header = [];
    this.known = new Map();  // key -> {key, row}
    this.rows = [];
    this.parsed = 0;         // records the last update parsed (the header not counted)
  }

  // The rows of the document `text`, in its order.
  update(text) {
    const spans = recordSpans(text || '');
    const header = spans.length ? csvRecords(text.slice(...spans[0]))[0] : [];
    // Another header is another document: nothing known carries over.
    if (header.join(',') !== this.header.join(',')) { this.header = header; this.known = new Map(); }
    const known = new Map(), rows = [];
    this.parsed = 0;
    for (let k = 1; k < spans.length; k++) {
      const [s, e] = spans[k];
      const raw = rawKey(text, s, e);
      let entry = raw === null ? undefined : this.known.get(raw);
      if (!entry) {
        const fields = csvRecords(text.slice(s, e))[0];
        const key = fieldsKey(fields, raw === null);
        entry = this.known.get(key);
        if (!entry) { entry = { key, row: this.toRow(this.header, fields) }; this.parsed++; }
      }
      known.set(entry.key, entry);  // rows no longer in the document (a retried job's) are dropped
      rows.push(entry.row);
    }
    this.known = known;
    this.rows = rows;
    return rows;
  }
}
