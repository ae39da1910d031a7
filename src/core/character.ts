/**
 * What the controller, the fitness and the renderer need to know about a character, beside
 * its MJCF in `public/models/<id>.xml`. Names refer to objects in that model; the tests check
 * every one of them against the compiled model.
 */
export type CharacterId = 'monoped' | 'biped' | 'quadruped';

export interface JointInput {
  /** `jointpos` sensor name in the MJCF. */
  sensor: string;
  /** Joint range [min, max] (rad or m) used to normalise the reading to [-1, 1]. */
  range: [number, number];
}

export interface Foot {
  name: string;
  /** `touch` sensor on a site that covers the foot's sole. */
  touchSensor: string;
  /**
   * The actuators of this foot's leg: with gated reflexes they switch between their stance and
   * swing reflexes on this foot's contact. An actuator of no leg (a spine) is in stance while
   * any foot is on the ground.
   */
  leg: string[];
}

/** A foot's short label for tables and the HUD: its body's name without "_foot" or "foot_" (fl, l, foot). */
export function footLabel(foot: Pick<Foot, 'name'>): string {
  return foot.name.replace(/_foot$|^foot_/, '');
}

export interface CharacterSpec {
  id: CharacterId;
  label: string;
  /** One sentence for the UI. */
  description: string;
  /** MJCF file under public/models/. */
  modelFile: string;
  /**
   * `modelFingerprint` of that file (model-fingerprint.ts), recorded in links and run files. A
   * test checks it against the file: a model edit has to update it, knowing that every gait
   * evolved before then replays with a warning.
   */
  modelFingerprint: string;
  /**
   * Fingerprints of earlier versions of that file that step the same, bit for bit (a rewrite
   * that changes no physics, such as session 33's explicit contact pairs): a gait recorded on
   * one replays without a warning. Each is kept in tests/fixtures/models/<id>-<fingerprint>.xml,
   * and tests/characters/model-equivalence.test.ts steps it beside the model.
   */
  equivalentFingerprints?: readonly string[];
  /** Body whose centre is x_h of equation (1). */
  headBody: string;
  /** `velocimeter` sensor on a site in the head: head linear velocity, head frame (m/s). */
  headVelocitySensor: string;
  /** Joint-angle inputs, in network input order. */
  joints: JointInput[];
  /** Feet, in input order; contact forces are normalised by the total weight. */
  feet: Foot[];
  /** Actuator names, in network output order. */
  actuators: string[];
  /**
   * Left–right pairs of actuators, for a mirror-symmetric controller (core/mirror.ts); absent
   * for a character without a left and a right. Each actuator's joint input is `q_<actuator>`.
   */
  mirrorPairs?: ReadonlyArray<readonly [string, string]>;
  /**
   * Actuators on the plane of symmetry, each its own mirror image: a hinge whose axis is normal
   * to that plane (the quadruped's spine pitches), whose angle the mirror leaves as it is. With
   * `mirrorPairs`, every actuator is in a pair or here.
   */
  mirrorMidline?: readonly string[];
  /**
   * `contact` sensors (data="found") between a non-foot body and the floor: any reading > 0
   * is the penalty state "a body other than a foot touches the floor".
   */
  floorContactSensors: string[];
  /** Head height (m) standing in the initial pose. */
  nominalHeadHeight: number;
  /** Head below this height (m) counts as fallen. */
  fallHeight: number;
  /** Any dof speed beyond this (m/s or rad/s) is taken as a physics instability. */
  maxJointSpeed: number;
  /**
   * Default population size: the paper's own figures (Table 1: 100 monoped and biped, 250
   * quadruped), not its rule of proportion to the dimension (`defaultPopulationSize`, the
   * strategy's default where no size is given), which for our 57, 81 and 136 genes would give
   * 100, 100 and 150.
   */
  defaultPopulation: number;
}
