<!--
  Model Q holding the 50 mm lettered cube. Face letters (body frame, fg/common/cube_faces.hpp): A = -z, B = +x,
  C = +y, D = -x, E = -y, F = +z; identity orientation = face A down, F up.
  Generated meshes and textures (make_assets) live in assets/ next to the copy of this file in the build
  tree's models/ directory; this file includes assets/cube_assets.xml (meshes, texture, material) and
  assets/cube_body.xml (mass properties, collision pieces, visual mesh).
  The object starts on a stand (mocap body "pedestal") that the driver lowers away once the hand has had
  time to grasp; the object's centre of mass starts at the rotary pair's pinch height minus about 4 mm.
-->
<mujoco model="scene_cube">
  <include file="model_q.xml"/>
  <compiler meshdir="assets" texturedir="assets"/>
  <include file="assets/cube_assets.xml"/>

  <worldbody>
    <geom name="floor" type="plane" size="0.4 0.4 0.01" pos="0 0 -0.32" class="stand" rgba="0.8 0.8 0.82 1"/>
    <body name="pedestal" mocap="true" pos="0 0 -0.160">
      <geom name="pedestal" class="stand" type="box" size="0.036 0.028 0.015" pos="0 0 -0.015"/>
    </body>
    <body name="object" pos="0 0 -0.135">
      <freejoint name="object"/>
      <include file="assets/cube_body.xml"/>
    </body>
  </worldbody>
</mujoco>
