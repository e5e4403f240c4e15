<!-- Cart-pole (balance), written for ctxrl from the published facts of dm_control's suite
     cartpole (docs/environments.md). A cart (box, 1 kg) slides along x on a limited
     rail; a pole (capsule from the cart's origin straight up, radius 0.045 m, 0.1 kg) hinges
     on the cart about y; a motor with gear 10 pushes the cart. RK4 at 0.01 s, no contacts.
     The pole-length context rewrites the pole geom's `fromto` to "0 0 0 0 0 2*length" and
     recompiles, so the pole's inertia follows its length at constant mass. -->
<mujoco model="cartpole">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4">
    <flag contact="disable" energy="enable"/>
  </option>

  <default>
    <default class="pole">
      <joint type="hinge" axis="0 1 0" damping="2e-6"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.045" mass="0.1"/>
    </default>
  </default>

  <worldbody>
    <light name="light" pos="0 0 6"/>
    <geom name="floor" type="plane" pos="0 0 -0.05" size="4 4 0.2"/>
    <geom name="rail1" type="capsule" pos="0 0.07 1" zaxis="1 0 0" size="0.02 2"/>
    <geom name="rail2" type="capsule" pos="0 -0.07 1" zaxis="1 0 0" size="0.02 2"/>
    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1.8 1.8"
             damping="5e-4"/>
      <geom name="cart" type="box" size="0.2 0.15 0.1" mass="1"/>
      <body name="pole_1" childclass="pole">
        <joint name="hinge_1"/>
        <geom name="pole_1" fromto="0 0 0 0 0 1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="slide" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
