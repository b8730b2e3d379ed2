<?xml version="1.0"?>
<!--
  Franka Emika Panda for pomnetf: our own description, written from Franka's published
  kinematic parameters and joint limits (the robot's datasheet / "Robot and interface
  specifications"), with our own primitive collision shapes.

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

  Collision shapes: capsules, cylinders, spheres and boxes around each link, about 5 mm
  outside its outer surface; capsule `length` is the cylindrical part between the caps'
  centers. The base shape stops 5 mm above the floor it stands on. The hand's shapes, stated
  in the panda_hand_tcp frame (z = approach, out of the palm; y = the fingers' closing axis;
  origin between the fingertip pads), are: the palm, a box of half-extents
  (0.03, 0.10, 0.03) centered at (0, 0, -0.07); each finger, a box of half-extents
  (0.01, 0.0105, 0.027) centered at (0, +-(w/2 + 0.0105), -0.018) for the opening w.
-->
<robot name="panda">
  <link name="panda_link0">
    <collision>
      <origin xyz="-0.041 0 0.0725"/>
      <geometry><box size="0.225 0.19 0.135"/></geometry>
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
      <origin xyz="0 0 -0.1"/>
      <geometry><cylinder radius="0.06" length="0.184"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.06" length="0.07"/></geometry>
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
      <origin xyz="0 -0.097 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.194"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.035"/>
      <geometry><capsule radius="0.06" length="0.07"/></geometry>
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
      <origin xyz="0 0 -0.075"/>
      <geometry><cylinder radius="0.06" length="0.092"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0825 0.0275 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.06" length="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.04 0 -0.02" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.06" length="0.08"/></geometry>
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
      <origin xyz="0 0 0.025"/>
      <geometry><capsule radius="0.06" length="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0825 0.077 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.094"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.04 0.02 0.02" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.06" length="0.08"/></geometry>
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
      <origin xyz="0 0 -0.2325"/>
      <geometry><cylinder radius="0.06" length="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.045 -0.12"/>
      <geometry><capsule radius="0.05" length="0.18"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.065 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.06" length="0.03"/></geometry>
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
      <origin xyz="0 0 0.01"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.088 0.0155 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.046" length="0.133"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.055" length="0.09"/></geometry>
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
      <origin xyz="0 0 0.0795"/>
      <geometry><cylinder radius="0.055" length="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.052 0.052 0.087"/>
      <geometry><sphere radius="0.032"/></geometry>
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
    <!-- The palm: centered 0.07 m behind the TCP (0.1034 - 0.07 = 0.0334 along z). -->
    <collision>
      <origin xyz="0 0 0.0334"/>
      <geometry><box size="0.06 0.2 0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>

  <link name="panda_hand_tcp"/>

  <!-- Each finger moves w/2 along +-y of the hand; its pad box spans 0..0.054 m along z
       from the finger joint (0.0584 m above the hand), so 0.009 m past the TCP. -->
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="70"/>
  </joint>

  <link name="panda_leftfinger">
    <collision>
      <origin xyz="0 0.0105 0.027"/>
      <geometry><box size="0.02 0.021 0.054"/></geometry>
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
    <collision>
      <origin xyz="0 -0.0105 0.027"/>
      <geometry><box size="0.02 0.021 0.054"/></geometry>
    </collision>
  </link>
</robot>
