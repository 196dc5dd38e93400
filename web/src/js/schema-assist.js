// Schema assistance for the JSON editor, without DOM or CodeMirror: where the
// cursor is in possibly-incomplete JSON text (a tolerant scanner), and what a
// JSON Schema (draft 2020-12 as ftclab emits it) allows there: property names,
// values, descriptions. $ref "#/..." is resolved; allOf/anyOf/oneOf are merged;
// if/then/else is decided on the document's value.

// ---- The text: tokens, a partial document, the cursor's place in it.

function tokenize(text) {
  const toks = [];
  const n = text.length;
  let i = 0;
  while (i < n) {
    const c = text[i];
    if (c === ' ' || c === '\t' || c === '\n' || c === '\r') { i++; continue; }
    if ('{}[]:,'.includes(c)) { toks.push({ t: c, from: i, to: i + 1 }); i++; continue; }
    if (c === '"') {
      let j = i + 1, closed = false;
      while (j < n) {
        if (text[j] === '\\') { j += 2; continue; }
        if (text[j] === '"') { closed = true; j++; break; }
        if (text[j] === '\n') break;  // an unterminated string ends at its line
        j++;
      }
      j = Math.min(j, n);
      const raw = text.slice(i + 1, closed ? j - 1 : j);
      let s = raw;
      try { s = JSON.parse(`"${raw}"`); } catch { /* a half-typed escape: keep the raw text */ }
      toks.push({ t: 'str', from: i, to: j, closed, text: s });
      i = j;
      continue;
    }
    let j = i;
    while (j < n && !/[\s{}[\]:,"]/.test(text[j])) j++;
    toks.push({ t: 'word', from: i, to: j, text: text.slice(i, j) });
    i = j;
  }
  return toks;
}

const literal = (w) => { try { return JSON.parse(w); } catch { return undefined; } };

const has = (o, k) => Object.prototype.hasOwnProperty.call(o, k);
const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
// A key written as JSON.parse writes it: an own property, so "__proto__" is a
// key like any other and the object keeps its prototype.
const setKey = (o, k, v) => Object.defineProperty(o, k, { value: v, writable: true, enumerable: true, configurable: true });

// A stack machine over the tokens that builds the partial document; `snap`
// is called before each token with the innermost container's state.
function run(toks, before) {
  const root = { type: 'root', path: [], state: 'value', value: undefined };
  const stack = [root];
  const top = () => stack[stack.length - 1];
  const put = (f, v) => {
    if (f.type === 'obj') { setKey(f.value, f.key, v); f.state = 'comma'; }
    else if (f.type === 'arr') { if (f.state === 'comma') f.index++; f.value[f.index] = v; f.state = 'comma'; }
    else { f.value = v; f.state = 'done'; }
  };
  const childPath = (f) => (f.type === 'obj' ? [...f.path, f.key] : f.type === 'arr' ? [...f.path, String(f.index + (f.state === 'comma' ? 1 : 0))] : []);
  const expectsValue = (f) => f.state === 'value' || (f.type === 'arr' && f.state === 'comma') || (f.type === 'root' && f.state === 'value');
  toks.forEach((tok, k) => {
    before(k, top());
    const f = top();
    if (tok.t === '{' || tok.t === '[') {
      if (!expectsValue(f)) return;
      const c = tok.t === '{' ? { type: 'obj', value: {}, state: 'key', key: '' } : { type: 'arr', value: [], state: 'value', index: 0 };
      c.path = childPath(f);
      put(f, c.value);
      stack.push(c);
    } else if (tok.t === '}' || tok.t === ']') {
      const want = tok.t === '}' ? 'obj' : 'arr';
      if (stack.some((s) => s.type === want)) while (stack.pop().type !== want);
    } else if (tok.t === ':') {
      if (f.type === 'obj' && f.state === 'colon') f.state = 'value';
    } else if (tok.t === ',') {
      if (f.type === 'obj') f.state = 'key';
      else if (f.type === 'arr') { f.index++; f.state = 'value'; }
    } else if (f.type === 'obj' && f.state !== 'value') {
      if (tok.t === 'str') { f.key = tok.text; f.state = 'colon'; }
    } else if (expectsValue(f)) put(f, tok.t === 'str' ? tok.text : literal(tok.text));
  });
  before(toks.length, top());
  return root.value;
}

// Copies what a frame says about the place before a token.
const snapshot = (f) => ({ type: f.type, path: f.path, state: f.state, key: f.key, index: f.index });

function scan(text, pick) {
  const toks = tokenize(text);
  const k = pick(toks);
  let at = null;
  const doc = run(toks, (i, f) => { if (i === k) at = snapshot(f); });
  return { toks, k, at, doc };
}

// Where the cursor at `pos` completes: {kind: 'key'|'value'|null, path, key,
// from, to, colonAfter, doc}. For a key, `path` is the object's; for a value,
// the value's; from..to is the token under the cursor (empty between tokens).
export function locate(text, pos) {
  const inside = (t) => (t.t === 'str' || t.t === 'word') && t.from < pos && (pos < t.to || (pos === t.to && (t.t === 'word' || !t.closed)));
  const { toks, k, at, doc } = scan(text, (ts) => {
    const i = ts.findIndex(inside);
    return i >= 0 ? i : (() => { const j = ts.findIndex((t) => t.from >= pos); return j < 0 ? ts.length : j; })();
  });
  const cur = toks[k] && inside(toks[k]) ? toks[k] : null;
  const span = cur ? { from: cur.from, to: cur.to } : { from: pos, to: pos };
  const out = { kind: null, path: at.path, key: '', ...span, colonAfter: false, doc };
  if (at.type === 'obj' && (at.state === 'key' || at.state === 'comma') && (!cur || cur.t === 'str')) {
    out.kind = 'key';
    out.key = cur ? cur.text : '';
    out.colonAfter = toks[k + (cur ? 1 : 0)]?.t === ':';
  } else if (at.type === 'obj' && at.state === 'value') {
    out.kind = 'value';
    out.path = [...at.path, at.key];
  } else if (at.type === 'arr' && (at.state === 'value' || cur)) {
    out.kind = 'value';
    out.path = [...at.path, String(at.index + (at.state === 'comma' ? 1 : 0))];
  } else if (at.type === 'root' && at.state === 'value') out.kind = 'value';
  return out;
}

// The path that the key or scalar value at `pos` names, for hover text:
// {path, from, to, doc}, or null between tokens.
export function pathAt(text, pos) {
  const { toks, k, at, doc } = scan(text, (ts) => ts.findIndex((t) => (t.t === 'str' || t.t === 'word') && t.from <= pos && pos <= t.to));
  const tok = toks[k];
  if (!tok || !at) return null;
  let path = null;
  if (at.type === 'obj') path = [...at.path, at.state === 'value' ? at.key : tok.text];
  else if (at.type === 'arr') path = [...at.path, String(at.index + (at.state === 'comma' ? 1 : 0))];
  else if (at.type === 'root') path = [];
  return path && { path, from: tok.from, to: tok.to, doc };
}

export function valueAt(doc, path) {
  let v = doc;
  for (const seg of path) {
    if (v === null || typeof v !== 'object' || !has(v, seg) || (Array.isArray(v) && !/^\d+$/.test(seg))) return undefined;
    v = v[seg];
  }
  return v;
}

// ---- The schema.

function resolveRef(root, ref) {
  if (typeof ref !== 'string' || !ref.startsWith('#')) return null;
  let s = root;
  for (const raw of ref.slice(1).split('/').filter(Boolean)) {
    const seg = decodeURIComponent(raw).replace(/~1/g, '/').replace(/~0/g, '~');
    if (!s || typeof s !== 'object' || !has(s, seg)) return null;
    s = s[seg];
  }
  return s && typeof s === 'object' ? s : null;
}

const typeOf = (v) => (v === null ? 'null' : Array.isArray(v) ? 'array' : Number.isInteger(v) ? 'integer' : typeof v);
const typeOk = (type, v) => {
  const types = Array.isArray(type) ? type : [type];
  const t = typeOf(v);
  return types.includes(t) || (t === 'integer' && types.includes('number'));
};
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// The schema's regular expression, or null when this engine cannot compile it.
const regexes = new Map();
function regex(re) {
  if (typeof re !== 'string') return null;
  if (!regexes.has(re)) {
    let r = null;
    try { r = new RegExp(re, 'u'); } catch { /* not ours to judge */ }
    regexes.set(re, r);
  }
  return regexes.get(re);
}

// Whether `v` passes the keywords that tell branches apart (type, const, enum,
// required, properties, allOf, anyOf, not, $ref) and the plain bounds (pattern,
// lengths, numeric ranges). Others are taken as passed.
function matches(root, s, v, depth = 0) {
  if (s === true || s === undefined) return true;
  if (s === false || !s || typeof s !== 'object' || depth > 32) return s !== false;
  if (s.$ref) { const r = resolveRef(root, s.$ref); if (r && !matches(root, r, v, depth + 1)) return false; }
  if (s.type !== undefined && !typeOk(s.type, v)) return false;
  if ('const' in s && !same(s.const, v)) return false;
  if (Array.isArray(s.enum) && !s.enum.some((e) => same(e, v))) return false;
  if (isObject(v)) {
    if (Array.isArray(s.required) && s.required.some((k) => !has(v, k))) return false;
    if (s.properties) for (const [k, ps] of Object.entries(s.properties)) if (has(v, k) && !matches(root, ps, v[k], depth + 1)) return false;
  }
  if (typeof v === 'string') {
    const re = regex(s.pattern);
    if (re && !re.test(v)) return false;
    const len = [...v].length;
    if (typeof s.minLength === 'number' && len < s.minLength) return false;
    if (typeof s.maxLength === 'number' && len > s.maxLength) return false;
  }
  if (typeof v === 'number') {
    if (typeof s.minimum === 'number' && v < s.minimum) return false;
    if (typeof s.maximum === 'number' && v > s.maximum) return false;
    if (typeof s.exclusiveMinimum === 'number' && v <= s.exclusiveMinimum) return false;
    if (typeof s.exclusiveMaximum === 'number' && v >= s.exclusiveMaximum) return false;
  }
  if (Array.isArray(v)) {
    if (typeof s.minItems === 'number' && v.length < s.minItems) return false;
    if (typeof s.maxItems === 'number' && v.length > s.maxItems) return false;
  }
  if (Array.isArray(s.allOf) && !s.allOf.every((b) => matches(root, b, v, depth + 1))) return false;
  if (Array.isArray(s.anyOf) && !s.anyOf.some((b) => matches(root, b, v, depth + 1))) return false;
  if (s.not !== undefined && matches(root, s.not, v, depth + 1)) return false;
  return true;
}

// Whether a branch could be the one `v` is being written for: only the type,
// and the const/enum of the properties `v` already has (a document being
// typed is often incomplete).
function compatible(root, s, v) {
  if (v === undefined || !s || typeof s !== 'object') return true;
  const r = s.$ref ? resolveRef(root, s.$ref) || {} : {};
  const type = s.type ?? r.type;
  if (type !== undefined && !typeOk(type, v)) return false;
  const props = { ...r.properties, ...s.properties };
  if (isObject(v)) {
    for (const [k, ps] of Object.entries(props)) {
      if (!has(v, k) || !ps || typeof ps !== 'object') continue;
      if ('const' in ps && !same(ps.const, v[k])) return false;
      if (Array.isArray(ps.enum) && !ps.enum.some((e) => same(e, v[k]))) return false;
    }
  }
  return true;
}

// Every schema object that applies to `v` (itself, its $ref, the applicators'
// branches), flattened.
function expand(root, s, v, out = [], depth = 0) {
  if (!s || typeof s !== 'object' || depth > 32) return out;
  out.push(s);
  if (s.$ref) expand(root, resolveRef(root, s.$ref), v, out, depth + 1);
  for (const b of s.allOf || []) expand(root, b, v, out, depth + 1);
  for (const key of ['anyOf', 'oneOf']) {
    if (!Array.isArray(s[key])) continue;
    const fit = s[key].filter((b) => compatible(root, b, v));
    for (const b of fit.length ? fit : s[key]) expand(root, b, v, out, depth + 1);
  }
  if (s.if !== undefined && v !== undefined) {
    const branch = matches(root, s.if, v) ? s.then : s.else;
    if (branch) expand(root, branch, v, out, depth + 1);
  }
  return out;
}

// The schemas that apply at `path` (an array of keys and indices) of `doc`.
export function schemasAt(root, path, doc) {
  let cur = expand(root, root, doc);
  for (let i = 0; i < path.length; i++) {
    const seg = path[i];
    const parent = valueAt(doc, path.slice(0, i));
    const next = [];
    for (const s of cur) {
      const named = isObject(s.properties) && has(s.properties, seg);
      if (named) next.push(s.properties[seg]);
      else if (isObject(s.patternProperties)) {
        for (const [re, ps] of Object.entries(s.patternProperties)) if (regex(re)?.test(seg)) next.push(ps);
      }
      if (s.additionalProperties && typeof s.additionalProperties === 'object' && !named) next.push(s.additionalProperties);
      if (/^\d+$/.test(seg) && (parent === undefined || Array.isArray(parent))) {
        const n = Number(seg);
        if (Array.isArray(s.prefixItems) && n < s.prefixItems.length) next.push(s.prefixItems[n]);
        else if (s.items && typeof s.items === 'object') next.push(s.items);
      }
    }
    const v = valueAt(doc, path.slice(0, i + 1));
    cur = next.flatMap((s) => expand(root, s, v));
    if (!cur.length) break;
  }
  return cur;
}

const first = (list, key) => list.find((s) => s[key] !== undefined)?.[key];

// "number", "string|null", "object"… of the schemas for one value.
function typeText(root, schemas) {
  const types = new Set();
  const add = (t) => { for (const x of Array.isArray(t) ? t : [t]) types.add(x); };
  for (const s of schemas) {
    if (s.type !== undefined) add(s.type);
    for (const b of [...(s.anyOf || []), ...(s.oneOf || [])]) { const r = b.$ref ? resolveRef(root, b.$ref) : b; if (r?.type !== undefined) add(r.type); }
  }
  if (types.has('number')) types.delete('integer');
  return [...types].join('|');
}

// The keys a schema requires when that is all it says ({required: [...]},
// perhaps with a description), else null.
function keysOnly(root, b) {
  const r = b && typeof b === 'object' && b.$ref ? resolveRef(root, b.$ref) : b;
  if (!r || typeof r !== 'object' || !Array.isArray(r.required)) return null;
  return Object.keys(r).every((k) => ['required', 'description', 'title', '$comment'].includes(k)) ? r.required : null;
}

// Keys whose addition the schemas forbid outright: the key that would make a
// second `oneOf` branch {required: [k]} match when one already does, and the
// last missing key of a `not: {required: [...]}`.
function forbiddenKeys(root, schemas, obj) {
  const out = new Set();
  const lastMissing = (req) => { const miss = req.filter((k) => !has(obj, k)); return miss.length === 1 ? miss[0] : null; };
  for (const s of schemas) {
    if (Array.isArray(s.oneOf)) {
      const now = s.oneOf.filter((b) => matches(root, b, obj));
      if (now.length) {
        for (const b of s.oneOf) {
          const req = now.includes(b) ? null : keysOnly(root, b);
          const k = req && lastMissing(req);
          if (k !== null && k !== undefined) out.add(k);
        }
      }
    }
    const req = keysOnly(root, s.not);
    const k = req && lastMissing(req);
    if (k !== null && k !== undefined) out.add(k);
  }
  return out;
}

// The properties the object at `path` may still get: [{name, description,
// type, default, values}], in the schema's order ($schema and other $ keys
// last); keys already in the object are left out, except `except` (the key
// being edited). Left out too: keys that an applicable `propertyNames` does
// not allow, keys that `oneOf` or `not: {required}` forbid next to the present
// ones, and keys marked "x-ftclab-cli-only" (the service refuses them).
export function propertyOptions(root, path, doc, { except } = {}) {
  if (!root) return [];
  const here = valueAt(doc, path);
  const present = isObject(here) ? here : {};
  // The object as it would be without the key being edited.
  const obj = {};
  for (const k of Object.keys(present)) if (k !== except) setKey(obj, k, present[k]);
  const schemas = schemasAt(root, path, doc);
  const forbidden = forbiddenKeys(root, schemas, obj);
  const namesOk = schemas.filter((s) => s.propertyNames !== undefined).map((s) => s.propertyNames);
  const seen = new Set();
  for (const s of schemas) {
    if (!isObject(s.properties)) continue;
    for (const name of Object.keys(s.properties)) {
      if (has(obj, name) || seen.has(name) || forbidden.has(name)) continue;
      if (!namesOk.every((pn) => matches(root, pn, name))) continue;
      seen.add(name);
    }
  }
  const keys = [...seen];
  return [...keys.filter((k) => !k.startsWith('$')), ...keys.filter((k) => k.startsWith('$'))].flatMap((name) => {
    const p = [...path, name];
    const ss = schemasAt(root, p, doc);
    if (ss.some((s) => s['x-ftclab-cli-only'] === true)) return [];
    return [{ name, description: first(ss, 'description') || '', type: typeText(root, ss), default: first(ss, 'default'), values: valueOptions(root, p, doc).length > 0 }];
  });
}

// The values the schema names for `path`: [{value, description, isDefault}]
// from const, enum and boolean (and null) types.
export function valueOptions(root, path, doc) {
  if (!root) return [];
  const ss = schemasAt(root, path, doc);
  const dflt = first(ss, 'default');
  const out = new Map();
  const add = (value, description = '') => { const k = JSON.stringify(value); if (!out.has(k)) out.set(k, { value, description, isDefault: dflt !== undefined && same(dflt, value) }); };
  for (const s of ss) {
    if ('const' in s) add(s.const, s.description);
    if (Array.isArray(s.enum)) for (const e of s.enum) add(e);
  }
  // null and the booleans beside any constants (torque_limit: null or "urdf").
  const types = typeText(root, ss).split('|');
  if (types.includes('boolean')) { add(true); add(false); }
  if (types.includes('null')) add(null);
  // A value that an applicable `not` rules out is not offered.
  const nots = ss.filter((s) => s.not !== undefined).map((s) => s.not);
  return [...out.values()].filter((o) => !nots.some((n) => matches(root, n, o.value)));
}

// What the schema says of the value at `path`: {description, type, default,
// values} or null when the schema does not know the path.
export function describe(root, path, doc) {
  if (!root) return null;
  const ss = schemasAt(root, path, doc);
  if (!ss.length) return null;
  const description = first(ss, 'description') || '';
  const values = [...new Set(ss.flatMap((s) => ('const' in s ? [s.const] : s.enum || [])).map((v) => JSON.stringify(v)))];
  const info = { description, type: typeText(root, ss), default: first(ss, 'default'), values };
  return info.description || info.type || info.values.length ? info : null;
}

// The hover text of describe()'s answer: description, then type, values, default.
export function hoverText(info) {
  if (!info) return '';
  const facts = [info.type && `type: ${info.type}`, info.values.length && `one of ${info.values.join(', ')}`,
    info.default !== undefined && !/Default:/.test(info.description) && `default: ${JSON.stringify(info.default)}`].filter(Boolean);
  return [info.description, facts.join('; ')].filter(Boolean).join('\n');
}
