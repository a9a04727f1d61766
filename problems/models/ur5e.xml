<!-- Universal Robots UR5e, 6 dof, torque-controlled, from MuJoCo Menagerie:
     repository google-deepmind/mujoco_menagerie, file
     universal_robots_ur5e/ur5e.xml (commit 832d908f4acb54a3ea9d82eebe439c3fa8c3e4b8).

     Transcribed unchanged: every body's pos/quat (base to wrist_3_link), every
     inertial (mass, pos, diaginertia, and wrist_3_link's quat: Menagerie's own
     inertial spec), the joint axes and ranges (+-6.28319 rad, the elbow
     +-3.1415), and the armature of Menagerie's class "ur5e", 0.1 on every
     joint. That file sets no joint damping or friction, so neither does this
     one. (An earlier version of it had damping 200 and 15 in classes "size3"
     and "size1", tuned to its position servos, which were then replaced.)
     The site "ee" is Menagerie's "attachment_site" on wrist_3_link, the tool
     flange: pos and quat unchanged.

     Changed for a torque-controlled arm: Menagerie drives each joint with a
     position servo (<general> with biastype="affine") whose forcerange is the
     torque limit; here each joint has a plain motor, gear 1, with that limit
     as its ctrlrange: 150 N m on joints 1-3 (class "size3"), 28 N m on joints
     4-6 (class "size1"). Menagerie's implicitfast integrator (newer than
     MuJoCo 2.2.2) and default 2 ms timestep become Euler at 1 ms, as in the
     other models here (the plant runs at 1 kHz).

     Geometry: Menagerie's collision geoms (capsules, and a cylinder at the
     flange), unchanged, plus a cylinder for the base, which has visual meshes
     only there; no meshes. They carry no mass (every body has an inertial). -->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>

  <default>
    <joint type="hinge" axis="0 1 0" limited="true" armature="0.1" range="-6.28319 6.28319"/>
    <!-- Links touch the floor but not each other (neighbouring capsules overlap). -->
    <geom type="capsule" rgba="0.49 0.678 0.8 1" contype="0" conaffinity="1"/>
    <motor ctrllimited="true" gear="1"/>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.9 0.9 0.9 1" contype="1" conaffinity="1"/>
    <body name="base" quat="0 0 0 -1">
      <inertial mass="4.0" pos="0 0 0" diaginertia="0.00443333156 0.00443333156 0.0072"/>
      <geom type="cylinder" size="0.075 0.045" pos="0 0 0.045" rgba="0.3 0.3 0.3 1"/>
      <body name="shoulder_link" pos="0 0 0.163">
        <inertial mass="3.7" pos="0 0 0" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan_joint" axis="0 0 1"/>
        <geom size="0.06 0.06" pos="0 0 -0.04"/>
        <body name="upper_arm_link" pos="0 0.138 0" quat="1 0 1 0">
          <inertial mass="8.393" pos="0 0 0.2125" diaginertia="0.133886 0.133886 0.0151074"/>
          <joint name="shoulder_lift_joint"/>
          <geom pos="0 -0.04 0" quat="1 1 0 0" size="0.06 0.06"/>
          <geom size="0.05 0.2" pos="0 0 0.2"/>
          <body name="forearm_link" pos="0 -0.131 0.425">
            <inertial mass="2.275" pos="0 0 0.196" diaginertia="0.0311796 0.0311796 0.004095"/>
            <joint name="elbow_joint" range="-3.1415 3.1415"/>
            <geom pos="0 0.08 0" quat="1 1 0 0" size="0.055 0.06"/>
            <geom size="0.038 0.19" pos="0 0 0.2"/>
            <body name="wrist_1_link" pos="0 0 0.392" quat="1 0 1 0">
              <inertial mass="1.219" pos="0 0.127 0" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="wrist_1_joint"/>
              <geom pos="0 0.05 0" quat="1 1 0 0" size="0.04 0.07"/>
              <body name="wrist_2_link" pos="0 0.127 0">
                <inertial mass="1.219" pos="0 0 0.1" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_2_joint" axis="0 0 1"/>
                <geom size="0.04 0.06" pos="0 0 0.04"/>
                <geom pos="0 0.02 0.1" quat="1 1 0 0" size="0.04 0.04"/>
                <body name="wrist_3_link" pos="0 0 0.1">
                  <inertial mass="0.1889" pos="0 0.0771683 0" quat="1 0 0 1"
                            diaginertia="0.000132134 9.90863e-05 9.90863e-05"/>
                  <joint name="wrist_3_joint"/>
                  <geom type="cylinder" pos="0 0.08 0" quat="1 1 0 0" size="0.04 0.02"/>
                  <site name="ee" pos="0 0.1 0" quat="-1 1 0 0" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder_pan" joint="shoulder_pan_joint" ctrlrange="-150 150"/>
    <motor name="shoulder_lift" joint="shoulder_lift_joint" ctrlrange="-150 150"/>
    <motor name="elbow" joint="elbow_joint" ctrlrange="-150 150"/>
    <motor name="wrist_1" joint="wrist_1_joint" ctrlrange="-28 28"/>
    <motor name="wrist_2" joint="wrist_2_joint" ctrlrange="-28 28"/>
    <motor name="wrist_3" joint="wrist_3_joint" ctrlrange="-28 28"/>
  </actuator>
</mujoco>
