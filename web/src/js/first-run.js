// Where a new user starts: three one-click jobs, each opening its live view.
// The Jobs view shows them on a fresh server and keeps them under "Get started".
import { h } from './dom.js';
import { api } from './api.js';
import { loadExamples } from './examples.js';
import { submitReproduction } from './reproduction-view.js';
import { showError } from './errors.js';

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
      const spec = await example('mc-paper-robustness');
      spec.samples = 200;
      return `#/job/${(await api.submit('montecarlo', spec, 'first run: example campaign')).id}`;
    },
  },
  {
    id: 'tune', title: 'Tune AFTC on a small budget',
    text: 'AFTC\'s four gains against the worst 10% of the error, torque-constrained: 20 evaluations on 16 training samples, checked on 300 fresh samples.',
    run: async () => {
      const spec = await example('tune-aftc');
      Object.assign(spec, { max_evaluations: 20, train_samples: 16, validation_samples: 300 });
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
