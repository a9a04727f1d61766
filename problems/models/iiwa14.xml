<!-- KUKA LBR iiwa 14 R820, written from ../shared/reference/iiwa14.md.
     Primitive geoms only; inertials are the reference's (principal axes aligned
     with the body frames). Joint ranges and torque limits are KUKA's data sheet.
     The end-effector site "ee" is the paper's tracked "contact" frame, on
     link7 at (0, 0, 0.04) as in the authors' URDF (iiwa14_authors.xml). The
     site "tool_tip", 0.045 m beyond the flange (0.09 m from link7's origin),
     is the point this suite tracked before: load with ee_site = "tool_tip"
     for that variant. The site "elbow" is on joint 4's axis, at link4's
     origin, for terms on a second point of the arm. No armature or damping:
     the reference gives none, and the paper's OCP is free-space rigid-body
     dynamics. -->
<mujoco model="iiwa14">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>

  <default>
    <joint type="hinge" axis="0 0 1" limited="true"/>
    <!-- Links touch the floor but not each other (neighbouring capsules overlap). -->
    <geom type="capsule" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="1"/>
    <motor ctrllimited="true" gear="1"/>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.9 0.9 0.9 1" contype="1" conaffinity="1"/>
    <body name="base" pos="0 0 0">
      <inertial pos="-0.1 0 0.07" mass="5.0" diaginertia="0.05 0.06 0.03"/>
      <geom type="cylinder" size="0.1 0.075" pos="0 0 0.075" rgba="0.3 0.3 0.3 1"/>
      <body name="link1" pos="0 0 0.1575">
        <inertial pos="0 -0.03 0.12" mass="5.76" diaginertia="0.0333 0.033 0.0123"/>
        <joint name="joint1" range="-2.96706 2.96706"/>
        <geom size="0.07" fromto="0 0 0.03 0 0 0.2"/>
        <body name="link2" pos="0 0 0.2025" quat="0 0 1 1">
          <inertial pos="0.0003 0.059 0.042" mass="6.35" diaginertia="0.0305 0.0304 0.011"/>
          <joint name="joint2" range="-2.0944 2.0944"/>
          <geom size="0.07" fromto="0 0 0 0 0.2045 0"/>
          <body name="link3" pos="0 0.2045 0" quat="0 0 1 1">
            <inertial pos="0 0.03 0.13" mass="3.5" diaginertia="0.025 0.0238 0.0076"/>
            <joint name="joint3" range="-2.96706 2.96706"/>
            <geom size="0.06" fromto="0 0 0.03 0 0 0.2155"/>
            <body name="link4" pos="0 0 0.2155" quat="1 1 0 0">
              <inertial pos="0 0.067 0.034" mass="3.5" diaginertia="0.017 0.0164 0.006"/>
              <joint name="joint4" range="-2.0944 2.0944"/>
              <geom size="0.06" fromto="0 0 0 0 0.1845 0"/>
              <site name="elbow" pos="0 0 0" size="0.01"/>
              <body name="link5" pos="0 0.1845 0" quat="0 0 1 1">
                <inertial pos="0.0001 0.021 0.076" mass="3.5" diaginertia="0.01 0.0087 0.00449"/>
                <joint name="joint5" range="-2.96706 2.96706"/>
                <geom size="0.05" fromto="0 0 0.03 0 0 0.2155"/>
                <body name="link6" pos="0 0 0.2155" quat="1 1 0 0">
                  <inertial pos="0 0.0006 0.0004" mass="1.8" diaginertia="0.0049 0.0047 0.0036"/>
                  <joint name="joint6" range="-2.0944 2.0944"/>
                  <geom size="0.05" fromto="0 0 0 0 0.081 0"/>
                  <body name="link7" pos="0 0.081 0" quat="0 0 1 1">
                    <inertial pos="0 0 0.02" mass="1.2" diaginertia="0.001 0.001 0.001"/>
                    <joint name="joint7" range="-3.05433 3.05433"/>
                    <geom type="cylinder" size="0.04 0.0225" pos="0 0 0.0225"/>
                    <geom size="0.01" fromto="0 0 0.045 0 0 0.09" rgba="0.2 0.2 0.8 1"/>
                    <site name="ee" pos="0 0 0.04" size="0.01"/>
                    <site name="tool_tip" pos="0 0 0.09" size="0.01"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="motor1" joint="joint1" ctrlrange="-320 320"/>
    <motor name="motor2" joint="joint2" ctrlrange="-320 320"/>
    <motor name="motor3" joint="joint3" ctrlrange="-176 176"/>
    <motor name="motor4" joint="joint4" ctrlrange="-176 176"/>
    <motor name="motor5" joint="joint5" ctrlrange="-110 110"/>
    <motor name="motor6" joint="joint6" ctrlrange="-40 40"/>
    <motor name="motor7" joint="joint7" ctrlrange="-40 40"/>
  </actuator>
</mujoco>
