<!-- Ball in cup (catch), written for ctxrl from the published facts of dm_control's suite
     ball_in_cup (docs/environments.md). A cup (five capsules of radius 0.008 m forming
     a 0.1 m wide, 0.1 m deep cup in the x-z plane) hangs at z = 0.6 m on two slide joints
     (x, z; damping 3, stiffness 20) driven by motors of gear 5. A ball (sphere, radius
     0.025 m) on two slide joints (x, z) is tied to the cup's bottom by a string: a spatial
     tendon between the ball's centre and the site 0.108 m below the cup's origin, limited to
     lengths [0, 0.3] m. No <option>: MuJoCo's defaults apply (Euler, timestep 0.002 s).
     Masses come from the geoms at the default density (1000 kg/m^3).
     The distance context rewrites the tendon range to "0 d" and the ball body's z to
     0.2 + (0.3 - d), then recompiles; the gravity context edits the compiled model. -->
<mujoco model="ball_in_cup">
  <compiler angle="radian" inertiafromgeom="true"/>

  <default>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="5"/>
    <default class="cup">
      <joint type="slide" damping="3" stiffness="20"/>
      <geom type="capsule" size="0.008"/>
    </default>
  </default>

  <worldbody>
    <light name="light" pos="0 0 2" dir="0 0 -1"/>
    <geom name="ground" type="plane" pos="0 0 0" size="0.6 0.2 10"/>

    <body name="cup" pos="0 0 0.6" childclass="cup">
      <joint name="cup_x" axis="1 0 0"/>
      <joint name="cup_z" axis="0 0 1"/>
      <geom name="cup_part_0" fromto="-0.05 0 0 -0.05 0 -0.075"/>
      <geom name="cup_part_1" fromto="-0.05 0 -0.075 -0.025 0 -0.1"/>
      <geom name="cup_part_2" fromto="-0.025 0 -0.1 0.025 0 -0.1"/>
      <geom name="cup_part_3" fromto="0.025 0 -0.1 0.05 0 -0.075"/>
      <geom name="cup_part_4" fromto="0.05 0 -0.075 0.05 0 0"/>
      <site name="cup" pos="0 0 -0.108" size="0.005"/>
      <site name="target" type="box" pos="0 0 -0.05" size="0.05 0.006 0.05" group="4"/>
    </body>

    <body name="ball" pos="0 0 0.2">
      <joint name="ball_x" type="slide" axis="1 0 0"/>
      <joint name="ball_z" type="slide" axis="0 0 1"/>
      <geom name="ball" type="sphere" size="0.025"/>
      <site name="ball" size="0.005"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="x" joint="cup_x"/>
    <motor name="z" joint="cup_z"/>
  </actuator>

  <tendon>
    <spatial name="string" limited="true" range="0 0.3" width="0.001">
      <site site="ball"/>
      <site site="cup"/>
    </spatial>
  </tendon>
</mujoco>
