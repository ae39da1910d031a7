/**
 * What the settings panel calls the settings it shows. Notices about a change use the same words,
 * so that "η (energy weight) takes effect…" names the box the person typed in; a setting the
 * panel does not show (one from the address) goes by its schema name, as the address has it.
 */
const SETTING_LABELS: Readonly<Record<string, string>> = {
  eta: 'η (energy weight)',
  radius: 'r (target radius, m)',
  'max-steps': 's_max (step cap)',
  speed: 'v (target speed, m/s)',
  seconds: 'episode length (s)',
  'fall-factor': 'fall cost (× score)',
  population: 'population μ',
  'mutation-probability': 'mutation probability',
  'tournament-size': 'tournament size',
  seed: 'seed',
  neurons: 'CPG neurons',
  workers: 'workers (Web Workers)',
};

export function labelOf(name: string): string {
  return SETTING_LABELS[name] ?? name;
}
