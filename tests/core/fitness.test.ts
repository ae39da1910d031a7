import { describe, expect, it } from 'vitest';
import { DEFAULT_FITNESS, FitnessAccumulator, emptyTerms, score, targetAt, type FitnessSettings, type StepSample } from '../../src/core/fitness.ts';

const dt = 0.01;

/** Runs the accumulator over a hand-made trajectory: head(t) and foot contacts(t). */
function episode(
  settings: Partial<FitnessSettings>,
  seconds: number,
  head: (t: number) => [number, number, number],
  feet: (t: number) => number[],
  extra: (t: number) => Partial<StepSample> & { penalty?: boolean } = () => ({}),
) {
  const s = { ...DEFAULT_FITNESS, ...settings };
  const n = feet(0).length;
  const acc = new FitnessAccumulator(s, n);
  const [x0, y0, z0] = head(0);
  acc.begin(x0, y0, z0, feet(0));
  const steps = Math.round(seconds / dt);
  for (let i = 1; i <= steps; i++) {
    const t = i * dt;
    const [hx, hy, hz] = head(t);
    const { penalty = false, ...rest } = extra(t);
    acc.addStep(dt, { hx, hy, hz, sumSqAcc: 0, fallen: false, floorContact: false, ...rest }, feet(t), penalty);
  }
  const [hx, hy, hz] = head(seconds);
  return { terms: acc.finish(hx, hy, hz), settings: s };
}

/** Alternating feet, each on for half of a period. */
const walkingFeet = (period: number) => (t: number) => {
  const phase = (t % period) / period;
  return phase < 0.5 ? [1, 0] : [0, 1];
};

describe('equation (1): distance to the target', () => {
  it('earns Δt per step inside the radius', () => {
    const { terms } = episode({}, 2, (t) => [0.5 * t, 0, 1], () => [1, 1]);
    expect(terms.sumD).toBeCloseTo(2, 10);
    expect(terms.sumZ).toBeCloseTo(2, 10); // e = 0, p = 1
    expect(terms.finalError).toBeCloseTo(0, 10);
  });

  it('falls as 1 / (1 + excess) outside the radius', () => {
    // The target starts at the head; then the head keeps 1.3 m beside it: excess 1 m → d = Δt / 2.
    const { terms } = episode({}, 1, (t) => [0.5 * t, t > 0 ? 1.3 : 0, 1], () => [1, 1]);
    expect(terms.sumD).toBeCloseTo(0.5, 10);
  });

  it('standing still while the target walks away earns less and less', () => {
    const still = episode({}, 10, () => [0, 0, 1], () => [1, 1]).terms;
    const walking = episode({}, 10, (t) => [0.5 * t, 0, 1], () => [1, 1]).terms;
    // ∫ dt / (1 + max(0, 0.5 t − 0.3)): 0.6 s at full rate, then 2 ln(1 + 0.5·9.4).
    expect(still.sumD).toBeCloseTo(0.6 + 2 * Math.log(1 + 0.5 * 9.4), 1);
    expect(still.sumD / walking.sumD).toBeLessThan(0.45);
    expect(still.distance).toBe(0);
  });
});

describe('equation (2): energy', () => {
  it('divides Z(t) by 1 + η ln(1 + Σa²)', () => {
    const a2 = 99; // ln(100)
    const { terms } = episode({ eta: 0.5 }, 1, (t) => [0.5 * t, 0, 1], () => [1, 1], () => ({ sumSqAcc: a2 }));
    expect(terms.sumE).toBeCloseTo(100 * Math.log(100), 8);
    expect(terms.sumZ).toBeCloseTo(1 / (1 + 0.5 * Math.log(100)), 8);
  });
});

describe('equation (3): penalty states', () => {
  it('adds nothing while in a penalty state, and counts the time', () => {
    const { terms } = episode({}, 2, (t) => [0.5 * t, 0, 1], () => [1, 1], (t) => ({ penalty: t > 1, fallen: t > 1 }));
    expect(terms.sumZ).toBeCloseTo(1, 8);
    expect(terms.penaltyTime).toBeCloseTo(1, 8);
    expect(terms.fell).toBe(true);
  });

  it('a fall scales the score by the fall factor (1 in the paper)', () => {
    const t = { ...emptyTerms(), sumZ: 5, steps: 10, fell: true };
    expect(score(t, { ...DEFAULT_FITNESS, fallFactor: 0.5 })).toBe(25);
    expect(score(t, { ...DEFAULT_FITNESS, fallFactor: 1 })).toBe(50);
    const knee = { ...emptyTerms(), sumZ: 5, steps: 10, floorContact: true };
    expect(score(knee, { ...DEFAULT_FITNESS, fallFactor: 0.5 })).toBe(25);
  });

  it("the 'distance' objective scores the distance along the target alone, falls included", () => {
    const t = { ...emptyTerms(), sumZ: 5, steps: 10, fell: true, distance: 1.25 };
    expect(score(t, { ...DEFAULT_FITNESS, objective: 'distance' })).toBe(1.25);
    expect(score({ ...t, unstable: 'speed' }, { ...DEFAULT_FITNESS, objective: 'distance' })).toBe(0);
  });

  it('an unstable or ineligible episode scores 0', () => {
    expect(score({ ...emptyTerms(), sumZ: 5, steps: 3, unstable: 'non-finite position' }, DEFAULT_FITNESS)).toBe(0);
    expect(score({ ...emptyTerms(), sumZ: 5, steps: 3, ineligible: true }, DEFAULT_FITNESS)).toBe(0);
  });
});

describe('the posture offset (beyond the paper)', () => {
  /** Two mirrored pairs of angles, inputs (0, 2) and (1, 3): left minus right means 0.3 in the first, −0.1 in the second, with swings that cancel. */
  function limp(symmetry: number) {
    const s = { ...DEFAULT_FITNESS, symmetry };
    const acc = new FitnessAccumulator(s, 2, [0, 2, 1, 3]);
    acc.begin(0, 0, 1, [1, 1]);
    for (let i = 1; i <= 400; i++) {
      const swing = Math.sin((2 * Math.PI * i) / 100);
      acc.addStep(dt, { hx: 0.005 * i, hy: 0, hz: 1, sumSqAcc: 0, fallen: false, floorContact: false }, walkingFeet(0.8)(i * dt), false, [0.3 + swing, -0.1 - swing, swing, -swing]);
    }
    return { terms: acc.finish(2, 0, 1), settings: s };
  }

  it('is the mean over the pairs of |left mean − right mean|', () => {
    expect(limp(0).terms.postureOffset).toBeCloseTo((0.3 + 0.1) / 2, 10);
    const { terms } = episode({}, 1, (t) => [0.5 * t, 0, 1], () => [1, 1]);
    expect(terms.postureOffset).toBe(0); // no pairs
  });

  it('divides the score by 1 + w · P, and not at all with w = 0 (the paper)', () => {
    const plain = limp(0);
    const weighted = limp(2);
    expect(weighted.terms).toEqual(plain.terms);
    expect(score(plain.terms, plain.settings)).toBeGreaterThan(0);
    expect(score(weighted.terms, weighted.settings)).toBeCloseTo(score(plain.terms, plain.settings) / (1 + 2 * 0.2), 10);
    expect(score({ ...plain.terms, postureOffset: 0 }, weighted.settings)).toBe(score(plain.terms, plain.settings));
  });

  it('refuses an odd list of mirrored joints', () => {
    expect(() => new FitnessAccumulator(DEFAULT_FITNESS, 2, [0, 2, 1])).toThrow(/pairs/);
  });
});

describe('steps and equation (5)', () => {
  it('counts alternating, debounced touchdowns and their period', () => {
    const { terms } = episode({}, 10, (t) => [0.5 * t, 0, 1], walkingFeet(1));
    // A touchdown of each foot every second, alternating: 2 per second, less the first.
    expect(terms.steps).toBe(19);
    expect(terms.stepPeriod).toBeCloseTo(1, 6);
  });

  it('ignores contact flicker shorter than the debounce time', () => {
    // 40 Hz flicker of one foot while the other stands.
    const flicker = (t: number) => [Math.floor(t * 80) % 2, 1];
    expect(episode({}, 5, (t) => [0.5 * t, 0, 1], flicker).terms.steps).toBe(0);
    // The paper's rule counts every change of the number of feet down.
    expect(episode({ stepRule: 'paper' }, 5, (t) => [0.5 * t, 0, 1], flicker).terms.steps).toBeGreaterThan(300);
  });

  it('does not count the same foot tapping twice in a row (biped)', () => {
    const tapping = (t: number) => [Math.floor(t * 2) % 2, 1];
    expect(episode({}, 10, (t) => [0.5 * t, 0, 1], tapping).terms.steps).toBe(1);
  });

  it('counts every hop of a single foot', () => {
    const hops = (t: number) => [(t % 0.5) < 0.25 ? 1 : 0];
    expect(episode({}, 5, (t) => [0.5 * t, 0, 1], hops).terms.steps).toBe(9);
  });

  it('caps the step factor at s_max, and stand still has none', () => {
    const t = { ...emptyTerms(), sumZ: 2, steps: 50 };
    expect(score(t, { ...DEFAULT_FITNESS, maxSteps: 20 })).toBe(40);
    expect(score({ ...t, steps: 7 }, { ...DEFAULT_FITNESS, maxSteps: 20 })).toBe(14);
    expect(score(t, { ...DEFAULT_FITNESS, command: 'still' })).toBe(2);
  });
});

describe('targets and commands', () => {
  const out = new Float64Array(3);
  it('walks forward along +x at speed v', () => {
    expect(Array.from(targetAt({ command: 'forward', speed: 0.5, turnRadius: 2 }, 4, 1, 2, 3, out))).toEqual([3, 2, 3]);
  });
  it('turns on an arc of the turn radius, left toward +y and right toward −y', () => {
    const quarter = (Math.PI * 2) / 2 / 0.5; // time for a quarter circle of radius 2 at 0.5 m/s
    const left = Array.from(targetAt({ command: 'left', speed: 0.5, turnRadius: 2 }, quarter, 0, 0, 1, out));
    expect(left[0]).toBeCloseTo(2, 10);
    expect(left[1]).toBeCloseTo(2, 10);
    const right = Array.from(targetAt({ command: 'right', speed: 0.5, turnRadius: 2 }, quarter, 0, 0, 1, out));
    expect(right[1]).toBeCloseTo(-2, 10);
  });
  it('stands still', () => {
    expect(Array.from(targetAt({ command: 'still', speed: 0.5, turnRadius: 2 }, 9, 1, 1, 1, out))).toEqual([1, 1, 1]);
  });
  it('measures progress and heading on the arc', () => {
    const R = 2;
    const v = 0.5;
    const { terms } = episode({ command: 'left' }, 4, (t) => [R * Math.sin((v * t) / R), R * (1 - Math.cos((v * t) / R)), 1], () => [1, 1]);
    expect(terms.distance).toBeCloseTo(2, 6);
    expect(terms.headingError).toBeCloseTo(0, 6);
    expect(terms.sumD).toBeCloseTo(4, 8);
    // A slower walker on the same arc is still on it; one that goes straight is not.
    const slow = episode({ command: 'left' }, 4, (t) => [R * Math.sin((0.3 * t) / R), R * (1 - Math.cos((0.3 * t) / R)), 1], () => [1, 1]).terms;
    expect(slow.headingError).toBeCloseTo(0, 6);
    const straight = episode({ command: 'right' }, 6, (t) => [0.5 * t, 0, 1], () => [1, 1]).terms;
    expect(straight.distance).toBeCloseTo(Math.atan2(3, 2) * R, 6);
    expect(straight.headingError).toBeCloseTo((Math.atan2(3, 2) / 2) * (180 / Math.PI), 6);
  });
  it('counts the arc past its far side, not as a walk the other way', () => {
    // On the arc itself, 200° round in 14 s.
    const R = 2;
    const along = episode({ command: 'left' }, 14, (t) => [R * Math.sin((0.5 * t) / R), R * (1 - Math.cos((0.5 * t) / R)), 1], () => [1, 1]).terms;
    expect(along.distance).toBeCloseTo(7, 6);
    expect(along.headingError).toBeCloseTo(0, 6);
    // Turning tighter than the arc (radius 1.5 m): 6 m of its own circle takes the head round the
    // arc's centre, 247° about it, where a plain atan2 reads −113° (a quadruped's disturbed starts did this).
    for (const [command, side] of [['left', 1], ['right', -1]] as const) {
      const r = 1.5;
      const head = (t: number): [number, number, number] => [r * Math.sin((0.6 * t) / r), side * r * (1 - Math.cos((0.6 * t) / r)), 1];
      const [hx, hy] = head(10);
      const swept = 2 * Math.PI + Math.atan2(hx, side * (side * R - hy));
      expect(swept).toBeGreaterThan(Math.PI);
      const tight = episode({ command }, 10, head, () => [1, 1]).terms;
      expect(tight.distance).toBeCloseTo(swept * R, 6);
    }
  });
  it('reports the heading error of a forward walk that drifts sideways', () => {
    const { terms } = episode({}, 10, (t) => [0.5 * t, 0.05 * t, 1], () => [1, 1]);
    expect(terms.headingError).toBeCloseTo((Math.atan2(0.5, 5) * 180) / Math.PI, 6);
    expect(terms.distance).toBeCloseTo(5, 8);
  });
});
