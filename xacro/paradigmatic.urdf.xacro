<?xml version="1.0"?>
<!--
  The paradigmatic human-like hand of Gioioso et al. (SynGrasp's SGparadigmatic): 5 fingers x 4 revolute
  joints (20 DoF). Geometry: SynGrasp 2.2 SGparadigmatic, finger bases and DH rows [alpha a theta d]
  in millimetres, converted to metres here. Finger order thumb, index, middle, ring, little; joints are
  declared finger by finger, proximal to distal, which is SynGrasp's joint vector without its virtual
  wrist and the row order of the Santello synergy matrix.

  Hand frame: the palm lies in the x-y plane, fingers point along +y at q = 0 and flex towards -z.
  Joint 1 of each long finger is MCP ab/adduction (about the palm normal z), joints 2-4 flex MCP,
  PIP and DIP.

  Joint limits [rad] (anatomical active ranges, in SynGrasp's joint conventions):
    long fingers  MCP ab/adduction -0.70 .. 0.70  (+-40 deg: active abduction is about +-20-30 deg;
                                                     widened to hold the Santello mean posture, whose
                                                     index and little fingers sit at 26 and 30 deg)
                  MCP flexion      -0.35 .. 1.57  (-20 .. 90 deg)
                  PIP flexion       0.00 .. 1.92  (0 .. 110 deg)
                  DIP flexion      -0.09 .. 1.57  (-5 .. 90 deg)
    thumb         CMC 1            -1.75 .. 0.35  (SynGrasp's thumb chain is not anatomical joint by
                  CMC 2            -0.35 .. 2.10   joint; the ranges span about +-60 deg around the
                  MCP              -1.00 .. 0.70   Santello mean posture qm = -0.98, 1.76, -0.43, 0.09
                  IP               -0.35 .. 1.40   and the thumb's anatomical opposition range)
  Velocity limit 8 rad/s on every joint (peak human finger joint speed is of that order).
-->
<robot name="paradigmatic" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="finger.xacro"/>

  <material name="skin"><color rgba="0.87 0.70 0.58 1"/></material>
  <material name="palm_skin"><color rgba="0.80 0.62 0.50 1"/></material>

  <xacro:property name="long_lower" value="${[-0.70, -0.35, 0.0, -0.09]}"/>
  <xacro:property name="long_upper" value="${[0.70, 1.57, 1.92, 1.57]}"/>
  <xacro:property name="vel" value="8.0"/>

  <link name="palm">
    <visual>
      <origin xyz="${-6.5 / 1000} ${36.5 / 1000} ${8 / 1000}" rpy="0 0 0"/>
      <geometry><box size="${72 / 1000} ${83 / 1000} ${16 / 1000}"/></geometry>
      <material name="palm_skin"/>
    </visual>
    <collision>
      <origin xyz="${-6.5 / 1000} ${36.5 / 1000} ${8 / 1000}" rpy="0 0 0"/>
      <geometry><box size="${72 / 1000} ${83 / 1000} ${16 / 1000}"/></geometry>
    </collision>
  </link>

  <!-- Every finger base is SynGrasp's [0 -1 0 x; 1 0 0 y; 0 0 1 0; 0 0 0 1] = Rz(pi/2) at (x, y, 0) mm. -->
  <!-- thumb: DH [-pi/2 0 0 0; 0 25 0 0; pi/2 15 0 0; 0 10 0 0], base at (-37, 45, 0) mm -->
  <xacro:finger name="thumb" parent="palm" xyz="${-37 / 1000} ${45 / 1000} 0" rpy="0 0 ${pi / 2}"
                dh="${[[-pi / 2, 0.0, 0.0], [0.0, 25 / 1000, 0.0], [pi / 2, 15 / 1000, 0.0], [0.0, 10 / 1000, 0.0]]}"
                lower="${[-1.75, -0.35, -1.00, -0.35]}" upper="${[0.35, 2.10, 0.70, 1.40]}"
                velocity="${vel}" radius="0.0095" material="skin"/>
  <!-- index: DH [-pi/2 0 0 0; 0 37 0 0; 0 30 0 0; 0 15 0 0], base at (-24, 73, 0) mm -->
  <xacro:finger name="index" parent="palm" xyz="${-24 / 1000} ${73 / 1000} 0" rpy="0 0 ${pi / 2}"
                dh="${[[-pi / 2, 0.0, 0.0], [0.0, 37 / 1000, 0.0], [0.0, 30 / 1000, 0.0], [0.0, 15 / 1000, 0.0]]}"
                lower="${long_lower}" upper="${long_upper}" velocity="${vel}" radius="0.0085" material="skin"/>
  <!-- middle: DH [-pi/2 0 0 0; 0 40 0 0; 0 35 0 0; 0 17 0 0], base at (-8, 73, 0) mm -->
  <xacro:finger name="middle" parent="palm" xyz="${-8 / 1000} ${73 / 1000} 0" rpy="0 0 ${pi / 2}"
                dh="${[[-pi / 2, 0.0, 0.0], [0.0, 40 / 1000, 0.0], [0.0, 35 / 1000, 0.0], [0.0, 17 / 1000, 0.0]]}"
                lower="${long_lower}" upper="${long_upper}" velocity="${vel}" radius="0.0088" material="skin"/>
  <!-- ring: DH [-pi/2 0 0 0; 0 37 0 0; 0 30 0 0; 0 15 0 0], base at (8, 73, 0) mm -->
  <xacro:finger name="ring" parent="palm" xyz="${8 / 1000} ${73 / 1000} 0" rpy="0 0 ${pi / 2}"
                dh="${[[-pi / 2, 0.0, 0.0], [0.0, 37 / 1000, 0.0], [0.0, 30 / 1000, 0.0], [0.0, 15 / 1000, 0.0]]}"
                lower="${long_lower}" upper="${long_upper}" velocity="${vel}" radius="0.0082" material="skin"/>
  <!-- little: DH [-pi/2 0 0 0; 0 27 0 0; 0 25 0 0; 0 10 0 0], base at (24, 73, 0) mm -->
  <xacro:finger name="little" parent="palm" xyz="${24 / 1000} ${73 / 1000} 0" rpy="0 0 ${pi / 2}"
                dh="${[[-pi / 2, 0.0, 0.0], [0.0, 27 / 1000, 0.0], [0.0, 25 / 1000, 0.0], [0.0, 10 / 1000, 0.0]]}"
                lower="${long_lower}" upper="${long_upper}" velocity="${vel}" radius="0.0072" material="skin"/>
</robot>
