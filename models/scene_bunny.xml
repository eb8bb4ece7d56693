<!--
  Model Q holding the Stanford bunny (npm package bunny) scaled to 60 mm, upright, long axis along x; convex
  pieces from make_assets (the ears and the gap between them stay in the physics).
  Generated meshes and textures (make_assets) live in assets/ next to the copy of this file in the build
  tree's models/ directory; this file includes assets/bunny_assets.xml (meshes, texture, material) and
  assets/bunny_body.xml (mass properties, collision pieces, visual mesh).
  The object starts on a stand (mocap body "pedestal") that the driver lowers away once the hand has had
  time to grasp; the object's centre of mass starts at the rotary pair's pinch height minus about 4 mm.
-->
<mujoco model="scene_bunny">
  <include file="model_q.xml"/>
  <compiler meshdir="assets" texturedir="assets"/>
  <include file="assets/bunny_assets.xml"/>

  <worldbody>
    <geom name="floor" type="plane" size="0.4 0.4 0.01" pos="0 0 -0.32" class="stand" rgba="0.8 0.8 0.82 1"/>
    <body name="pedestal" mocap="true" pos="0 0 -0.15027">
      <geom name="pedestal" class="stand" type="box" size="0.036 0.028 0.015" pos="0 0 -0.015"/>
    </body>
    <body name="object" pos="0 0 -0.13">
      <freejoint name="object"/>
      <include file="assets/bunny_body.xml"/>
    </body>
  </worldbody>
</mujoco>
