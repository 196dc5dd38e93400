// The JSON editor of the Submit view: CodeMirror 6 with completion and hover
// text from a JSON Schema (schema-assist.js), JSON syntax errors and the
// server's errors (set by the caller, by JSON Pointer) as lint diagnostics.
import {
  EditorState, StateEffect, StateField, Annotation, EditorView, Decoration, WidgetType, keymap, lineNumbers,
  highlightActiveLine, highlightActiveLineGutter, drawSelection, highlightSpecialChars, hoverTooltip,
  syntaxHighlighting, syntaxTree, bracketMatching, indentOnInput, foldGutter, foldKeymap,
  defaultKeymap, history, historyKeymap, indentWithTab,
  autocompletion, completionKeymap, closeBrackets, closeBracketsKeymap, startCompletion, pickedCompletion,
  linter, lintGutter, lintKeymap, forceLinting, json, classHighlighter,
} from '../vendor/codemirror.js';
import { locate, pathAt, propertyOptions, valueOptions, describe, hoverText } from './schema-assist.js';
import { placeDiagnostics } from './jsonlocate.js';

const external = Annotation.define();  // setText: not the user's edit

// The caller's diagnostics (the server's errors), kept in place through edits,
// and their messages shown at the end of their line.
const setExternal = StateEffect.define();
class InlineMessage extends WidgetType {
  constructor(text) { super(); this.text = text; }
  eq(o) { return o.text === this.text; }
  toDOM() {
    const el = document.createElement('span');
    el.className = 'cm-inline-error';
    el.dataset.role = 'inline-error';
    el.textContent = this.text;
    el.title = this.text;
    return el;
  }
}
const externalField = StateField.define({
  create: () => ({ diags: [], deco: Decoration.none }),
  update(v, tr) {
    for (const e of tr.effects) {
      if (!e.is(setExternal)) continue;
      const diags = e.value;
      const deco = Decoration.set(diags.map((d) => Decoration.widget({ widget: new InlineMessage(d.message), side: 1 })
        .range(tr.state.doc.lineAt(d.to).to)), true);
      return { diags, deco };
    }
    if (!tr.docChanged || !v.diags.length) return v;
    return { diags: v.diags.map((d) => ({ ...d, from: tr.changes.mapPos(d.from), to: tr.changes.mapPos(d.to, 1) })), deco: v.deco.map(tr.changes) };
  },
  provide: (f) => EditorView.decorations.from(f, (v) => v.deco),
});

// Where JSON.parse stops: its position when the message gives one, else the parser's first error node.
function syntaxError(state) {
  const text = state.doc.toString();
  if (!text.trim()) return null;
  try { JSON.parse(text); return null; } catch (e) {
    let pos = null;
    const m = /at position (\d+)/.exec(e.message);
    if (m) pos = Number(m[1]);
    else if (/end of JSON/.test(e.message)) pos = text.length;
    else syntaxTree(state).iterate({ enter: (n) => { if (pos === null && n.type.isError) pos = n.from; } });
    pos = Math.min(pos ?? 0, text.length);
    return { from: pos, to: Math.min(pos + 1, text.length), severity: 'error', message: `Not JSON: ${e.message}`, source: 'json' };
  }
}

const option = (label, rest) => ({ label: JSON.stringify(label), displayLabel: typeof label === 'string' ? label : JSON.stringify(label), ...rest });

export function createJsonEditor(parent, { onChange = () => {}, text = '', label = 'JSON document' } = {}) {
  let schema = null;

  // Completion: property names in a key's place, the schema's values in a value's.
  // The options filter on the text from the token's start to the cursor; picking
  // one replaces the whole token (a closing quote too).
  const replace = (view, c, from, to, insert, then) => {
    const l = locate(view.state.doc.toString(), to);
    const end = l.kind && l.from === from ? Math.max(to, l.to) : to;
    view.dispatch({ changes: { from, to: end, insert }, selection: { anchor: from + insert.length }, annotations: pickedCompletion.of(c), userEvent: 'input.complete' });
    if (then) setTimeout(() => startCompletion(view));
  };
  const complete = (ctx) => {
    if (!schema) return null;
    const loc = locate(ctx.state.doc.toString(), ctx.pos);
    if (!loc.kind || (!ctx.explicit && loc.to === loc.from)) return null;
    let options;
    if (loc.kind === 'key') {
      options = propertyOptions(schema, loc.path, loc.doc, { except: loc.key }).map((o) => option(o.name, {
        type: 'property', detail: o.type, info: o.description || undefined, boost: o.name.startsWith('$') ? -1 : 0,
        apply: (view, c, from, to) => replace(view, c, from, to, loc.colonAfter ? c.label : `${c.label}: `, o.values && !loc.colonAfter),
      }));
    } else {
      options = valueOptions(schema, loc.path, loc.doc).map((o) => option(o.value, {
        type: typeof o.value === 'string' ? 'enum' : 'keyword', detail: o.isDefault ? 'default' : undefined, info: o.description || undefined,
        apply: (view, c, from, to) => replace(view, c, from, to, c.label),
      }));
    }
    return options.length ? { from: loc.from, to: ctx.pos, options, validFor: /^("[^"\\]*|[\w.+-]*)$/ } : null;
  };

  // Hover: the description of the key or value under the pointer.
  const hover = hoverTooltip((view, pos) => {
    if (!schema) return null;
    const at = pathAt(view.state.doc.toString(), pos);
    const text = at && hoverText(describe(schema, at.path, at.doc));
    if (!text) return null;
    return {
      pos: at.from, end: at.to, above: true,
      create: () => {
        const dom = document.createElement('div');
        dom.className = 'cm-schema-hover';
        const code = document.createElement('code');
        code.textContent = '/' + at.path.join('/');
        const body = document.createElement('div');
        body.textContent = text;
        dom.append(code, body);
        return { dom };
      },
    };
  });

  const lint = linter((view) => {
    const syn = syntaxError(view.state);
    return [...(syn ? [syn] : []), ...view.state.field(externalField).diags];
  }, { delay: 300, needsRefresh: (u) => u.transactions.some((tr) => tr.effects.some((e) => e.is(setExternal))) });

  const view = new EditorView({
    parent,
    state: EditorState.create({
      doc: text,
      extensions: [
        lineNumbers(), foldGutter(), lintGutter(), highlightActiveLineGutter(), highlightSpecialChars(), history(), drawSelection(),
        indentOnInput(), bracketMatching(), closeBrackets(), highlightActiveLine(), syntaxHighlighting(classHighlighter),
        json(), externalField, lint, hover,
        autocompletion({ override: [complete], icons: false }),
        keymap.of([...closeBracketsKeymap, ...defaultKeymap, ...historyKeymap, ...foldKeymap, ...completionKeymap, ...lintKeymap, indentWithTab]),
        EditorState.tabSize.of(2),
        EditorView.contentAttributes.of({ 'aria-label': label, spellcheck: 'false' }),
        EditorView.updateListener.of((u) => {
          if (u.docChanged && u.transactions.some((tr) => tr.docChanged && !tr.annotation(external))) onChange(u.state.doc.toString());
        }),
      ],
    }),
  });

  const getText = () => view.state.doc.toString();
  return {
    view,
    getText,
    // Replaces the document (not an edit of the user's: onChange is not called).
    setText(t) {
      view.dispatch({ changes: { from: 0, to: view.state.doc.length, insert: t }, selection: { anchor: 0 },
        effects: [setExternal.of([]), EditorView.scrollIntoView(0)], annotations: external.of(true) });
    },
    // The JSON Schema that completion and hover use; null: none.
    setSchema(s) { schema = s || null; },
    getSchema: () => schema,
    // [{path | from,to, message}]: a path is a JSON Pointer into the document (its nearest existing field when absent);
    // from/to are clamped to the text, and an entry with neither is skipped.
    setDiagnostics(list) {
      const diags = placeDiagnostics(getText(), list);
      view.dispatch({ effects: setExternal.of(diags) });
      forceLinting(view);
      if (diags.length) {
        const { top, bottom } = view.scrollDOM.getBoundingClientRect();
        const c = view.coordsAtPos(diags[0].from);
        if (!c || c.top < top || c.bottom > bottom) view.dispatch({ effects: EditorView.scrollIntoView(diags[0].from, { y: 'center' }) });
      }
    },
    select(from, to) {
      view.dispatch({ selection: { anchor: from, head: to }, effects: EditorView.scrollIntoView(from, { y: 'center' }) });
      view.focus();
    },
    focus: () => view.focus(),
    destroy: () => view.destroy(),
  };
}
