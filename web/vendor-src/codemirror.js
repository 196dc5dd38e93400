// The parts of CodeMirror 6 the page uses, bundled by build.mjs (esbuild)
// into dist/vendor/codemirror.js, one ES module: src/js/json-editor.js imports it.
export { EditorState, StateEffect, StateField, Annotation } from '@codemirror/state';
export { EditorView, Decoration, WidgetType, keymap, lineNumbers, highlightActiveLine, highlightActiveLineGutter,
  drawSelection, highlightSpecialChars, hoverTooltip } from '@codemirror/view';
export { syntaxHighlighting, syntaxTree, bracketMatching, indentOnInput, foldGutter, foldKeymap } from '@codemirror/language';
export { defaultKeymap, history, historyKeymap, indentWithTab } from '@codemirror/commands';
export { autocompletion, completionKeymap, closeBrackets, closeBracketsKeymap, startCompletion, pickedCompletion } from '@codemirror/autocomplete';
export { linter, lintGutter, lintKeymap, forceLinting } from '@codemirror/lint';
export { json } from '@codemirror/lang-json';
export { classHighlighter } from '@lezer/highlight';
