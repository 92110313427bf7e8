<!-- Example D's arm as MuJoCo sees it: the physical parameters of models.two_link's
     ARM_PARAMETERS (links of 1 m and 1 kg, centres of mass at mid-length, thin-rod inertia
     1/12 kg m^2 about the joint axis, viscous friction 0.5 N m s/rad at each joint), in the
     vertical x-z plane. Joint angles as in models.two_link: q1 from the horizontal, q2
     relative to link 1, positive up (the hinge axes point along -y). The payload is a point
     mass at the tip of link 2, 0 kg until a parameter event (mass.payload) sets it. -->
<mujoco model="two_link">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.00025" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="link1">
      <joint name="shoulder" type="hinge" axis="0 -1 0" damping="0.5"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1e-6 0.08333333333333333 0.08333333333333333"/>
      <geom type="capsule" fromto="0 0 0 1 0 0" size="0.04" mass="0"/>
      <body name="link2" pos="1 0 0">
        <joint name="elbow" type="hinge" axis="0 -1 0" damping="0.5"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="1e-6 0.08333333333333333 0.08333333333333333"/>
        <geom type="capsule" fromto="0 0 0 1 0 0" size="0.03" mass="0"/>
        <body name="payload" pos="1 0 0">
          <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_motor" joint="shoulder" gear="1"/>
    <motor name="elbow_motor" joint="elbow" gear="1"/>
  </actuator>
</mujoco>
