<!-- KUKA LBR iiwa 14 R820 as the seed paper's OCP modelled it: its lab's own
     URDF, from the table "The authors' model (their lab's iiwa URDF)" in
     ../shared/reference/iiwa14.md. The kinematics equal iiwa14.xml's (other
     link frames, the same arm); the inertial parameters are the URDF's, not
     the Menagerie's that iiwa14.xml carries.

     Transcription: each body's pos/euler is its joint's origin xyz/rpy. URDF
     rpy turns about the parent's fixed x, then y, then z: R = Rz(y) Ry(p) Rx(r),
     which is MuJoCo's eulerseq="XYZ" (upper case: fixed axes; lower case
     "xyz" turns about the moving axes and puts the contact point at q0 half a
     metre away). Inertials are the URDF's, about the com in the link frame,
     as fullinertia="ixx iyy izz ixy ixz iyz". Ranges and efforts are the URDF's
     (ctrlrange = +-effort); no armature, damping or friction (it sets none).

     Merged: the URDF's "contact" link (0.057 kg ball, inertia 3.54e-5 I about
     its centre) hangs off L7 by a fixed joint at (0, 0, 0.04). A rigid-body
     library (Pinocchio) folds it into L7, so L7 here is the sum of the two:
       mass  m  = 0.35432 + 0.057 = 0.41132
       com   z  = (0.35432 * 0.02 + 0.057 * 0.04) / 0.41132 = 0.0227715647184674
       about the combined com (parallel axis; both coms on the z axis, so only
       ixx and iyy gain, by 0.35432 * 0.0027715647^2 + 0.057 * 0.0172284353^2
       = 2.7217342e-6 + 1.69186820e-5 = 1.96404162e-5):
       ixx = 0.00795 + 3.54e-5 + 1.96404162e-5 = 0.00800504041622095
       iyy = 0.01083 + 3.54e-5 + 1.96404162e-5 = 0.0108850404162209
       izz = 0.00294 + 3.54e-5                = 0.0029754
       ixy, ixz, iyz unchanged (the ball adds none): 0.00022 -0.00029 -0.00029
     The end-effector site "ee" is the contact frame: the ball's centre.

     Inertias: MuJoCo 2.2.2's compiler checks the principal moments with a
     strict A + B < C and no tolerance (izz = 0.000420000000001 on L2 is
     rejected). L2 sits exactly on the edge (0.00032 + 0.0001 = 0.00042) and
     passes because that sum rounds to the same double; the others are inside.
     So every tensor is the URDF's, unchanged: no balanceinertia. The compiler
     keeps each as principal moments and axes from a Jacobi iteration that
     stops early, so the tensor the model holds differs from the one written
     here by up to 2.3e-9 kg m^2 (1.7e-7 relative, on link7; 2.0e-9 on link4),
     far below the URDF's five digits. -->
<mujoco model="iiwa14_authors">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>

  <default>
    <joint type="hinge" axis="0 0 1" limited="true"/>
    <!-- Links touch the floor but not each other (neighbouring capsules overlap). -->
    <geom type="capsule" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="1"/>
    <motor ctrllimited="true" gear="1"/>
  </default>

  <!-- Geoms run from each link's joint along the segment to the next joint
       axis, in the link's own frame (they carry no mass: every body has an
       inertial). -->
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.9 0.9 0.9 1" contype="1" conaffinity="1"/>
    <body name="base" pos="0 0 0">
      <inertial pos="0 0 0" mass="5" fullinertia="0.05 0.06 0.03 0 0 0"/>
      <geom type="cylinder" size="0.1 0.075" pos="0 0 0.075" rgba="0.3 0.3 0.3 1"/>
      <body name="link1" pos="0 0 0.1575">
        <inertial pos="0 0 0" mass="3.94781" fullinertia="0.00455 0.00454 0.00029 0 0 -0.00001"/>
        <joint name="joint1" range="-2.96706 2.96706"/>
        <geom size="0.07" fromto="0 0 0.03 0 0 0.2025"/>
        <body name="link2" pos="0 0 0.2025"
              euler="2.3561944901923457 -1.5707962635746238 2.3561944901923457">
          <inertial pos="0.0003 0.059 0.042" mass="4.50275" fullinertia="0.00032 0.00010 0.00042 0 0 0"/>
          <joint name="joint2" range="-2.0944 2.0944"/>
          <geom size="0.07" fromto="0 0 0 0.2045 0 0"/>
          <body name="link3" pos="0.2045 0 0"
                euler="1.5707963267948948 -4.371139000186238e-8 1.5707963705062866">
            <inertial pos="0 0.03 0.13" mass="2.45520"
                      fullinertia="0.00223 0.00219 0.00073 -0.00005 0.00007 0.00007"/>
            <joint name="joint3" range="-2.96706 2.96706"/>
            <geom size="0.06" fromto="0 0 0.03 0 0 0.2155"/>
            <body name="link4" pos="0 0 0.2155" euler="1.5707963705062866 0 0">
              <inertial pos="0 0.067 0.034" mass="2.61155"
                        fullinertia="0.03844 0.01144 0.04958 0.00088 -0.00112 -0.00111"/>
              <joint name="joint4" range="-2.0944 2.0944"/>
              <geom size="0.06" fromto="0 0 0 0 0.1845 0"/>
              <body name="link5" pos="0 0.1845 0" euler="-1.5707963705062866 0 0">
                <inertial pos="0.0001 0.021 0.076" mass="3.41000"
                          fullinertia="0.00277 0.00284 0.00012 -0.00001 0.00001 0"/>
                <joint name="joint5" range="-2.96706 2.96706"/>
                <!-- link6's origin is 0.0607 along joint 6's axis from where it
                     crosses joint 5's: the link ends at the crossing. -->
                <geom size="0.05" fromto="0 0 0.03 0 0 0.2155"/>
                <body name="link6" pos="0 -0.0607 0.2155"
                      euler="2.3561944901923457 -1.5707962635746238 2.3561944901923457">
                  <inertial pos="0 0.0006 0.0004" mass="3.38795"
                            fullinertia="0.00050 0.00281 0.00232 -0.00005 -0.00003 -0.00004"/>
                  <joint name="joint6" range="-2.0944 2.0944"/>
                  <!-- From the axes' crossing (z = 0.0607 here) to link7's origin. -->
                  <geom size="0.05" fromto="0 0 0.0607 0.081 0 0.0607"/>
                  <body name="link7" pos="0.081 0 0.0607"
                        euler="1.5707963267948948 -4.371139000186238e-8 1.5707963705062866">
                    <inertial pos="0 0 0.0227715647184674" mass="0.41132"
                              fullinertia="0.00800504041622095 0.0108850404162209 0.0029754 0.00022 -0.00029 -0.00029"/>
                    <joint name="joint7" range="-3.05433 3.05433"/>
                    <geom type="cylinder" size="0.04 0.0225" pos="0 0 0.0225"/>
                    <!-- The ball (a tennis ball's radius) at the contact frame. -->
                    <geom type="sphere" size="0.033" pos="0 0 0.04" rgba="0.2 0.2 0.8 1"/>
                    <site name="ee" pos="0 0 0.04" size="0.01"/>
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
