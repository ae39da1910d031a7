<!--
  evogait biped (paper section 4.1): the monoped's head on a small pelvis, two humanlike legs
  with 1-DOF hip (pitch), knee and ankle joints, and plates as feet.

  Scale: a small adult (about 1.2 m to the top of the head, 51 kg). The head (r = 0.14 m,
  20 kg, the monoped's head) and the pelvis (8 kg) lump the upper body; thigh 7 kg, shank
  3.5 kg and foot 1 kg per leg are close to the anthropometric shares of a 50-60 kg adult
  (thigh 10-12 %, shank 4.5 %, foot 1.5 %). Segment lengths: thigh 0.42 m, shank 0.42 m,
  ankle height 0.075 m; feet 0.26 m x 0.10 m with the heel 0.08 m behind the ankle, about
  a real foot. Hips are 1-DOF, so lateral balance comes only from the feet and the timing
  of the steps: hip spacing 0.14 m (a small adult's hip joint centres; human step width is
  0.1-0.15 m), outer foot edges 0.24 m apart. With 0.2 m (until session 8) nearly every gait
  that failed a disturbed start fell sideways; under the same preset, seeds 1-5 evolved gaits
  robust from 24 % of disturbed starts on average, with 0.14 m from 46 % (EXPERIMENTS.md).
  Torque limits (hip 120, knee 120, ankle 80 N m) are about 2.4 / 2.4 / 1.6 N m per kg body
  mass, below the peak joint torques of healthy adults (hip and knee 2.5-3.5, ankle 2-3).

  Conventions: see monoped.xml. Joint signs: hip + = flexion (thigh forward), knee + = flexion
  (shank backward), ankle + = dorsiflexion (toes up). Only the floor collides with the
  character: with 1-DOF hips the legs move in parallel planes 0.14 m apart and cannot meet
  (thigh capsules r 0.06, feet 0.10 m wide: 0.02 m and 0.04 m of clearance).

  Simulation choices shared by the three characters (measured in
  tests/characters/characters.test.ts and scripts/character-stats.ts):
  - timestep 0.01 s with implicitfast: the largest step that keeps MuJoCo's default contact
    (solref time constant 0.02 s = 2 steps) unsoftened. At 0.01 s random and bang-bang
    control run without warnings and held poses settle without chatter; at 0.0125 s the
    first chatter appears (a quadruped lying on its side); hopping and standing match 0.005 s.
  - Position servos whose ctrlrange is the joint range. forcerange caps the
    force; passive joint damping (force / 25 rad/s, not capped, like a muscle's force-velocity
    loss) limits free joint speeds to about 25 rad/s. Damping (joint + servo kv) times the step,
    divided by the joint's distal inertia plus armature (dof_M0), is kept at or below 0.5: above
    about 0.9 the contact solver and the implicit damping fight and a foot pressed on the
    floor chatters.
  - Contacts: MuJoCo defaults (soft, condim 3), friction 1 (rubber foot 1.2).
  - Contacts are listed as explicit pairs (<contact>), and no geom has a contype or conaffinity:
    MuJoCo then skips its broad phase, 1.2 us of a 12.7 us biped step natively. The pairs are
    the ones the contype/conaffinity filter allowed until session 33, in the order it found
    them and with its mixed friction, so the physics is the same bit for bit, and a step in
    WebAssembly is 8-10 % faster (tests/characters/model-equivalence.test.ts). A geom added to
    a model collides with nothing until a pair names it.
  - The ankle servo (500 N m/rad per ankle) is stiffer than gravity's toppling stiffness
    (m g h = 425 N m/rad), so the biped stands still with zero targets.
  - memory 256K: maxuse_arena is 33 KB under random control and 57 KB with every geom
    touching the floor at once.
-->
<mujoco model="biped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 -9.81"/>
  <size memory="256K"/>

  <default>
    <geom contype="0" conaffinity="0" friction="1 0.005 0.0001" rgba="0.75 0.6 0.45 1"/>
    <joint type="hinge" armature="0.02" damping="5"/>
    <site group="3" rgba="0.2 0.8 0.2 0.3"/>
  </default>

  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>

    <!-- hip joint height: shank 0.42 + thigh 0.42 + ankle height 0.075 -->
    <body name="pelvis" pos="0 0 0.915">
      <freejoint name="root"/>
      <geom name="pelvis" type="capsule" fromto="0 -0.07 0 0 0.07 0" size="0.08" mass="8"/>

      <body name="head" pos="0 0 0.22">
        <geom name="head" type="sphere" size="0.14" mass="20" rgba="0.9 0.7 0.3 1"/>
        <site name="head_site" size="0.02"/>
      </body>

      <body name="thigh_l" pos="0 0.07 0">
        <joint name="hip_l" axis="0 -1 0" range="-0.5 1.2"/>
        <geom name="thigh_l" type="capsule" fromto="0 0 -0.02 0 0 -0.40" size="0.06" mass="7"/>
        <body name="shank_l" pos="0 0 -0.42">
          <joint name="knee_l" axis="0 1 0" range="-0.05 1.8"/>
          <geom name="shank_l" type="capsule" fromto="0 0 -0.02 0 0 -0.38" size="0.045" mass="3.5"/>
          <body name="foot_l" pos="0 0 -0.42">
            <joint name="ankle_l" axis="0 -1 0" range="-0.7 0.4" armature="0.08" damping="4"/>
            <geom name="foot_l" type="box" pos="0.05 0 -0.05" size="0.13 0.05 0.025" mass="1"/>
            <site name="foot_l_sole" type="box" pos="0.05 0 -0.075" size="0.135 0.055 0.01"/>
          </body>
        </body>
      </body>

      <body name="thigh_r" pos="0 -0.07 0">
        <joint name="hip_r" axis="0 -1 0" range="-0.5 1.2"/>
        <geom name="thigh_r" type="capsule" fromto="0 0 -0.02 0 0 -0.40" size="0.06" mass="7"/>
        <body name="shank_r" pos="0 0 -0.42">
          <joint name="knee_r" axis="0 1 0" range="-0.05 1.8"/>
          <geom name="shank_r" type="capsule" fromto="0 0 -0.02 0 0 -0.38" size="0.045" mass="3.5"/>
          <body name="foot_r" pos="0 0 -0.42">
            <joint name="ankle_r" axis="0 -1 0" range="-0.7 0.4" armature="0.08" damping="4"/>
            <geom name="foot_r" type="box" pos="0.05 0 -0.05" size="0.13 0.05 0.025" mass="1"/>
            <site name="foot_r_sole" type="box" pos="0.05 0 -0.075" size="0.135 0.055 0.01"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Every contact the character can make (see the header). -->
  <contact>
    <pair geom1="floor" geom2="pelvis"/>
    <pair geom1="floor" geom2="head"/>
    <pair geom1="floor" geom2="thigh_l"/>
    <pair geom1="floor" geom2="shank_l"/>
    <pair geom1="floor" geom2="foot_l"/>
    <pair geom1="floor" geom2="thigh_r"/>
    <pair geom1="floor" geom2="shank_r"/>
    <pair geom1="floor" geom2="foot_r"/>
  </contact>

  <actuator>
    <position name="hip_l" joint="hip_l" ctrlrange="-0.5 1.2" kp="400" kv="30" forcerange="-120 120"/>
    <position name="knee_l" joint="knee_l" ctrlrange="-0.05 1.8" kp="400" kv="15" forcerange="-120 120"/>
    <position name="ankle_l" joint="ankle_l" ctrlrange="-0.7 0.4" kp="500" kv="0.5" forcerange="-80 80"/>
    <position name="hip_r" joint="hip_r" ctrlrange="-0.5 1.2" kp="400" kv="30" forcerange="-120 120"/>
    <position name="knee_r" joint="knee_r" ctrlrange="-0.05 1.8" kp="400" kv="15" forcerange="-120 120"/>
    <position name="ankle_r" joint="ankle_r" ctrlrange="-0.7 0.4" kp="500" kv="0.5" forcerange="-80 80"/>
  </actuator>

  <sensor>
    <velocimeter name="head_vel" site="head_site"/>
    <jointpos name="q_hip_l" joint="hip_l"/>
    <jointpos name="q_knee_l" joint="knee_l"/>
    <jointpos name="q_ankle_l" joint="ankle_l"/>
    <jointpos name="q_hip_r" joint="hip_r"/>
    <jointpos name="q_knee_r" joint="knee_r"/>
    <jointpos name="q_ankle_r" joint="ankle_r"/>
    <touch name="touch_foot_l" site="foot_l_sole"/>
    <touch name="touch_foot_r" site="foot_r_sole"/>
    <contact name="floor_pelvis" body1="pelvis" geom2="floor" data="found" num="1"/>
    <contact name="floor_head" body1="head" geom2="floor" data="found" num="1"/>
    <contact name="floor_thigh_l" body1="thigh_l" geom2="floor" data="found" num="1"/>
    <contact name="floor_shank_l" body1="shank_l" geom2="floor" data="found" num="1"/>
    <contact name="floor_thigh_r" body1="thigh_r" geom2="floor" data="found" num="1"/>
    <contact name="floor_shank_r" body1="shank_r" geom2="floor" data="found" num="1"/>
  </sensor>
</mujoco>
