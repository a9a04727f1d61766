<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <body>
      <joint name="j" type="hinge" range="-1 1"/>
      <geom size="0.1"/>
      <site name="ee" pos="0 0 0.1"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="j" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
