// The units the service states, for the page's modules under node: the
// registry document (`ftclab controllers`, fixtures/controllers.json) and the
// scenario schema (`ftclab schema scenario`), as units.js loads them in the page.
import fs from 'node:fs';
import { setUnits } from '../../src/js/format.js';

const fixture = (n) => JSON.parse(fs.readFileSync(new URL(`../fixtures/${n}`, import.meta.url), 'utf8'));
export const registry = fixture('controllers.json');
export const scenarioSchema = fixture('scenario.schema.json');
setUnits(registry, scenarioSchema);
