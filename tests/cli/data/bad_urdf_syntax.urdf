<robot name="bad"><link name="a">
  <inertial><mass value="1"/>
</robot>
