<?xml version="1.0"?>
<!--
  The DLR/HIT II hand as modelled by SynGrasp 2.2 (SGDLRHandII): 5 fingers x 4 revolute joints, the
  4th (distal) joint of each finger coupled 1:1 to the 3rd by the hand's mechanism, written here as a
  URDF <mimic>; 15 actuated DoF. Finger order thumb, index, middle, ring, little; DH rows
  [pi/2 0 0 0; 0 55 0 0; 0 25 0 0; 0 25 0 0] mm for every finger.

  Finger bases: SynGrasp prints them to 6 digits, so its rotations are not exactly orthonormal
  (|B^T B - I| up to 6.5e-7). Each rotation below is the nearest rotation to SynGrasp's (polar
  decomposition), written as roll-pitch-yaw; translations are SynGrasp's, converted to metres. The
  long fingers' bases are Ry(pi/2) turned by -5, 0, 5 and 10 deg about the finger's first axis.

  Hand frame: fingers hang along -z at q = 0, the palm faces +x and flexion curls the fingers towards
  +x. Joint 1 is ab/adduction, joint 2 MCP flexion, joint 3 PIP flexion, joint 4 (DIP) mimics joint 3.

  Joint limits [rad], the DLR/HIT II finger's ranges as commonly reported (check your hand's data):
    ab/adduction -0.35 .. 0.35 (+-20 deg); MCP flexion 0 .. 1.57 (0 .. 90 deg);
    PIP flexion 0 .. 1.57 (0 .. 90 deg); DIP = PIP. Velocity limit 6.28 rad/s (about 360 deg/s).
-->
<robot name="dlr_hit2" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="finger.xacro"/>

  <material name="aluminium"><color rgba="0.72 0.74 0.78 1"/></material>
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>

  <xacro:property name="dh" value="${[[pi / 2, 0.0, 0.0], [0.0, 55 / 1000, 0.0], [0.0, 25 / 1000, 0.0], [0.0, 25 / 1000, 0.0]]}"/>
  <xacro:property name="lower" value="${[-0.35, 0.0, 0.0, 0.0]}"/>
  <xacro:property name="upper" value="${[0.35, 1.57, 1.57, 1.57]}"/>
  <xacro:property name="vel" value="6.28"/>

  <link name="palm">
    <visual>
      <origin xyz="${-14 / 1000} ${2 / 1000} ${-55 / 1000}" rpy="0 0 0"/>
      <geometry><box size="${24 / 1000} ${104 / 1000} ${112 / 1000}"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="${-14 / 1000} ${2 / 1000} ${-55 / 1000}" rpy="0 0 0"/>
      <geometry><box size="${24 / 1000} ${104 / 1000} ${112 / 1000}"/></geometry>
    </collision>
    <!-- the thumb's carrier, from the palm to the thumb base -->
    <visual>
      <origin xyz="${26 / 1000} ${-42 / 1000} ${-72 / 1000}" rpy="0 ${pi / 2 + 0.31} 0"/>
      <geometry><cylinder radius="${11 / 1000}" length="${78 / 1000}"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="${26 / 1000} ${-42 / 1000} ${-72 / 1000}" rpy="0 ${pi / 2 + 0.31} 0"/>
      <geometry><cylinder radius="${11 / 1000}" length="${78 / 1000}"/></geometry>
    </collision>
  </link>

  <!-- thumb base [0.429051 -0.571047 -0.699872 62.569057; -0.187173 -0.8142 0.549586 -44.544548;
                   -0.883675 -0.104803 -0.456218 -80.044647] -->
  <xacro:finger name="thumb" parent="palm"
                xyz="${62.569057 / 1000} ${-44.544548 / 1000} ${-80.044647 / 1000}"
                rpy="-2.9157886472019925 1.0836558466290285 -0.41136005165358513"
                dh="${dh}" lower="${lower}" upper="${upper}" velocity="${vel}" radius="0.0105"
                mimic_last="True" material="aluminium"/>
  <!-- index base [0 -0.087156 0.996195 -2.529881; 0 0.996195 0.087156 -36.800135; -1 0 0 -108.743545] -->
  <xacro:finger name="index" parent="palm" xyz="${-2.529881 / 1000} ${-36.800135 / 1000} ${-108.743545 / 1000}"
                rpy="-0.08726669256002302 ${pi / 2} 0" dh="${dh}" lower="${lower}" upper="${upper}"
                velocity="${vel}" radius="0.0105" mimic_last="True" material="aluminium"/>
  <!-- middle base [0 0 1 -3.7; 0 1 0 -10; -1 0 0 -119.043545] -->
  <xacro:finger name="middle" parent="palm" xyz="${-3.7 / 1000} ${-10 / 1000} ${-119.043545 / 1000}"
                rpy="0 ${pi / 2} 0" dh="${dh}" lower="${lower}" upper="${upper}"
                velocity="${vel}" radius="0.0105" mimic_last="True" material="aluminium"/>
  <!-- ring base [0 0.087156 0.996195 -2.529881; 0 0.996195 -0.087156 16.800135; -1 0 0 -114.043545] -->
  <xacro:finger name="ring" parent="palm" xyz="${-2.529881 / 1000} ${16.800135 / 1000} ${-114.043545 / 1000}"
                rpy="0.08726669256002302 ${pi / 2} 0" dh="${dh}" lower="${lower}" upper="${upper}"
                velocity="${vel}" radius="0.0105" mimic_last="True" material="aluminium"/>
  <!-- little base [0 0.173648 0.984808 0.971571; 0 0.984808 -0.173648 43.396309; -1 0 0 -95.043545] -->
  <xacro:finger name="little" parent="palm" xyz="${0.971571 / 1000} ${43.396309 / 1000} ${-95.043545 / 1000}"
                rpy="0.17453270734272874 ${pi / 2} 0" dh="${dh}" lower="${lower}" upper="${upper}"
                velocity="${vel}" radius="0.0105" mimic_last="True" material="aluminium"/>
</robot>
