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
