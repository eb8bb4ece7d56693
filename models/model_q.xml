<!--
  Yale OpenHand Model Q, palm facing down, for MuJoCo 2.2.2 (SI units, radians).
  Included by every models/scene_<object>.xml; docs in models/README.md.

  Frame H = world: origin at the palm centre (palm's lower face), z up along the palm rotary axis,
  gravity -z, object below the palm. x toward finger 1 (rotary pair) at palm angle 0, y toward finger 3.

  Fingers: 1 (+x) and 2 (-x) form the rotary pair on the rotating base (hinge palm_yaw, +-55 deg = 110 deg
  of travel), pulled by ONE spool through a differential (tendon t_rotary); 3 (+y) and 4 (-y) are driven
  individually (tendons t_f3, t_f4). Each finger: proximal and distal links joined by flexures, modelled
  as hinge springs (stiffness, springref 0 = molded rest pose, small damping, armature). The proximal
  links rest splayed 20 deg outward (so open fingers clear the corners of a yawed 50 mm cube).

  Motors: the actuators below are torque inputs. The driver (fg_sim ServoModel) is the XM430 servo: it
  runs the current-based position loop, the rotor dynamics and the elastic, pull-only tendon in C++ and
  writes each actuator's control (spool or palm torque, N m) every physics step. Tendon actuators have
  gear = -1/r_spool (r_spool = 13.9 mm), so actuator length is the spool angle the tendon implies (rad)
  and the control is the spool torque (N m, >= 0: a tendon only pulls).

  Contact recipe (REFERENCE probe 3, "one hand for both"): elliptic cones, impratio 10, Newton,
  condim 4; rotary-pair sphere pads with very low torsional friction (a free pinch axle through the
  object's centre of mass, for the roll swing), fingers 3-4 sphere tips with sliding friction 0.3 and
  torsional 0.005 (slip to square, yaw); pads have priority 1 so their friction is the contact's.
  The rotary-pair proximal joints sit 6 mm lower than 3-4's, so for the 50 mm cube 3-4 touch 6 mm
  above the pinch axle.
-->
<mujoco model="model_q">
  <compiler angle="radian" autolimits="false"/>
  <option timestep="0.001" integrator="Euler" solver="Newton" tolerance="1e-10" iterations="100"
          cone="elliptic" impratio="30" noslip_iterations="3" gravity="0 0 -9.81"/>
  <size nconmax="300" njmax="1500" nstack="3000000"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <default class="hand">
      <geom contype="1" conaffinity="1" condim="3" friction="0.5 0.005 0.0001"
            solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.25 0.25 0.28 1"/>
      <joint type="hinge" damping="0.005" armature="0.0001" limited="true"/>
      <default class="proximal">
        <joint axis="0 1 0" stiffness="0.05" springref="0" range="-0.2 2.0"/>
        <geom type="capsule" size="0.008" fromto="0 0 0 0 0 -0.062" mass="0.010" rgba="0.15 0.15 0.17 1"/>
      </default>
      <default class="distal">
        <joint axis="0 1 0" springref="0" range="-0.1 1.24"/>
        <geom type="capsule" size="0.009" fromto="0 0 0 0 0 -0.045" mass="0.008" rgba="0.2 0.2 0.22 1"/>
      </default>
      <!-- rotary-pair pinch pad: slippery in torsion (free axle for the roll swing) -->
      <default class="pinch_pad">
        <geom type="sphere" size="0.010" pos="-0.003 0 -0.045" mass="0.001" condim="4" priority="1"
              friction="1 0.0003 0.0001" rgba="0.85 0.45 0.1 1"/>
      </default>
      <!-- fingers 3-4 tip: moderate sliding friction (slip to square), some torsion -->
      <default class="push_pad">
        <geom type="sphere" size="0.010" pos="-0.003 0 -0.045" mass="0.001" condim="4" priority="1"
              friction="0.3 0.005 0.0001" rgba="0.1 0.45 0.85 1"/>
      </default>
      <default class="structure">
        <geom type="box" rgba="0.55 0.55 0.6 1"/>
      </default>
    </default>
    <!-- Held objects (scene files): collision pieces and the textured visual mesh. -->
    <default class="object_collision">
      <geom contype="3" conaffinity="3" condim="4" friction="0.6 0.005 0.0001" solref="0.004 1"
            solimp="0.95 0.99 0.001" group="3" rgba="0.3 0.8 0.3 0.4"/>
    </default>
    <default class="object_visual">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
    </default>
    <!-- The stand a scene's object starts on (a person's hand, in the lab); touches only the object. -->
    <default class="stand">
      <geom contype="2" conaffinity="2" condim="3" friction="0.6 0.005 0.0001" rgba="0.55 0.45 0.35 1"/>
    </default>
  </default>

  <worldbody>
    <camera name="fixed" mode="fixed" pos="0.30 -0.36 -0.02" xyaxes="0.77 0.64 0 -0.10 0.12 0.99"
            fovy="30"/>
    <camera name="below" mode="fixed" pos="0 0 -0.45" xyaxes="1 0 0 0 -1 0" fovy="30"/>
    <light name="key" pos="0.3 -0.3 0.2" dir="-1 1 -0.9" diffuse="0.7 0.7 0.7" directional="true"/>
    <light name="fill" pos="-0.3 0.2 -0.3" dir="1 -0.6 0.8" diffuse="0.4 0.4 0.4" directional="true"/>

    <!-- The palm is fixed to the world (the arm holds it still). -->
    <body name="palm" childclass="hand">
      <geom name="palm" class="structure" type="cylinder" size="0.060 0.008" pos="0 0 0.008"/>
      <geom name="mount_f3" class="structure" size="0.009 0.008 0.006" pos="0 0.040 -0.006"/>
      <geom name="mount_f4" class="structure" size="0.009 0.008 0.006" pos="0 -0.040 -0.006"/>

      <!-- Rotating base carrying the rotary pair: 110 deg of travel. -->
      <body name="palm_base">
        <joint name="palm_yaw" axis="0 0 1" range="-0.9599 0.9599" damping="0.02" armature="0.002"
               stiffness="0"/>
        <geom name="palm_base" class="structure" size="0.045 0.012 0.008" pos="0 0 -0.008"
              mass="0.060" rgba="0.45 0.45 0.5 1"/>

        <body name="f1_mount" pos="0.035 0 -0.018">
          <body name="f1_prox" euler="0 -0.3491 0">
            <joint name="f1_prox" class="proximal"/>
            <geom name="f1_prox" class="proximal"/>
            <body name="f1_dist" pos="0 0 -0.062">
              <joint name="f1_dist" class="distal" stiffness="0.6"/>
              <geom name="f1_dist" class="distal"/>
              <geom name="f1_pad" class="pinch_pad"/>
            </body>
          </body>
        </body>

        <body name="f2_mount" pos="-0.035 0 -0.018" euler="0 0 3.14159265">
          <body name="f2_prox" euler="0 -0.3491 0">
            <joint name="f2_prox" class="proximal"/>
            <geom name="f2_prox" class="proximal"/>
            <body name="f2_dist" pos="0 0 -0.062">
              <joint name="f2_dist" class="distal" stiffness="0.6"/>
              <geom name="f2_dist" class="distal"/>
              <geom name="f2_pad" class="pinch_pad"/>
            </body>
          </body>
        </body>
      </body>

      <body name="f3_mount" pos="0 0.040 -0.012" euler="0 0 1.57079633">
        <body name="f3_prox" euler="0 -0.3491 0">
          <joint name="f3_prox" class="proximal"/>
          <geom name="f3_prox" class="proximal"/>
          <body name="f3_dist" pos="0 0 -0.062">
            <joint name="f3_dist" class="distal" stiffness="0.3"/>
            <geom name="f3_dist" class="distal"/>
            <geom name="f3_pad" class="push_pad"/>
          </body>
        </body>
      </body>

      <body name="f4_mount" pos="0 -0.040 -0.012" euler="0 0 -1.57079633">
        <body name="f4_prox" euler="0 -0.3491 0">
          <joint name="f4_prox" class="proximal"/>
          <geom name="f4_prox" class="proximal"/>
          <body name="f4_dist" pos="0 0 -0.062">
            <joint name="f4_dist" class="distal" stiffness="0.3"/>
            <geom name="f4_dist" class="distal"/>
            <geom name="f4_pad" class="push_pad"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="palm" body2="palm_base"/>
    <exclude body1="palm" body2="f1_prox"/>
    <exclude body1="palm" body2="f2_prox"/>
    <exclude body1="palm" body2="f3_prox"/>
    <exclude body1="palm" body2="f4_prox"/>
    <exclude body1="palm_base" body2="f1_prox"/>
    <exclude body1="palm_base" body2="f2_prox"/>
  </contact>

  <tendon>
    <!-- Differential: the spool pulls the mean of both finger tendons (moment arms 10 mm / 8 mm). -->
    <fixed name="t_rotary" limited="false" frictionloss="0">
      <joint joint="f1_prox" coef="-0.005"/>
      <joint joint="f1_dist" coef="-0.004"/>
      <joint joint="f2_prox" coef="-0.005"/>
      <joint joint="f2_dist" coef="-0.004"/>
    </fixed>
    <fixed name="t_f3" limited="false" frictionloss="0">
      <joint joint="f3_prox" coef="-0.010"/>
      <joint joint="f3_dist" coef="-0.008"/>
    </fixed>
    <fixed name="t_f4" limited="false" frictionloss="0">
      <joint joint="f4_prox" coef="-0.010"/>
      <joint joint="f4_dist" coef="-0.008"/>
    </fixed>
  </tendon>

  <!-- Order = hand_command_t motor order. Controls are written by the driver's servo model. -->
  <actuator>
    <motor name="m_rotary" tendon="t_rotary" gear="-71.9424" ctrllimited="true" ctrlrange="0 6"/>
    <motor name="m_f3" tendon="t_f3" gear="-71.9424" ctrllimited="true" ctrlrange="0 6"/>
    <motor name="m_f4" tendon="t_f4" gear="-71.9424" ctrllimited="true" ctrlrange="0 6"/>
    <motor name="m_palm" joint="palm_yaw" gear="1" ctrllimited="true" ctrlrange="-6 6"/>
  </actuator>
</mujoco>
