<!-- Two-link planar reacher, written for ctxrl from the published facts of dm_control's suite
     reacher (docs/environments.md). An arm hinged at the origin about z (joint "shoulder",
     unlimited) carries a hand (joint "wrist", limited to +-160 degrees) that ends in a finger
     sphere; both links are capsules of radius 0.01 m along x (arm 0.12 m, hand 0.1 m), the
     hand's and the finger's bodies sit 0.12 m along their parent's x axis. Joint damping 0.01,
     two motors of gear 0.05. Euler at 0.02 s, contacts disabled, so the ground and the root
     cylinder are decoration. Masses come from the geoms at the default density (1000 kg/m^3).

     The target differs from dm_control's: there it is a world geom whose position the task
     rewrites in the compiled model each episode. Here the model is shared by every episode of a
     context and never edited after compiling, so the target is the geom of a mocap body: the
     episode's target position is state (mjData.mocap_pos), drawn by the task at reset. Its
     radius is the task variant's (0.05 m easy, 0.015 m hard), written into this document before
     compiling.

     The length context L scales the arm geom's fromto end x (0.12 -> 0.12 L), the hand body's
     pos x (0.12 -> 0.12 L), the hand geom's fromto end x (0.1 -> 0.1 L) and the finger body's
     pos x (0.12 -> 0.12 L), then recompiles; radii and the target are not scaled. -->
<mujoco model="reacher">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.02">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" damping="0.01"/>
    <motor gear="0.05" ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <light name="light" pos="0 0 1"/>
    <geom name="ground" type="plane" pos="0 0 0" size="0.3 0.3 10"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011"/>

    <body name="arm" pos="0 0 0.01">
      <geom name="arm" type="capsule" fromto="0 0 0 0.12 0 0" size="0.01"/>
      <joint name="shoulder"/>
      <body name="hand" pos="0.12 0 0">
        <geom name="hand" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01"/>
        <joint name="wrist" limited="true" range="-160 160"/>
        <body name="finger" pos="0.12 0 0">
          <geom name="finger" type="sphere" size="0.01"/>
        </body>
      </body>
    </body>

    <body name="target" pos="0 0 0.01" mocap="true">
      <geom name="target" type="sphere" size="0.05"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="wrist" joint="wrist"/>
  </actuator>
</mujoco>
