<!-- Franka Emika Panda, 7 dof, torque-controlled, from MuJoCo Menagerie:
     repository google-deepmind/mujoco_menagerie, file
     franka_emika_panda/panda.xml (commit 1b428b08bb26ca6024e7b21e8ff21a59f847eb87).

     Transcribed unchanged: every body's pos/quat (link0 to link7), every
     inertial (mass, pos, fullinertia = "ixx iyy izz ixy ixz iyz" about the com
     in the body frame: Menagerie's own non-diagonal tensors), the joint axes
     (z) and ranges, and the class "panda" joint parameters armature="0.1"
     damping="1", here on every joint. MuJoCo 2.2.2 keeps each tensor as
     principal moments and axes from a Jacobi iteration that stops early: the
     tensor the model holds differs from the one written here by up to
     6.5e-7 kg m^2 (6.5e-7 relative, on link1; 1e-7 on link4, below 2e-8
     elsewhere), well below the last digit Menagerie gives.

     Changed for a torque-controlled arm: Menagerie drives each joint with a
     position servo (<general> with biastype="affine") whose forcerange is the
     torque limit; here each joint has a plain motor, gear 1, with that limit
     as its ctrlrange: 87 N m on joints 1-4, 12 N m on joints 5-7. Menagerie's
     implicit integrator and default 2 ms timestep become Euler at 1 ms, as in
     the other models here (the plant runs at 1 kHz).

     Left out: the hand (0.73 kg), its two fingers (0.015 kg each), the finger
     tendon, equality and actuator, and the massless link8, which only places
     the hand 0.107 m along link7's z. A tendon and an equality constraint are
     what the analytic provider does not model; the arm ends at the flange,
     where the site "ee" sits (link7, 0.107 m along z), so a hand or a payload
     can be added there as a body of its own.

     Geometry: Menagerie's geoms are meshes; here each link is a massless
     capsule (every body has an inertial) along its joint axis or along the
     offset to the next joint. -->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>

  <default>
    <joint type="hinge" axis="0 0 1" limited="true" armature="0.1" damping="1"
           range="-2.8973 2.8973"/>
    <!-- Links touch the floor but not each other (neighbouring capsules overlap). -->
    <geom type="capsule" rgba="0.9 0.9 0.9 1" contype="0" conaffinity="1"/>
    <motor ctrllimited="true" gear="1"/>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.9 0.9 0.9 1" contype="1" conaffinity="1"/>
    <body name="link0">
      <inertial mass="0.629769" pos="-0.041018 -0.00014 0.049974"
                fullinertia="0.00315 0.00388 0.004285 8.2904e-7 0.00015 8.2299e-6"/>
      <geom type="cylinder" size="0.06 0.07" pos="0 0 0.07" rgba="0.3 0.3 0.3 1"/>
      <body name="link1" pos="0 0 0.333">
        <inertial mass="4.970684" pos="0.003875 0.002081 -0.04762"
                  fullinertia="0.70337 0.70661 0.0091170 -0.00013900 0.0067720 0.019169"/>
        <joint name="joint1"/>
        <!-- From the base's top to joint 2's axis, which crosses joint 1's here. -->
        <geom size="0.06" fromto="0 0 -0.193 0 0 0"/>
        <body name="link2" quat="1 -1 0 0">
          <inertial mass="0.646926" pos="-0.003141 -0.02872 0.003495"
                    fullinertia="0.0079620 2.8110e-2 2.5995e-2 -3.925e-3 1.0254e-2 7.04e-4"/>
          <joint name="joint2" range="-1.7628 1.7628"/>
          <!-- The shoulder housing on joint 2's axis (joint 3's axis crosses it here). -->
          <geom size="0.06" fromto="0 0 -0.06 0 0 0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <joint name="joint3"/>
            <inertial mass="3.228604" pos="2.7518e-2 3.9252e-2 -6.6502e-2"
                      fullinertia="3.7242e-2 3.6155e-2 1.083e-2 -4.761e-3 -1.1396e-2 -1.2805e-2"/>
            <!-- The upper arm on joint 3's axis, then the elbow's offset to joint 4. -->
            <geom size="0.06" fromto="0 0 -0.316 0 0 0"/>
            <geom size="0.06" fromto="0 0 0 0.0825 0 0"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <inertial mass="3.587895" pos="-5.317e-2 1.04419e-1 2.7454e-2"
                        fullinertia="2.5853e-2 1.9552e-2 2.8323e-2 7.796e-3 -1.332e-3 8.641e-3"/>
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <!-- The offset back to joint 5's axis. -->
              <geom size="0.06" fromto="0 0 0 -0.0825 0 0"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <inertial mass="1.225946" pos="-1.1953e-2 4.1065e-2 -3.8437e-2"
                          fullinertia="3.5549e-2 2.9474e-2 8.627e-3 -2.117e-3 -4.037e-3 2.29e-4"/>
                <joint name="joint5"/>
                <!-- The forearm on joint 5's axis, from the elbow to the wrist. -->
                <geom size="0.05" fromto="0 0 -0.384 0 0 0"/>
                <body name="link6" quat="1 1 0 0">
                  <inertial mass="1.666555" pos="6.0149e-2 -1.4117e-2 -1.0517e-2"
                            fullinertia="1.964e-3 4.354e-3 5.433e-3 1.09e-4 -1.158e-3 3.41e-4"/>
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <!-- The wrist's offset to joint 7's axis. -->
                  <geom size="0.05" fromto="0 0 0 0.088 0 0"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <inertial mass="7.35522e-01" pos="1.0517e-2 -4.252e-3 6.1597e-2"
                              fullinertia="1.2516e-2 1.0027e-2 4.815e-3 -4.28e-4 -1.196e-3 -7.41e-4"/>
                    <joint name="joint7"/>
                    <geom type="cylinder" size="0.04 0.0535" pos="0 0 0.0535"/>
                    <site name="ee" pos="0 0 0.107" size="0.01"/>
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
    <motor name="motor1" joint="joint1" ctrlrange="-87 87"/>
    <motor name="motor2" joint="joint2" ctrlrange="-87 87"/>
    <motor name="motor3" joint="joint3" ctrlrange="-87 87"/>
    <motor name="motor4" joint="joint4" ctrlrange="-87 87"/>
    <motor name="motor5" joint="joint5" ctrlrange="-12 12"/>
    <motor name="motor6" joint="joint6" ctrlrange="-12 12"/>
    <motor name="motor7" joint="joint7" ctrlrange="-12 12"/>
  </actuator>
</mujoco>
