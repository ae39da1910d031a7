/** Prints the controller's parameter count per character and CPG size (paper: 62, 93, 206). */
import { characterIds, getCharacter } from '../src/characters/registry.ts';
import { CPG_SIZES, parameterCount } from '../src/core/network.ts';
import { characterShape, inputNames } from '../src/sim/sensors.ts';

const paper: Record<string, number> = { monoped: 62, biped: 93, quadruped: 206 };
console.log('character   inputs outputs ' + CPG_SIZES.map((n) => `N=${n}`.padStart(6)).join('') + '  paper (N=3)  N=3 +reflexes  +gate');
for (const id of characterIds) {
  const spec = getCharacter(id);
  const counts = CPG_SIZES.map((n) => String(parameterCount(characterShape(spec, n))).padStart(6)).join('');
  const extras = [characterShape(spec, 3, true), characterShape(spec, 3, true, true)].map((shape) => String(parameterCount(shape)));
  console.log(`${id.padEnd(11)} ${String(inputNames(spec).length).padStart(6)} ${String(spec.actuators.length).padStart(7)} ${counts}  ${String(paper[id]).padEnd(11)}  ${extras[0].padStart(13)}  ${extras[1].padStart(5)}`);
}
