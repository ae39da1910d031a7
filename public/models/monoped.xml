<!--
  evogait monoped (paper section 4.1): a relatively heavy head, a leg tiltable in two
  directions (2-DOF hip: pitch and roll) and a powerful extendable piston (slide joint) with a
  frictional foot, for hopping.

  Scale: adult-human / pogo-robot scale, 25 kg in all. The head (r = 0.14 m, 20 kg) stands
  for a lumped upper body and is the same head as the biped's. The piston force limit of
  750 N is about 3 times the body weight (245 N), the peak ground force of a vigorous human
  jump; with the passive damping of 150 N s/m (a hydraulic piston's flow loss) a plain
  compress-and-extend lifts the foot about 0.19 m. Hip torques are capped at 100 N m.
  The foot is a rubber disc (r = 0.07 m) on which the monoped can also stand still.

  Conventions used by the code: z up, walk direction +x, root body with a freejoint,
  floor geom "floor", head body "head" with site "head_site" and velocimeter "head_vel",
  one jointpos sensor q_<joint> per actuated joint (actuator order), touch_<foot> on a site
  <foot>_sole covering the sole, and floor_<body> contact sensors for every non-foot body.
  Only the floor collides with the character (no self-collision: the piston and sleeve are
  coaxial and the leg cannot reach the head).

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
  - memory 128K: maxuse_arena is 17 KB under random control and 26 KB with every geom
    touching the floor at once (the most contacts this geometry allows).
-->
<mujoco model="monoped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 -9.81"/>
  <size memory="128K"/>

  <default>
    <geom contype="0" conaffinity="0" friction="1 0.005 0.0001" rgba="0.75 0.6 0.45 1"/>
    <joint armature="0.02" damping="4"/>
    <site group="3" rgba="0.2 0.8 0.2 0.3"/>
  </default>

  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>

    <!-- Standing height: foot sole on the floor with the piston at mid-stroke (qpos0). -->
    <body name="head" pos="0 0 0.805">
      <freejoint name="root"/>
      <geom name="head" type="sphere" size="0.14" mass="20" rgba="0.9 0.7 0.3 1"/>
      <site name="head_site" size="0.02"/>

      <body name="leg" pos="0 0 -0.14">
        <joint name="hip_pitch" type="hinge" axis="0 -1 0" range="-0.7 0.7"/>
        <joint name="hip_roll" type="hinge" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="sleeve" type="capsule" fromto="0 0 -0.03 0 0 -0.40" size="0.045" mass="3"/>

        <body name="piston" pos="0 0 -0.40">
          <!-- positive = extension (the foot moves away from the hip) -->
          <joint name="piston" type="slide" axis="0 0 -1" range="-0.12 0.12" armature="1" damping="150"/>
          <geom name="rod" type="capsule" fromto="0 0 0.12 0 0 -0.22" size="0.025" mass="1.5" rgba="0.6 0.6 0.65 1"/>

          <body name="foot" pos="0 0 -0.25">
            <geom name="foot" type="cylinder" size="0.07 0.015" mass="0.5" friction="1.2 0.01 0.0001" rgba="0.2 0.2 0.2 1"/>
            <site name="foot_sole" type="cylinder" pos="0 0 -0.015" size="0.075 0.012"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Every contact the character can make (see the header). -->
  <contact>
    <pair geom1="floor" geom2="head"/>
    <pair geom1="floor" geom2="sleeve"/>
    <pair geom1="floor" geom2="rod"/>
    <pair geom1="floor" geom2="foot" friction="1.2 1.2 0.01 0.0001 0.0001"/>
  </contact>

  <actuator>
    <position name="hip_pitch" joint="hip_pitch" ctrlrange="-0.7 0.7" kp="400" kv="20" forcerange="-100 100"/>
    <position name="hip_roll" joint="hip_roll" ctrlrange="-0.5 0.5" kp="400" kv="20" forcerange="-100 100"/>
    <position name="piston" joint="piston" ctrlrange="-0.12 0.12" kp="20000" forcerange="-750 750"/>
  </actuator>

  <sensor>
    <velocimeter name="head_vel" site="head_site"/>
    <jointpos name="q_hip_pitch" joint="hip_pitch"/>
    <jointpos name="q_hip_roll" joint="hip_roll"/>
    <jointpos name="q_piston" joint="piston"/>
    <touch name="touch_foot" site="foot_sole"/>
    <contact name="floor_head" body1="head" geom2="floor" data="found" num="1"/>
    <contact name="floor_leg" body1="leg" geom2="floor" data="found" num="1"/>
    <contact name="floor_piston" body1="piston" geom2="floor" data="found" num="1"/>
  </sensor>
</mujoco>
