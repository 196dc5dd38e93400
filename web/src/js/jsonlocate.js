// Where a JSON Pointer's value sits in JSON text: {start, end, line}. Lets the
// submit form put a validation error next to the field it names. A small
// recursive-descent scan that records the offsets of every value.

export function locatePointer(text, pointer) {
  const want = pointer === '' || pointer === '/' ? [] : pointer.replace(/^\//, '').split('/').map((s) => s.replace(/~1/g, '/').replace(/~0/g, '~'));
  let i = 0;
  const ws = () => { while (i < text.length && /\s/.test(text[i])) i++; };
  const fail = () => { throw new Error('bad json'); };
  const str = () => {
    let out = '';
    i++;
    while (i < text.length && text[i] !== '"') {
      if (text[i] === '\\') { out += JSON.parse('"' + text.slice(i, text[i + 1] === 'u' ? i + 6 : i + 2) + '"'); i += text[i + 1] === 'u' ? 6 : 2; }
      else out += text[i++];
    }
    if (text[i] !== '"') fail();
    i++;
    return out;
  };
  // Scans one value; returns its span, or the span of the deepest match of `path`.
  let best = null;
  const value = (path, depth) => {
    ws();
    const start = i;
    const matches = depth <= want.length && path.every((p, k) => p === want[k]);
    if (matches) best = { start, end: start, depth };
    if (text[i] === '{') {
      i++; ws();
      if (text[i] === '}') i++;
      else for (;;) {
        ws(); if (text[i] !== '"') fail();
        const key = str(); ws(); if (text[i] !== ':') fail(); i++;
        value([...path, key], depth + 1); ws();
        if (text[i] === ',') { i++; continue; }
        if (text[i] === '}') { i++; break; }
        fail();
      }
    } else if (text[i] === '[') {
      i++; ws();
      let k = 0;
      if (text[i] === ']') i++;
      else for (;;) {
        value([...path, String(k++)], depth + 1); ws();
        if (text[i] === ',') { i++; continue; }
        if (text[i] === ']') { i++; break; }
        fail();
      }
    } else if (text[i] === '"') str();
    else { while (i < text.length && /[^\s,\]}]/.test(text[i])) i++; if (i === start) fail(); }
    if (matches && best && best.depth === depth && best.start === start) best.end = i;
  };
  try { value([], 0); } catch { return null; }
  if (!best) return null;
  const line = text.slice(0, best.start).split('\n').length;
  return { start: best.start, end: best.end, line, exact: best.depth === want.length };
}

// The server names fields of the request body (/spec/...); the editor holds the spec.
export function specPointer(path) {
  if (!path) return '';
  return path === '/spec' ? '' : path.startsWith('/spec/') ? path.slice(5) : path;
}

// The editor's marks for the caller's diagnostics [{path | from,to, message,
// severity}]: a path (a JSON Pointer) is placed on its value, or on the start
// of its nearest existing field; from/to are clamped to the text. An entry
// with neither a path that the text has nor a numeric `from` is skipped.
export function placeDiagnostics(text, list) {
  const out = [];
  const clamp = (x) => Math.max(0, Math.min(Math.round(x), text.length));
  for (const d of list || []) {
    if (!d || typeof d !== 'object') continue;
    let from, to;
    if (typeof d.path === 'string') {
      const loc = locatePointer(text, d.path);
      if (!loc) continue;
      from = loc.start;
      to = loc.exact ? loc.end : Math.min(loc.start + 1, text.length);
    } else {
      if (!Number.isFinite(d.from)) continue;
      from = clamp(d.from);
      to = Number.isFinite(d.to) ? clamp(d.to) : from;
    }
    out.push({ from, to: Math.max(from, to), severity: d.severity || 'error', message: String(d.message ?? ''), source: 'server' });
  }
  return out;
}
