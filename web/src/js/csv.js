// CSV text (RFC 4180: quoted fields, doubled quotes) to {header, rows}; and back.

// Every record of CSV text as an array of fields (the header is the first).
export function csvRecords(text) {
  const rows = [];
  let row = [], field = '', quoted = false, i = 0;
  const n = text.length;
  while (i < n) {
    const c = text[i];
    if (quoted) {
      if (c === '"') {
        if (text[i + 1] === '"') { field += '"'; i += 2; continue; }
        quoted = false; i++; continue;
      }
      field += c; i++; continue;
    }
    if (c === '"') { quoted = true; i++; continue; }
    if (c === ',') { row.push(field); field = ''; i++; continue; }
    if (c === '\r') { i++; continue; }
    if (c === '\n') { row.push(field); rows.push(row); row = []; field = ''; i++; continue; }
    field += c; i++;
  }
  if (field !== '' || row.length) { row.push(field); rows.push(row); }
  return rows;
}

export function parseCsv(text) {
  const rows = csvRecords(text);
  const header = rows.shift() || [];
  return { header, rows };
}

// Rows as objects keyed by the header.
export function csvObjects(text) {
  const { header, rows } = parseCsv(text);
  return rows.map((r) => Object.fromEntries(header.map((h, k) => [h, r[k] ?? ''])));
}

// A CSV cell to a number: '' and non-numbers are NaN, true/false are 1/0.
export function cellNumber(s) {
  if (s === 'true') return 1;
  if (s === 'false') return 0;
  if (s === '' || s === undefined || s === null) return NaN;
  const v = Number(s);
  return Number.isFinite(v) ? v : NaN;
}

function quote(v) {
  const s = v === null || v === undefined || (typeof v === 'number' && !Number.isFinite(v)) ? '' : String(v);
  return /[",\r\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
}

export function toCsv(header, rows) {
  return [header, ...rows].map((r) => r.map(quote).join(',')).join('\n') + '\n';
}
