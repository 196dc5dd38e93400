// Download links: server routes where the server has the document, and
// in-browser blobs for documents the page assembles (a trace as CSV).
import { h } from './dom.js';

export function linkDownload(label, href, filename) {
  return h('a.button.download', { href, download: filename || true }, '⤓ ' + label);
}

export function blobDownload(label, filename, makeText, type = 'text/plain') {
  return h('a.button.download', {
    href: '#', download: filename,
    onclick: (ev) => {
      const a = ev.currentTarget;
      if (a.dataset.ready) return;   // second click: follow the blob URL
      ev.preventDefault();
      a.href = URL.createObjectURL(new Blob([makeText()], { type }));
      a.dataset.ready = '1';
      a.click();
    },
  }, '⤓ ' + label);
}

export function downloads(...items) {
  return h('div.downloads', h('span.muted', 'Downloads: '), ...items);
}
