// The job view's link to its report file (GET /api/v1/jobs/{id}/report.html:
// one HTML file that opens offline; docs/web.md, "Report file"). A report
// file does not offer itself again (report.html hides the link).
import { h } from './dom.js';
import { links } from './api.js';

// Not an a.download: the view's own downloads are its documents.
export function reportDownload(job) {
  return h('div.downloads', { 'data-role': 'report-download' },
    h('span.muted', 'For reviews and e-mail: '),
    h('a.button', { href: links.report(job.id), download: `ftclab-${job.kind}-${job.id}-report.html` }, '⤓ report (one HTML file, opens offline)'));
}
