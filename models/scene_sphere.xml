<!--
  Model Q holding the 55 mm textured sphere (bands and spots so that its rotation is visible).
  Generated meshes and textures (make_assets) live in assets/ next to the copy of this file in the build
  tree's models/ directory; this file includes assets/sphere_assets.xml (meshes, texture, material) and
  assets/sphere_body.xml (mass properties, collision pieces, visual mesh).
  Contact pairs below: a pad's friction depends on both materials, and the sphere's contacts with the
  pads are set explicitly (they replace the pads' own friction for this object only): fingers 3-4 grip it
  (sliding friction 1: their 0.3 tips cannot hold a curved flank above its equator, and a sphere needs no
  slip to square), fingers 1-2 hold it firmly in y and somewhat in torsion (sliding 2, torsional 0.005:
  a sphere's centre of mass is on any pinch axle, so it is rolled by 3-4's differential, not swung, and
  the pinch must keep the roll while 3-4 let go).
  The object starts on a stand (mocap body "pedestal") that the driver lowers away once the hand has had
  time to grasp; the object's centre of mass starts at the rotary pair's pinch height minus about 4 mm.
-->
<mujoco model="scene_sphere">
  <include file="model_q.xml"/>
  <compiler meshdir="assets" texturedir="assets"/>
  <include file="assets/sphere_assets.xml"/>

  <worldbody>
    <geom name="floor" type="plane" size="0.4 0.4 0.01" pos="0 0 -0.32" class="stand" rgba="0.8 0.8 0.82 1"/>
    <body name="pedestal" mocap="true" pos="0 0 -0.1495">
      <geom name="pedestal" class="stand" type="box" size="0.036 0.028 0.015" pos="0 0 -0.015"/>
    </body>
    <body name="object" pos="0 0 -0.122">
      <freejoint name="object"/>
      <include file="assets/sphere_body.xml"/>
    </body>
  </worldbody>

  <contact>
    <pair geom1="f1_pad" geom2="object_sphere" condim="4" friction="2 2 0.005 0.0001 0.0001" solref="0.004 1"
          solimp="0.95 0.99 0.001"/>
    <pair geom1="f2_pad" geom2="object_sphere" condim="4" friction="2 2 0.005 0.0001 0.0001" solref="0.004 1"
          solimp="0.95 0.99 0.001"/>
    <pair geom1="f3_pad" geom2="object_sphere" condim="4" friction="1 1 0.005 0.0001 0.0001" solref="0.004 1"
          solimp="0.95 0.99 0.001"/>
    <pair geom1="f4_pad" geom2="object_sphere" condim="4" friction="1 1 0.005 0.0001 0.0001" solref="0.004 1"
          solimp="0.95 0.99 0.001"/>
  </contact>
</mujoco>
