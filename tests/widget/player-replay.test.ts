/**
 * Several players share one MuJoCo module: a model compiled for one may grow the heap and
 * detach the views of another's episode. That episode goes on with the views read anew, and the
 * player's pause stops the simulated clock.
 */
import { describe, expect, it, vi } from 'vitest';
import { compileModel, deleteHandle, loadMujoco, makeData } from '../../wasm/mujoco.ts';
import { nodeCharacterSource } from '../../src/characters/model-xml-node.ts';
import { getCharacter } from '../../src/characters/registry.ts';
import { centerCrossingGenome } from '../../src/core/init.ts';
import { createRng } from '../../src/core/random.ts';
import { DEFAULT_SETTINGS, cloneSettings } from '../../src/core/settings.ts';
import { characterShape } from '../../src/sim/sensors.ts';
import { Sim } from '../../src/sim/sim.ts';
import { PlayerReplay } from '../../src/widget/player-replay.ts';

const source = async (id: string) => nodeCharacterSource(id);

/** Frames every 50 ms from `fromMs` to `toMs` (a frame catches up at most 0.25 s). */
function frames(replay: PlayerReplay, fromMs: number, toMs: number): void {
  for (let t = fromMs; t <= toMs; t += 50) replay.advance(t);
}

async function playing(): Promise<PlayerReplay> {
  const replay = new PlayerReplay(await loadMujoco(), source);
  await replay.showCharacter('monoped');
  const settings = cloneSettings(DEFAULT_SETTINGS);
  const genome = centerCrossingGenome(characterShape(getCharacter('monoped'), settings.controller.neurons), createRng(7).fork('init'), { targetPeriod: settings.controller.cpgPeriod });
  replay.play({ genome, settings, expected: NaN });
  return replay;
}

describe("the player's replay", () => {
  it('goes on with the episode whose views another model detached, reading them anew', async () => {
    const mj = await loadMujoco();
    const replay = await playing();
    frames(replay, 0, 500);
    expect(replay.time).toBeGreaterThan(0.4);
    const episodes = replay.episodeNumber;
    const before = replay.sim!.views.xpos;

    // Another player's model: an arena large enough that the heap must grow.
    const big = compileModel(mj, '<mujoco><size memory="96M"/><worldbody><body><freejoint/><geom size="0.1"/></body></worldbody></mujoco>', 'big');
    const data = makeData(mj, big);
    try {
      expect(before.length, 'the heap grew, detaching the views').toBe(0);
      frames(replay, 550, 900);
      expect(replay.episodeNumber).toBe(episodes);
      expect(replay.time).toBeGreaterThan(0.8);
      expect(replay.sim!.views.xpos.length).toBeGreaterThan(0);
      expect(Array.from(replay.sim!.views.xpos).every(Number.isFinite)).toBe(true);
    } finally {
      deleteHandle(data);
      deleteHandle(big);
      replay.dispose();
    }
  });

  it('stops the simulated clock while paused and goes on from the same time', async () => {
    const replay = await playing();
    try {
      frames(replay, 0, 300);
      const t = replay.time;
      expect(t).toBeGreaterThan(0.2);
      replay.paused = true;
      replay.advance(400);
      replay.advance(5000);
      expect(replay.time).toBe(t);
      replay.paused = false;
      replay.advance(5100);
      // Resumed where it was, not caught up by the 4.7 s spent paused.
      expect(replay.time).toBeGreaterThan(t);
      expect(replay.time).toBeLessThan(t + 0.2);
      replay.restart();
      expect(replay.time).toBe(0);
    } finally {
      replay.dispose();
    }
  });

  it('waits while out of view (no frames at all), paused or not, and goes on from the same time', async () => {
    const replay = await playing();
    try {
      frames(replay, 0, 300);
      const t = replay.time;
      replay.rest(300);
      replay.wake(4300); // 4 s out of view: no frame came
      frames(replay, 4350, 4400);
      expect(replay.time).toBeGreaterThan(t);
      expect(replay.time).toBeLessThan(t + 0.2);

      // Paused, then out of view, then back, then resumed: the pause's time and the rest's are each taken off once.
      const u = replay.time;
      replay.paused = true;
      replay.advance(4450);
      replay.rest(4500);
      replay.wake(9500);
      replay.advance(9550);
      replay.paused = false;
      frames(replay, 9600, 9700);
      expect(replay.time).toBeGreaterThan(u);
      expect(replay.time).toBeLessThan(u + 0.2);
    } finally {
      replay.dispose();
    }
  });

  it('compiles no model that arrives after it was disposed (it could never be freed)', async () => {
    let arrive: () => void = () => {};
    const late = new Promise<void>((resolve) => (arrive = resolve));
    const replay = new PlayerReplay(await loadMujoco(), async (id) => {
      await late;
      return nodeCharacterSource(id);
    });
    const compile = vi.spyOn(Sim, 'fromXml');
    try {
      const shown = replay.showCharacter('biped');
      replay.dispose();
      arrive();
      expect(await shown).toBe(false);
      expect(compile).not.toHaveBeenCalled();
    } finally {
      compile.mockRestore();
    }
  });
});
