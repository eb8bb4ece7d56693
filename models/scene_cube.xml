<!--
  Model Q holding the 50 mm lettered cube (80 g). Face letters (body frame of "object", same table as
  fg/common/cube_faces.hpp): A = -z, B = +x, C = +y, D = -x, E = -y, F = +z. Textures come from the asset
  command (make_assets) into assets/ next to this file in the build tree.
  The object starts on a retractable pedestal (mocap body) at the rotary pair's pinch height; the driver
  lowers the pedestal away once the hand has had time to grasp (sim_driver --pedestal-retract).
-->
<mujoco model="scene_cube">
  <include file="model_q.xml"/>
  <compiler meshdir="assets" texturedir="assets"/>

  <asset>
    <texture name="cube_letters" type="cube" fileright="cube_B.png" fileleft="cube_D.png"
             fileup="cube_C.png" filedown="cube_E.png" filefront="cube_F.png" fileback="cube_A.png"/>
    <material name="cube_letters" texture="cube_letters" specular="0.2" shininess="0.3"/>
  </asset>

  <worldbody>
    <body name="pedestal" mocap="true" pos="0 0 -0.150">
      <geom name="pedestal" type="cylinder" size="0.015 0.040" pos="0 0 -0.040" contype="2"
            conaffinity="2" condim="3" friction="0.6 0.005 0.0001" rgba="0.6 0.5 0.4 1"/>
    </body>

    <body name="object" pos="0 0 -0.125">
      <freejoint name="object"/>
      <geom name="object_box" type="box" size="0.025 0.025 0.025" mass="0.080" contype="3"
            conaffinity="3" condim="4" friction="0.6 0.005 0.0001" solref="0.004 1"
            solimp="0.95 0.99 0.001" material="cube_letters"/>
    </body>
  </worldbody>
</mujoco>
