<!-- One-legged hopper (Gymnasium's Hopper, the model of Hopper-v5), written for ctxrl from the
     published facts of Gymnasium's hopper asset (docs/environments.md, "Hopper"): walker2d.xml's
     torso, root joints and one leg of thigh and leg, with a longer foot (half-length 0.195 m,
     reaching 0.13 m behind the ankle and 0.26 m in front of it). Root joints rootx, rootz
     (slides; rootz's reference 1.25, so qpos[1] is the torso's height) and rooty (hinge), none
     damped or with armature; the three leg hinges about -y are limited, with damping 1 and
     armature 1 (Gymnasium's values, ten to a hundred times walker2d's). Three motors of gear 200.
     Masses from the geoms at the default density 1000. Every geom collides with every other one
     that is not its parent or child (contype = conaffinity = 1), frictionless against each other
     (condim 1), with Gymnasium's soft contacts (solref 0.02 1, solimp 0.8 0.8 0.01, margin
     0.001); the floor has condim 3. Friction 0.9, the foot 2.0. RK4 at 0.002 s. Gymnasium's
     motor default ctrlrange -0.4 0.4 is overridden by every motor there, so it is written here
     as the -1 1 that applies. The gravity and actuator strength contexts are edits of the
     compiled model. -->
<mujoco model="hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>

  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="1" condim="1" contype="1" margin="0.001" solimp="0.8 0.8 0.01"
          solref="0.02 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </default>

  <worldbody>
    <light name="light" pos="0 0 1.3" dir="0 0 -1.3" directional="true"/>
    <geom name="floor" type="plane" conaffinity="1" condim="3" pos="0 0 0" size="20 20 0.125"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 -1.25" limited="false" armature="0"
             damping="0" stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 -1.25" ref="1.25" limited="false"
             armature="0" damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 0" limited="false" armature="0"
             damping="0" stiffness="0"/>
      <geom name="torso_geom" type="capsule" size="0.05 0.2" friction="0.9"/>
      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" pos="0 0 -0.225" size="0.05 0.225"
              friction="0.9"/>
        <body name="leg" pos="0 0 -0.7">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_geom" type="capsule" size="0.04 0.25" friction="0.9"/>
          <body name="foot" pos="0.13 0 -0.35">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="-0.13 0 0.1" range="-45 45"/>
            <geom name="foot_geom" type="capsule" pos="-0.065 0 0.1"
                  quat="0.70710678118654757 0 -0.70710678118654746 0" size="0.06 0.195"
                  friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh" joint="thigh_joint"/>
    <motor name="leg" joint="leg_joint"/>
    <motor name="foot" joint="foot_joint"/>
  </actuator>
</mujoco>
