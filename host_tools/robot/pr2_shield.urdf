<?xml version="1.0"?>
<!--
  pr2_shield.urdf: the pavise PR2 model. The single source of truth for the robot's geometry and joint limits.

  Written for pavise from the published PR2 numbers collected in shared/reference/pr2.md (joint table §1.1, left-arm
  mirror and tuck values §2, mesh bounds §3.1, sphere sets §3.2); it is not a copy of any public URDF.
  gen/pr2_constants.hpp is emitted from this file (and host_tools/robot/pr2_default.json) by
  `pavise emit-constants`; see docs/robot.md. Edit here, then run the CMake target `regen_constants`.

  Frames: base_footprint (x forward, y left, z up, on the floor). Every arm joint origin has rpy 0, so at the zero
  configuration all arm frames are parallel to base_footprint.

  What is modelled:
  - torso_lift_joint (prismatic). Its value (the torso height) is a parameter in pr2_default.json, not in this file.
  - the right arm: 7 joints, hard limits (<limit>), soft limits (<safety_controller>, what the IK uses), velocity limits.
  - r_gripper_tool_frame 0.18 m ahead of the palm, and the shield: shield_link fixed to the tool frame.
      THE MOUNT: shield_joint origin = shield centre and orientation in the tool frame. Default: centre 0.04 m ahead of
      the tool frame along tool x, normal = tool x. Convention: the disc normal is the shield_link x axis, so a
      different mount is a different shield_joint origin (xyz and rpy) and nothing else. The closed finger tips reach
      about 0.019 m ahead of the tool frame (pr2.md §1.3: tip pivots 0.16828 m + tip mesh 0.031 m from the palm), so the
      disc's back face (0.0375 m) clears them by 18 mm, and the padded finger box by 8.5 mm.
      The shield's <visual> is the true disc (radius 0.08, thickness 0.005); the emitter reads the radius from it.
  - head (pan 0, tilt 0), laser tilt mount (0), base bellow: fixed joints at those values.
  - the left arm: 7 joints, the mirror image of the right arm (pr2.md §2), with its own shield (l_shield_link). Its
    joint values come from the collision world (tucked, or the mirror of the table's home). The left gripper is
    modelled closed.

  Collision geometry: primitives only (box, cylinder, sphere). Padding 0.01 m on every side, applied to the axis-aligned
  mesh bounds of pr2.md §3.1 (boxes), or to the mesh radius about the link x axis (r⊥x) and the x range (cylinders along x).
  The shoulder uses the SMPL shoulder sphere (0.13, 0, -0.04) r 0.16 + 0.01 plus a turret cylinder around the pan axis
  down to 0.49 m + 0.01 below the pan origin. The gripper fingers are one box over the swept volume of the closed to
  partly open fingers. Cylinders along a link's x axis use rpy "0 1.5707963267948966 0" (URDF cylinders lie along z).
  After the hand-off, the collision helper may adjust <collision> elements only.
-->
<robot name="pr2_shield">

  <!-- ============================== base ============================== -->
  <link name="base_footprint"/>

  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <!-- Base box: mesh x,y ±0.334 + 0.01; from 5 mm above the floor to the deck (0.29, the SBPL base spheres' top 0.30). -->
    <collision name="base_box">
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <geometry><box size="0.688 0.688 0.346"/></geometry>
    </collision>
    <!-- Fixed spine column behind, from the deck up to the base_L hull top (0.656 + 0.01); x and y as the torso box. -->
    <collision name="spine_box">
      <origin xyz="-0.138 0 0.4825" rpy="0 0 0"/>
      <geometry><box size="0.42 0.548 0.367"/></geometry>
    </collision>
  </link>

  <joint name="base_bellow_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_bellow_link"/>
    <origin xyz="-0.29 0 0.8" rpy="0 0 0"/>
  </joint>
  <link name="base_bellow_link">
    <!-- URDF box 0.05 x 0.37 x 0.3 + 0.01 padding -->
    <collision name="bellow_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.39 0.32"/></geometry>
    </collision>
  </link>

  <!-- ============================== torso ============================== -->
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="-0.05 0 0.739675" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.33" effort="10000" velocity="0.013"/>
    <safety_controller soft_lower_limit="0.0115" soft_upper_limit="0.325" k_position="100" k_velocity="2000000"/>
  </joint>

  <link name="torso_lift_link">
    <!-- torso_lift_L mesh bounds x -0.288..0.112, y ±0.264, z -0.506..0.314, + 0.01 -->
    <collision name="torso_box">
      <origin xyz="-0.088 0 -0.096" rpy="0 0 0"/>
      <geometry><box size="0.42 0.548 0.84"/></geometry>
    </collision>
  </link>

  <!-- ============================== head (fixed at pan 0, tilt 0) ============================== -->
  <joint name="head_pan_joint" type="fixed">
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <origin xyz="-0.01707 0 0.38145" rpy="0 0 0"/>
  </joint>
  <link name="head_pan_link">
    <!-- head_pan_L bounds x -0.113..0.145, y -0.160..0.161, z -0.066..0.079, + 0.01 -->
    <collision name="head_pan_box">
      <origin xyz="0.016 0.0005 0.0065" rpy="0 0 0"/>
      <geometry><box size="0.278 0.341 0.165"/></geometry>
    </collision>
  </link>

  <joint name="head_tilt_joint" type="fixed">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.068 0 0" rpy="0 0 0"/>
  </joint>
  <link name="head_tilt_link">
    <!-- head_tilt_L bounds x -0.183..0.081, y ±0.147, z 0.046..0.155, + 0.01 -->
    <collision name="head_tilt_box">
      <origin xyz="-0.051 0 0.1005" rpy="0 0 0"/>
      <geometry><box size="0.284 0.314 0.129"/></geometry>
    </collision>
  </link>

  <!-- ============================== tilting laser (fixed at 0) ============================== -->
  <joint name="laser_tilt_mount_joint" type="fixed">
    <parent link="torso_lift_link"/>
    <child link="laser_tilt_mount_link"/>
    <origin xyz="0.09893 0 0.227" rpy="0 0 0"/>
  </joint>
  <link name="laser_tilt_mount_link">
    <!-- tilting_hokuyo_L bounds x -0.063..0.058, y ±0.081, z -0.058..0.065, + 0.01 -->
    <collision name="laser_box">
      <origin xyz="-0.0025 0 0.0035" rpy="0 0 0"/>
      <geometry><box size="0.141 0.182 0.143"/></geometry>
    </collision>
  </link>

  <!-- ============================== right arm (7 joints) ============================== -->
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- hard [-pi/4 - 1.5, -pi/4 + 1.5], soft 0.15 inside -->
    <limit lower="-2.2853981633974483" upper="0.71460183660255172" effort="30" velocity="2.088"/>
    <safety_controller soft_lower_limit="-2.1353981633974482" soft_upper_limit="0.56460183660255170" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_shoulder_pan_link">
    <!-- shoulder body: SMPL rsh0 sphere r 0.16 + 0.01 -->
    <collision name="shoulder_sphere">
      <origin xyz="0.13 0 -0.04" rpy="0 0 0"/>
      <geometry><sphere radius="0.17"/></geometry>
    </collision>
    <!-- turret housing around the pan axis: mesh |x|,|y| <= 0.127 + 0.01, z -0.491..0.142 (+ 0.01) -->
    <collision name="turret_cylinder">
      <origin xyz="0 0 -0.1745" rpy="0 0 0"/>
      <geometry><cylinder radius="0.137" length="0.653"/></geometry>
    </collision>
  </link>

  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller soft_lower_limit="-0.3536" soft_upper_limit="1.2963" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_shoulder_lift_link">
    <!-- shoulder_lift bounds x -0.127..0.122, y -0.077..0.076, z ±0.127, + 0.01 -->
    <collision name="shoulder_lift_box">
      <origin xyz="-0.0025 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.269 0.173 0.274"/></geometry>
    </collision>
  </link>

  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <!-- hard [-1.55 - 2.35, -1.55 + 2.35], soft 0.15 inside -->
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
    <safety_controller soft_lower_limit="-3.75" soft_upper_limit="0.65" k_position="100" k_velocity="2"/>
  </joint>
  <link name="r_upper_arm_roll_link">
    <!-- upper_arm_roll_L: x 0.119..0.140, r⊥x 0.073, + 0.01 -->
    <collision name="upper_arm_roll_cylinder">
      <origin xyz="0.1295 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.083" length="0.041"/></geometry>
    </collision>
  </link>

  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_upper_arm_link">
    <!-- upper_arm: x -0.052..0.484, r⊥x 0.098, + 0.01 -->
    <collision name="upper_arm_cylinder">
      <origin xyz="0.216 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.108" length="0.556"/></geometry>
    </collision>
  </link>

  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
    <safety_controller soft_lower_limit="-2.1213" soft_upper_limit="-0.15" k_position="100" k_velocity="3"/>
  </joint>
  <link name="r_elbow_flex_link">
    <!-- elbow_flex bounds x -0.080..0.093, y -0.047..0.046, z ±0.080, + 0.01 -->
    <collision name="elbow_flex_box">
      <origin xyz="0.0065 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.193 0.113 0.18"/></geometry>
    </collision>
  </link>

  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
    <safety_controller k_velocity="1"/>
  </joint>
  <link name="r_forearm_roll_link">
    <!-- forearm_roll_L: x -0.024..0.107, r⊥x 0.042, + 0.01 -->
    <collision name="forearm_roll_cylinder">
      <origin xyz="0.0415 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.052" length="0.151"/></geometry>
    </collision>
  </link>

  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_forearm_link">
    <!-- forearm: x 0.095..0.357, r⊥x 0.074, + 0.01 -->
    <collision name="forearm_cylinder">
      <origin xyz="0.226 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.084" length="0.282"/></geometry>
    </collision>
  </link>

  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
    <safety_controller soft_lower_limit="-2.0" soft_upper_limit="-0.1" k_position="20" k_velocity="4"/>
  </joint>
  <link name="r_wrist_flex_link">
    <!-- wrist_flex bounds x -0.037..0.028, y ±0.021, z -0.041..0.037, + 0.01 -->
    <collision name="wrist_flex_box">
      <origin xyz="-0.0045 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.085 0.062 0.098"/></geometry>
    </collision>
  </link>

  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
    <safety_controller k_velocity="2"/>
  </joint>
  <link name="r_wrist_roll_link">
    <!-- wrist_roll_L: x 0.025..0.042, r⊥x 0.019, + 0.01 -->
    <collision name="wrist_roll_cylinder">
      <origin xyz="0.0335 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029" length="0.037"/></geometry>
    </collision>
  </link>

  <joint name="r_gripper_palm_joint" type="fixed">
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_palm_link">
    <!-- gripper_palm bounds x 0.029..0.125, y -0.050..0.051, z ±0.024, + 0.01 -->
    <collision name="palm_box">
      <origin xyz="0.077 0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.116 0.121 0.068"/></geometry>
    </collision>
    <!-- both fingers and tips, swept from closed to partly open: x 0.068 (finger pivot 0.07691 - 0.009) .. 0.199
         (closed tips), |y| <= 0.06, |z| <= 0.028, + 0.01 -->
    <collision name="fingers_box">
      <origin xyz="0.1335 0 0" rpy="0 0 0"/>
      <geometry><box size="0.151 0.14 0.076"/></geometry>
    </collision>
  </link>

  <joint name="r_gripper_tool_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_tool_frame"/>

  <!-- ============================== the shield (the mount) ============================== -->
  <joint name="shield_joint" type="fixed">
    <parent link="r_gripper_tool_frame"/>
    <child link="shield_link"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
  </joint>
  <link name="shield_link">
    <!-- The true disc: radius 0.08, thickness 0.005, normal = shield_link x (the cylinder axis is rotated onto x). -->
    <visual name="shield_disc">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.08" length="0.005"/></geometry>
    </visual>
    <!-- padded: radius + 0.01, thickness + 2 x 0.0075 (the back face stays 1 mm clear of the padded finger box) -->
    <collision name="shield_cylinder">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.02"/></geometry>
    </collision>
  </link>

  <!-- ============================== left arm (7 joints) and its shield ============================== -->
  <!-- The mirror image of the right arm through the x-z plane (pr2.md §2): the pan origin at y +0.188, the same
       axes and origins, the pan and upper-arm roll limits negated, the rest equal. The collision primitives are the
       right arm's as written (the PR2 uses the same meshes on both sides, not mirrored), so the few off-centre box
       offsets (0.5 mm in y) are not mirrored: docs/robot.md, "The two arms". The joint values are not in this file:
       the collision world holds the left arm at the tucked pose (pr2.md §2, [TUCK]) or at the mirror of the table's
       home (generator config `other_arm`). -->
  <joint name="l_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="l_shoulder_pan_link"/>
    <origin xyz="0 0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- the right arm's limits mirrored: hard [pi/4 - 1.5, pi/4 + 1.5], soft 0.15 inside -->
    <limit lower="-0.71460183660255172" upper="2.2853981633974483" effort="30" velocity="2.088"/>
    <safety_controller soft_lower_limit="-0.56460183660255170" soft_upper_limit="2.1353981633974482" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_shoulder_pan_link">
    <collision name="shoulder_sphere">
      <origin xyz="0.13 0 -0.04" rpy="0 0 0"/>
      <geometry><sphere radius="0.17"/></geometry>
    </collision>
    <collision name="turret_cylinder">
      <origin xyz="0 0 -0.1745" rpy="0 0 0"/>
      <geometry><cylinder radius="0.137" length="0.653"/></geometry>
    </collision>
  </link>

  <joint name="l_shoulder_lift_joint" type="revolute">
    <parent link="l_shoulder_pan_link"/>
    <child link="l_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller soft_lower_limit="-0.3536" soft_upper_limit="1.2963" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_shoulder_lift_link">
    <collision name="shoulder_lift_box">
      <origin xyz="-0.0025 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.269 0.173 0.274"/></geometry>
    </collision>
  </link>

  <joint name="l_upper_arm_roll_joint" type="revolute">
    <parent link="l_shoulder_lift_link"/>
    <child link="l_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <!-- the right arm's limits mirrored: hard [1.55 - 2.35, 1.55 + 2.35], soft 0.15 inside -->
    <limit lower="-0.8" upper="3.9" effort="30" velocity="3.27"/>
    <safety_controller soft_lower_limit="-0.65" soft_upper_limit="3.75" k_position="100" k_velocity="2"/>
  </joint>
  <link name="l_upper_arm_roll_link">
    <collision name="upper_arm_roll_cylinder">
      <origin xyz="0.1295 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.083" length="0.041"/></geometry>
    </collision>
  </link>

  <joint name="l_upper_arm_joint" type="fixed">
    <parent link="l_upper_arm_roll_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_upper_arm_link">
    <collision name="upper_arm_cylinder">
      <origin xyz="0.216 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.108" length="0.556"/></geometry>
    </collision>
  </link>

  <joint name="l_elbow_flex_joint" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
    <safety_controller soft_lower_limit="-2.1213" soft_upper_limit="-0.15" k_position="100" k_velocity="3"/>
  </joint>
  <link name="l_elbow_flex_link">
    <collision name="elbow_flex_box">
      <origin xyz="0.0065 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.193 0.113 0.18"/></geometry>
    </collision>
  </link>

  <joint name="l_forearm_roll_joint" type="continuous">
    <parent link="l_elbow_flex_link"/>
    <child link="l_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
    <safety_controller k_velocity="1"/>
  </joint>
  <link name="l_forearm_roll_link">
    <collision name="forearm_roll_cylinder">
      <origin xyz="0.0415 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.052" length="0.151"/></geometry>
    </collision>
  </link>

  <joint name="l_forearm_joint" type="fixed">
    <parent link="l_forearm_roll_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_forearm_link">
    <collision name="forearm_cylinder">
      <origin xyz="0.226 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.084" length="0.282"/></geometry>
    </collision>
  </link>

  <joint name="l_wrist_flex_joint" type="revolute">
    <parent link="l_forearm_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
    <safety_controller soft_lower_limit="-2.0" soft_upper_limit="-0.1" k_position="20" k_velocity="4"/>
  </joint>
  <link name="l_wrist_flex_link">
    <collision name="wrist_flex_box">
      <origin xyz="-0.0045 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.085 0.062 0.098"/></geometry>
    </collision>
  </link>

  <joint name="l_wrist_roll_joint" type="continuous">
    <parent link="l_wrist_flex_link"/>
    <child link="l_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
    <safety_controller k_velocity="2"/>
  </joint>
  <link name="l_wrist_roll_link">
    <collision name="wrist_roll_cylinder">
      <origin xyz="0.0335 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029" length="0.037"/></geometry>
    </collision>
  </link>

  <joint name="l_gripper_palm_joint" type="fixed">
    <parent link="l_wrist_roll_link"/>
    <child link="l_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_palm_link">
    <collision name="palm_box">
      <origin xyz="0.077 0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.116 0.121 0.068"/></geometry>
    </collision>
    <collision name="fingers_box">
      <origin xyz="0.1335 0 0" rpy="0 0 0"/>
      <geometry><box size="0.151 0.14 0.076"/></geometry>
    </collision>
  </link>

  <joint name="l_gripper_tool_joint" type="fixed">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_tool_frame"/>

  <!-- The left shield: the mirror of shield_joint (the default mount, 0.04 m ahead along tool x with rpy 0, is its
       own mirror image; a different right mount needs its mirror here). Only in the world when the left arm is
       not tucked (the paper's robot carries one shield). -->
  <joint name="l_shield_joint" type="fixed">
    <parent link="l_gripper_tool_frame"/>
    <child link="l_shield_link"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_shield_link">
    <visual name="shield_disc">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.08" length="0.005"/></geometry>
    </visual>
    <collision name="shield_cylinder">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.02"/></geometry>
    </collision>
  </link>

</robot>
