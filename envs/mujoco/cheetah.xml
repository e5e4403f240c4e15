<!-- Planar half-cheetah (run), written for ctxrl from the published facts of dm_control's suite
     cheetah (docs/environments.md). A capsule torso (1 m long, radius 0.046 m) with a head
     capsule starts 0.7 m above the floor and moves in the x-z plane through the root joints
     rootx, rootz (slides) and rooty (hinge), which have no damping, armature or stiffness. Two
     legs hang from the torso's ends (hips at x = -0.5 and +0.5 m): thigh, shin and foot, each a
     capsule of radius 0.046 m on a limited hinge about y with armature 0.1 and its own
     stiffness (spring reference 0) and damping. Six motors, gears 120 / 90 / 60 (back thigh,
     shin, foot) and 90 / 60 / 30 (front). Every geom collides with the floor and with the
     geoms of non-adjacent bodies (friction 0.4 against 1 for the floor: MuJoCo uses the
     larger). The compiler derives the masses from the geoms and then scales them (and the
     inertias) so that the cheetah weighs 14 kg. Euler at 0.01 s.

     The length context L scales, for the six leg geoms, pos x and z and the half-length
     (size[1]), and for the bodies bshin, bfoot, fshin and ffoot, pos x and z; then the model is
     recompiled (envs/mujoco/cheetah.h). Radii, orientations, the hips, the torso, the head and
     the torso's starting height are not scaled. The fthigh range really ends at 0.4 degrees. -->
<mujoco model="cheetah">
  <compiler angle="degree" settotalmass="14"/>
  <option timestep="0.01"/>

  <default>
    <default class="cheetah">
      <joint limited="true" damping="0.01" armature="0.1" stiffness="8" type="hinge"
             axis="0 1 0"/>
      <geom contype="1" conaffinity="1" condim="3" friction="0.4 0.1 0.1"/>
    </default>
    <default class="free">
      <joint limited="false" damping="0" armature="0" stiffness="0"/>
    </default>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <geom name="ground" type="plane" conaffinity="1" pos="98 0 0" size="100 0.8 0.5"/>
    <body name="torso" pos="0 0 0.7" childclass="cheetah">
      <light name="light" pos="0 0 2" mode="trackcom"/>
      <joint name="rootx" type="slide" axis="1 0 0" class="free"/>
      <joint name="rootz" type="slide" axis="0 0 1" class="free"/>
      <joint name="rooty" type="hinge" axis="0 1 0" class="free"/>
      <geom name="torso" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.046"/>
      <geom name="head" type="capsule" pos="0.6 0 0.1" euler="0 50 0" size="0.046 0.15"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" range="-30 60" stiffness="240" damping="6"/>
        <geom name="bthigh" type="capsule" pos="0.1 0 -0.13" euler="0 -218 0"
              size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" range="-50 50" stiffness="180" damping="4.5"/>
          <geom name="bshin" type="capsule" pos="-0.14 0 -0.07" euler="0 -116 0"
                size="0.046 0.15"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" range="-230 50" stiffness="120" damping="3"/>
            <geom name="bfoot" type="capsule" pos="0.03 0 -0.097" euler="0 -15 0"
                  size="0.046 0.094"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" range="-57 0.4" stiffness="180" damping="4.5"/>
        <geom name="fthigh" type="capsule" pos="-0.07 0 -0.12" euler="0 30 0"
              size="0.046 0.133"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" range="-70 50" stiffness="120" damping="3"/>
          <geom name="fshin" type="capsule" pos="0.065 0 -0.09" euler="0 -34 0"
                size="0.046 0.106"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" range="-28 28" stiffness="60" damping="1.5"/>
            <geom name="ffoot" type="capsule" pos="0.045 0 -0.07" euler="0 -34 0"
                  size="0.046 0.07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <sensor>
    <subtreelinvel name="torso_subtreelinvel" body="torso"/>
  </sensor>

  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="90"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
