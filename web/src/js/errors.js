// API errors are shown, never swallowed: a banner at the top of the page and,
// where a view asks for it, a box in place of the content that failed.
import { h } from './dom.js';

export function errorText(e) {
  return e && typeof e.toString === 'function' && e.toString !== Object.prototype.toString ? e.toString() : String(e);
}

export function showError(e, context) {
  const bar = document.getElementById('errors');
  if (!bar) return;
  const item = h('div.error', { role: 'alert' },
    h('span', (context ? context + ': ' : '') + errorText(e)),
    h('button.link', { onclick: () => item.remove(), title: 'dismiss' }, '×'));
  bar.append(item);
  console.error(context || 'error', e);
}

export function clearErrors() {
  const bar = document.getElementById('errors');
  if (bar) bar.replaceChildren();
}

export function errorBox(e, context) {
  return h('div.error.inline', { role: 'alert' }, (context ? context + ': ' : '') + errorText(e));
}
