<robot name="two">
  <link name="root"/><link name="a"/><link name="b"/>
  <joint name="j0" type="fixed"><parent link="root"/><child link="a"/></joint>
  <joint name="j1" type="fixed"><parent link="root"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
