<?xml version="1.0"?>
<!--
  Franka Emika Panda for pomnetf: our own description, written from Franka's published
  kinematic parameters and joint limits (the robot's datasheet / "Robot and interface
  specifications"), with collision shapes of our own making.

  Kinematics: Franka's modified Denavit-Hartenberg table (Craig's convention), frame i
  reached from frame i-1 by RotX(alpha) TransX(a) RotZ(theta_i) TransZ(d):

      joint   a (m)     d (m)    alpha (rad)
        1     0         0.333     0
        2     0         0        -pi/2
        3     0         0.316     pi/2
        4     0.0825    0         pi/2
        5    -0.0825    0.384    -pi/2
        6     0         0         pi/2
        7     0.088     0         pi/2
    flange    0         0.107     0

  As a URDF joint origin, RotX(alpha) TransX(a) TransZ(d) is xyz = (a, -d sin(alpha),
  d cos(alpha)) and rpy = (alpha, 0, 0); every joint turns about its local z axis.
  The hand sits on the flange (panda_link8) rotated by -pi/4 about z; panda_hand_tcp lies
  0.1034 m along the hand's z axis, between the fingertip pads.

  Joint limits (datasheet): q1, q3, q5, q7 in [-2.8973, 2.8973]; q2 in [-1.7628, 1.7628];
  q4 in [-3.0718, -0.0698]; q6 in [-0.0175, 3.7525] (rad). Velocity limits 2.1750 rad/s
  (joints 1-4) and 2.6100 rad/s (5-7); torque limits 87 N m (1-4) and 12 N m (5-7).
  The hand: a parallel-jaw gripper, 0.08 m stroke (each finger 0..0.04 m along the hand's
  +-y axis from 0.0584 m above the hand frame), 0.05 m/s per finger, 70 N continuous.

  Collision shapes: fit around Franka's official collision meshes (franka_description's
  link0..link7, hand and finger STLs, in ../shared/assets/robots/panda; read there, never
  copied) by the example crates/pomnetf-kinematics/examples/fit_panda_collision.rs, with a
  margin of 5 mm: every point of each mesh's surface (not only its vertices) lies inside our
  link's shapes at least 5 mm from their boundary. The test
  `our_panda_shapes_hold_the_real_collision_surfaces_with_a_5_mm_margin` checks it with 20 000
  seeded surface samples per mesh.
  - Links 1-7: one convex polytope each, of our own making (meshes/panda_link1.stl ..
    panda_link7.stl, 38-64 vertices; the loader takes their convex hulls): the intersection of
    half-spaces n . x <= h(n) + 5.1 mm, h the official mesh's support function, for the six
    axes and 21-34 of the mesh's face normals. Each half-space holds the mesh grown by the
    margin, so the polytope does; normals were added where a corner reached farthest past it,
    until none reaches more than 12 mm past the mesh (7 mm past the margin). (Capsule and
    cylinder fits that hold these meshes, convex hulls spanning the joint housings, came out up
    to 16 mm fatter than the links and bulged toward their neighbors: links 5 and 7, about
    21 mm apart in most configurations, then overlapped in half of all configurations.)
  - The base (link 0): a box around its mesh with the margin, except its bottom: it stops 5 mm
    above the floor the real base stands on (the one place without the margin: the test
    checks the base's surface lifted 10 mm off the floor).
  - The hand and fingers: one box each, axis-aligned in the tool frame, the same boxes as the
    grasp sampler's `Gripper::panda()` (a test keeps them equal). In the panda_hand_tcp frame
    (z = approach, out of the palm; y = the fingers' closing axis; origin between the fingertip
    pads): the palm, half-extents (0.0367, 0.10725, 0.051) centered at (0, -0.00175, -0.0834)
    (the hand's mesh is not symmetric in y); each finger, half-extents (0.0155, 0.01575,
    0.0319) centered at (0, +-(w/2 + 0.01575), -0.018) for the opening w (0..0.08 m). The
    fingers' inner faces are the exception to the margin: they are where a grasp touches the
    object, so each stays at the pad (the plane of the finger joint's zero, which the real pad
    passes by 0.13 mm), and the margin holds on the finger's other five faces.

  Self-collision: the URDF cannot say which link pairs to leave out; the built-in robot
  (`Robot::panda()`) leaves out the 35 pairs Franka's MoveIt configuration disables
  (pomnetf_kinematics::urdf::PANDA_ALLOWED_PAIRS), panda_link5 / panda_link7 among them.
-->
<robot name="panda">
  <link name="panda_link0">
    <collision>
      <origin xyz="-0.04125 0 0.07505"/>
      <geometry><box size="0.2357 0.1994 0.1401"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <!-- a = 0, d = 0.333, alpha = 0 -->
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>

  <link name="panda_link1">
    <collision>
      <geometry><mesh filename="meshes/panda_link1.stl"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <!-- a = 0, d = 0, alpha = -pi/2 -->
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>

  <link name="panda_link2">
    <collision>
      <geometry><mesh filename="meshes/panda_link2.stl"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <!-- a = 0, d = 0.316, alpha = pi/2: xyz = (0, -0.316, 0) -->
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>

  <link name="panda_link3">
    <collision>
      <geometry><mesh filename="meshes/panda_link3.stl"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <!-- a = 0.0825, d = 0, alpha = pi/2 -->
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>

  <link name="panda_link4">
    <collision>
      <geometry><mesh filename="meshes/panda_link4.stl"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <!-- a = -0.0825, d = 0.384, alpha = -pi/2: xyz = (-0.0825, 0.384, 0) -->
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>

  <link name="panda_link5">
    <collision>
      <geometry><mesh filename="meshes/panda_link5.stl"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <!-- a = 0, d = 0, alpha = pi/2 -->
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>

  <link name="panda_link6">
    <collision>
      <geometry><mesh filename="meshes/panda_link6.stl"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <!-- a = 0.088, d = 0, alpha = pi/2 -->
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>

  <link name="panda_link7">
    <collision>
      <geometry><mesh filename="meshes/panda_link7.stl"/></geometry>
    </collision>
  </link>

  <!-- The flange: d = 0.107 along joint 7's axis. -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>

  <link name="panda_link8"/>

  <!-- The hand on the flange, turned -pi/4 about z. -->
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>

  <link name="panda_hand">
    <!-- The palm: the hand's mesh with the margin; tool frame center (0, -0.00175, -0.0834). -->
    <collision>
      <origin xyz="0 -0.00175 0.02"/>
      <geometry><box size="0.0734 0.2145 0.102"/></geometry>
    </collision>
  </link>

  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>

  <link name="panda_hand_tcp"/>

  <!-- Each finger moves w/2 along +-y of the hand; its box spans -0.0049..0.0589 m along z
       from the finger joint (0.0584 m above the hand), so 0.0139 m past the TCP. -->
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="70"/>
  </joint>

  <link name="panda_leftfinger">
    <!-- The finger's mesh with the margin but at the inner face (y = 0, the pad). -->
    <collision>
      <origin xyz="0 0.01575 0.027"/>
      <geometry><box size="0.031 0.0315 0.0638"/></geometry>
    </collision>
  </link>

  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="70"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>

  <link name="panda_rightfinger">
    <!-- The left finger's box mirrored (the finger mesh turned pi about z). -->
    <collision>
      <origin xyz="0 -0.01575 0.027"/>
      <geometry><box size="0.031 0.0315 0.0638"/></geometry>
    </collision>
  </link>
</robot>
