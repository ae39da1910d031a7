<!--
  evogait quadruped (paper section 4.1): a two-segment body with a head, four legs with 2-DOF
  hip joints (pitch and roll/abduction) and 1-DOF knees. The two segments (chest in front,
  rear behind) are joined by an actuated 1-DOF spine hinge (pitch), as in bounding animals.

  Scale: a medium dog (Labrador-sized, 33 kg; hip height 0.47 m, head 0.65 m, body 0.64 m
  long). Chest 10 kg, rear 9 kg, head and neck 4 kg, each leg 2.5 kg (thigh 1.5, shank 0.8,
  foot 0.2). Torque limits (hip pitch and knee 60 N m, hip roll 40 N m, spine 80 N m) are
  those of legged robots of that mass (e.g. 45-115 N m per joint on 30-50 kg robots).

  Conventions: see monoped.xml. Joint signs: hip_pitch + = leg forward, hip_roll + =
  abduction (foot outward), knee + = flexion (front feet swing forward, rear feet backward,
  like elbows and stifles), spine + = flexion (the rear segment tilts down, the back arches).
  Collisions: everything with the floor, and lower legs and feet with each other (legs can
  cross under the body); trunk, head and thighs do not collide with each other.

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
  - memory 512K: maxuse_arena is 53 KB under random control and drops; 218 KB with every
    collidable pair in contact at once (61 contacts, not reachable in practice).
-->
<mujoco model="quadruped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 -9.81"/>
  <size memory="512K"/>

  <default>
    <geom contype="0" conaffinity="0" friction="1 0.005 0.0001" rgba="0.75 0.6 0.45 1"/>
    <joint type="hinge" armature="0.02" damping="2.4"/>
    <site group="3" rgba="0.2 0.8 0.2 0.3"/>
  </default>

  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>

    <!-- hip height: 0.06 below the trunk centre, legs 0.22 + 0.22, foot radius 0.03 -->
    <body name="chest" pos="0 0 0.53">
      <freejoint name="root"/>
      <geom name="chest" type="box" size="0.16 0.12 0.07" mass="10"/>

      <body name="head" pos="0.26 0 0.12">
        <geom name="neck" type="capsule" fromto="-0.1 0 -0.1 -0.02 0 -0.02" size="0.04" mass="1"/>
        <geom name="head" type="sphere" size="0.08" mass="3" rgba="0.9 0.7 0.3 1"/>
        <site name="head_site" size="0.02"/>
      </body>

      <body name="fl_thigh" pos="0.11 0.09 -0.06">
        <joint name="fl_hip_pitch" axis="0 -1 0" range="-0.8 0.8"/>
        <joint name="fl_hip_roll" axis="1 0 0" range="-0.25 0.5" damping="1.6"/>
        <geom name="fl_thigh" type="capsule" fromto="0 0 0 0 0 -0.21" size="0.035" mass="1.5"/>
        <body name="fl_shank" pos="0 0 -0.22">
          <joint name="fl_knee" axis="0 -1 0" range="-0.05 1.8" armature="0.05"/>
          <geom name="fl_shank" type="capsule" fromto="0 0 -0.01 0 0 -0.20" size="0.025" mass="0.8"/>
          <body name="fl_foot" pos="0 0 -0.22">
            <geom name="fl_foot" type="sphere" size="0.03" mass="0.2" rgba="0.2 0.2 0.2 1"/>
            <site name="fl_foot_sole" type="sphere" size="0.036"/>
          </body>
        </body>
      </body>
      <body name="fr_thigh" pos="0.11 -0.09 -0.06">
        <joint name="fr_hip_pitch" axis="0 -1 0" range="-0.8 0.8"/>
        <joint name="fr_hip_roll" axis="-1 0 0" range="-0.25 0.5" damping="1.6"/>
        <geom name="fr_thigh" type="capsule" fromto="0 0 0 0 0 -0.21" size="0.035" mass="1.5"/>
        <body name="fr_shank" pos="0 0 -0.22">
          <joint name="fr_knee" axis="0 -1 0" range="-0.05 1.8" armature="0.05"/>
          <geom name="fr_shank" type="capsule" fromto="0 0 -0.01 0 0 -0.20" size="0.025" mass="0.8"/>
          <body name="fr_foot" pos="0 0 -0.22">
            <geom name="fr_foot" type="sphere" size="0.03" mass="0.2" rgba="0.2 0.2 0.2 1"/>
            <site name="fr_foot_sole" type="sphere" size="0.036"/>
          </body>
        </body>
      </body>

      <body name="rear" pos="-0.16 0 0">
        <joint name="spine" axis="0 -1 0" range="-0.35 0.35" damping="3.2"/>
        <geom name="rear" type="box" pos="-0.16 0 0" size="0.16 0.11 0.065" mass="9"/>
        <body name="rl_thigh" pos="-0.21 0.09 -0.06">
          <joint name="rl_hip_pitch" axis="0 -1 0" range="-0.8 0.8"/>
          <joint name="rl_hip_roll" axis="1 0 0" range="-0.25 0.5" damping="1.6"/>
          <geom name="rl_thigh" type="capsule" fromto="0 0 0 0 0 -0.21" size="0.035" mass="1.5"/>
          <body name="rl_shank" pos="0 0 -0.22">
            <joint name="rl_knee" axis="0 1 0" range="-0.05 1.8" armature="0.05"/>
            <geom name="rl_shank" type="capsule" fromto="0 0 -0.01 0 0 -0.20" size="0.025" mass="0.8"/>
            <body name="rl_foot" pos="0 0 -0.22">
              <geom name="rl_foot" type="sphere" size="0.03" mass="0.2" rgba="0.2 0.2 0.2 1"/>
              <site name="rl_foot_sole" type="sphere" size="0.036"/>
            </body>
          </body>
        </body>
        <body name="rr_thigh" pos="-0.21 -0.09 -0.06">
          <joint name="rr_hip_pitch" axis="0 -1 0" range="-0.8 0.8"/>
          <joint name="rr_hip_roll" axis="-1 0 0" range="-0.25 0.5" damping="1.6"/>
          <geom name="rr_thigh" type="capsule" fromto="0 0 0 0 0 -0.21" size="0.035" mass="1.5"/>
          <body name="rr_shank" pos="0 0 -0.22">
            <joint name="rr_knee" axis="0 1 0" range="-0.05 1.8" armature="0.05"/>
            <geom name="rr_shank" type="capsule" fromto="0 0 -0.01 0 0 -0.20" size="0.025" mass="0.8"/>
            <body name="rr_foot" pos="0 0 -0.22">
              <geom name="rr_foot" type="sphere" size="0.03" mass="0.2" rgba="0.2 0.2 0.2 1"/>
              <site name="rr_foot_sole" type="sphere" size="0.036"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Every contact the character can make (see the header). -->
  <contact>
    <pair geom1="floor" geom2="chest"/>
    <pair geom1="floor" geom2="neck"/>
    <pair geom1="floor" geom2="head"/>
    <pair geom1="floor" geom2="fl_thigh"/>
    <pair geom1="floor" geom2="fl_shank"/>
    <pair geom1="floor" geom2="fl_foot"/>
    <pair geom1="floor" geom2="fr_thigh"/>
    <pair geom1="floor" geom2="fr_shank"/>
    <pair geom1="floor" geom2="fr_foot"/>
    <pair geom1="floor" geom2="rear"/>
    <pair geom1="floor" geom2="rl_thigh"/>
    <pair geom1="floor" geom2="rl_shank"/>
    <pair geom1="floor" geom2="rl_foot"/>
    <pair geom1="floor" geom2="rr_thigh"/>
    <pair geom1="floor" geom2="rr_shank"/>
    <pair geom1="floor" geom2="rr_foot"/>
    <pair geom1="fl_shank" geom2="fr_shank"/>
    <pair geom1="fl_shank" geom2="fr_foot"/>
    <pair geom1="fl_shank" geom2="rl_shank"/>
    <pair geom1="fl_shank" geom2="rl_foot"/>
    <pair geom1="fl_shank" geom2="rr_shank"/>
    <pair geom1="fl_shank" geom2="rr_foot"/>
    <pair geom1="fl_foot" geom2="fr_shank"/>
    <pair geom1="fl_foot" geom2="fr_foot"/>
    <pair geom1="fl_foot" geom2="rl_shank"/>
    <pair geom1="fl_foot" geom2="rl_foot"/>
    <pair geom1="fl_foot" geom2="rr_shank"/>
    <pair geom1="fl_foot" geom2="rr_foot"/>
    <pair geom1="fr_shank" geom2="rl_shank"/>
    <pair geom1="fr_shank" geom2="rl_foot"/>
    <pair geom1="fr_shank" geom2="rr_shank"/>
    <pair geom1="fr_shank" geom2="rr_foot"/>
    <pair geom1="fr_foot" geom2="rl_shank"/>
    <pair geom1="fr_foot" geom2="rl_foot"/>
    <pair geom1="fr_foot" geom2="rr_shank"/>
    <pair geom1="fr_foot" geom2="rr_foot"/>
    <pair geom1="rl_shank" geom2="rr_shank"/>
    <pair geom1="rl_shank" geom2="rr_foot"/>
    <pair geom1="rl_foot" geom2="rr_shank"/>
    <pair geom1="rl_foot" geom2="rr_foot"/>
  </contact>

  <actuator>
    <position name="fl_hip_pitch" joint="fl_hip_pitch" ctrlrange="-0.8 0.8" kp="200" kv="5" forcerange="-60 60"/>
    <position name="fl_hip_roll" joint="fl_hip_roll" ctrlrange="-0.25 0.5" kp="150" kv="6" forcerange="-40 40"/>
    <position name="fl_knee" joint="fl_knee" ctrlrange="-0.05 1.8" kp="200" kv="1.2" forcerange="-60 60"/>
    <position name="fr_hip_pitch" joint="fr_hip_pitch" ctrlrange="-0.8 0.8" kp="200" kv="5" forcerange="-60 60"/>
    <position name="fr_hip_roll" joint="fr_hip_roll" ctrlrange="-0.25 0.5" kp="150" kv="6" forcerange="-40 40"/>
    <position name="fr_knee" joint="fr_knee" ctrlrange="-0.05 1.8" kp="200" kv="1.2" forcerange="-60 60"/>
    <position name="rl_hip_pitch" joint="rl_hip_pitch" ctrlrange="-0.8 0.8" kp="200" kv="5" forcerange="-60 60"/>
    <position name="rl_hip_roll" joint="rl_hip_roll" ctrlrange="-0.25 0.5" kp="150" kv="6" forcerange="-40 40"/>
    <position name="rl_knee" joint="rl_knee" ctrlrange="-0.05 1.8" kp="200" kv="1.2" forcerange="-60 60"/>
    <position name="rr_hip_pitch" joint="rr_hip_pitch" ctrlrange="-0.8 0.8" kp="200" kv="5" forcerange="-60 60"/>
    <position name="rr_hip_roll" joint="rr_hip_roll" ctrlrange="-0.25 0.5" kp="150" kv="6" forcerange="-40 40"/>
    <position name="rr_knee" joint="rr_knee" ctrlrange="-0.05 1.8" kp="200" kv="1.2" forcerange="-60 60"/>
    <position name="spine" joint="spine" ctrlrange="-0.35 0.35" kp="400" kv="20" forcerange="-80 80"/>
  </actuator>

  <sensor>
    <velocimeter name="head_vel" site="head_site"/>
    <jointpos name="q_fl_hip_pitch" joint="fl_hip_pitch"/>
    <jointpos name="q_fl_hip_roll" joint="fl_hip_roll"/>
    <jointpos name="q_fl_knee" joint="fl_knee"/>
    <jointpos name="q_fr_hip_pitch" joint="fr_hip_pitch"/>
    <jointpos name="q_fr_hip_roll" joint="fr_hip_roll"/>
    <jointpos name="q_fr_knee" joint="fr_knee"/>
    <jointpos name="q_rl_hip_pitch" joint="rl_hip_pitch"/>
    <jointpos name="q_rl_hip_roll" joint="rl_hip_roll"/>
    <jointpos name="q_rl_knee" joint="rl_knee"/>
    <jointpos name="q_rr_hip_pitch" joint="rr_hip_pitch"/>
    <jointpos name="q_rr_hip_roll" joint="rr_hip_roll"/>
    <jointpos name="q_rr_knee" joint="rr_knee"/>
    <jointpos name="q_spine" joint="spine"/>
    <touch name="touch_fl_foot" site="fl_foot_sole"/>
    <touch name="touch_fr_foot" site="fr_foot_sole"/>
    <touch name="touch_rl_foot" site="rl_foot_sole"/>
    <touch name="touch_rr_foot" site="rr_foot_sole"/>
    <contact name="floor_chest" body1="chest" geom2="floor" data="found" num="1"/>
    <contact name="floor_head" body1="head" geom2="floor" data="found" num="1"/>
    <contact name="floor_rear" body1="rear" geom2="floor" data="found" num="1"/>
    <contact name="floor_fl_thigh" body1="fl_thigh" geom2="floor" data="found" num="1"/>
    <contact name="floor_fl_shank" body1="fl_shank" geom2="floor" data="found" num="1"/>
    <contact name="floor_fr_thigh" body1="fr_thigh" geom2="floor" data="found" num="1"/>
    <contact name="floor_fr_shank" body1="fr_shank" geom2="floor" data="found" num="1"/>
    <contact name="floor_rl_thigh" body1="rl_thigh" geom2="floor" data="found" num="1"/>
    <contact name="floor_rl_shank" body1="rl_shank" geom2="floor" data="found" num="1"/>
    <contact name="floor_rr_thigh" body1="rr_thigh" geom2="floor" data="found" num="1"/>
    <contact name="floor_rr_shank" body1="rr_shank" geom2="floor" data="found" num="1"/>
  </sensor>
</mujoco>
