// Where a new user starts: three one-click jobs, each opening its live view.
// The Jobs view shows them on a fresh server and keeps them under "Get started".
import { h } from './dom.js';
import { api } from './api.js';
import { loadExamples } from './examples.js';
import { submitReproduction } from './reproduction-view.js';
import { showError } from './errors.js';
import { campaignStart, tuneStart } from './first-run-specs.js';

async function example(id) {
  const ex = (await loadExamples()).find((e) => e.id === id);
  if (!ex) throw new Error(`the page has no example ${id}`);
  return structuredClone(ex.spec);
}

// Each start submits its jobs and returns the hash of the view that follows them.
export const STARTS = [
  {
    id: 'reproduce', title: 'Reproduce the paper',
    text: 'The source paper\'s three scenarios (healthy, fault 1, fault 2) with AFTC, NTSMC and CTC: nine simulations, set beside the paper\'s claims.',
    run: async () => { await submitReproduction(); return '#/reproduction'; },
  },
  {
    id: 'campaign', title: 'Run the example campaign',
    text: 'Faults, disturbances and plant scales dispersed over 200 samples, the three controllers on each: success rates with their intervals, the robustness map, the worst samples.',
    run: async () => {
      const spec = campaignStart(await example('mc-paper-robustness'));
      return `#/job/${(await api.submit('montecarlo', spec, 'first run: example campaign')).id}`;
    },
  },
  {
    id: 'tune', title: 'Tune AFTC on a small budget',
    text: 'AFTC\'s damping μ and sliding-surface slope λ against the worst 10% of the error, with the torque\'s 0.99-quantile limited: 20 evaluations on 16 training samples, checked on 300 fresh samples, where the improvement and the torque limit must hold with 95% confidence.',
    run: async () => {
      const spec = tuneStart(await example('tune-aftc'));
      return `#/job/${(await api.submit('tune', spec, 'first run: tune AFTC')).id}`;
    },
  },
];

export function firstRunPanel() {
  return h('div.first-run', { 'data-role': 'first-run' },
    STARTS.map((s) => h('div.start-card',
      h('h3', s.title), h('p', s.text),
      h('button.primary', { 'data-role': `start-${s.id}`, onclick: async (ev) => {
        const button = ev.currentTarget;
        button.disabled = true;
        try { location.hash = await s.run(); } catch (e) { showError(e, s.title); } finally { button.disabled = false; }
      } }, 'Start'))));
}
