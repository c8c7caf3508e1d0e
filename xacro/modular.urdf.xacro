<?xml version="1.0"?>
<!--
  The modular three-fingered robotic hand of Gioioso et al. (SynGrasp's SGmodularHand): 3 identical
  fingers of 3 one-DoF modules (9 DoF). Geometry: SynGrasp 2.2 SGmodularHand, links 38, 38, 31 mm
  (DH rows [0 38 0 0; 0 38 0 0; 0 31 0 0]); the modules are 42 x 33 x 16 mm (paper, section V), so
  the phalanges are drawn as 16 mm thick capsules. Joints are declared f1, f2, f3, proximal to distal:
  SynGrasp's joint vector without its virtual wrist.

  Hand frame: the palm lies in the x-y plane with the finger bases at (48, 0, 0), (0, 52, 0) and
  (-48, 0, 0) mm; at q = 0 each finger points straight out of the palm edge, positive angles curl it
  towards -z.

  Joint limits: -pi/2 .. pi/2 rad on every joint, the +-90 deg travel of the hobby-servo modules the
  hand is built from (check your build). Velocity limit 5.2 rad/s (a 0.2 s/60 deg servo, no load).
-->
<robot name="modular" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="finger.xacro"/>

  <material name="module"><color rgba="0.20 0.45 0.80 1"/></material>
  <material name="base_plate"><color rgba="0.30 0.30 0.33 1"/></material>

  <xacro:property name="dh" value="${[[0.0, 38 / 1000, 0.0], [0.0, 38 / 1000, 0.0], [0.0, 31 / 1000, 0.0]]}"/>
  <xacro:property name="lower" value="${[-pi / 2, -pi / 2, -pi / 2]}"/>
  <xacro:property name="upper" value="${[pi / 2, pi / 2, pi / 2]}"/>

  <link name="palm">
    <visual>
      <origin xyz="0 ${16 / 1000} ${8 / 1000}" rpy="0 0 0"/>
      <geometry><box size="${96 / 1000} ${84 / 1000} ${16 / 1000}"/></geometry>
      <material name="base_plate"/>
    </visual>
    <collision>
      <origin xyz="0 ${16 / 1000} ${8 / 1000}" rpy="0 0 0"/>
      <geometry><box size="${96 / 1000} ${84 / 1000} ${16 / 1000}"/></geometry>
    </collision>
  </link>

  <!-- f1 base [1 0 0 48; 0 0 1 0; 0 -1 0 0] = Rx(-pi/2) at (48, 0, 0) mm -->
  <xacro:finger name="f1" parent="palm" xyz="${48 / 1000} 0 0" rpy="${-pi / 2} 0 0"
                dh="${dh}" lower="${lower}" upper="${upper}" velocity="5.2" radius="0.008" material="module"/>
  <!-- f2 base [0 0 -1 0; 1 0 0 52; 0 -1 0 0] = Rz(pi/2) Rx(-pi/2) at (0, 52, 0) mm -->
  <xacro:finger name="f2" parent="palm" xyz="0 ${52 / 1000} 0" rpy="${-pi / 2} 0 ${pi / 2}"
                dh="${dh}" lower="${lower}" upper="${upper}" velocity="5.2" radius="0.008" material="module"/>
  <!-- f3 base [-1 0 0 -48; 0 0 -1 0; 0 -1 0 0] = Rz(pi) Rx(-pi/2) at (-48, 0, 0) mm -->
  <xacro:finger name="f3" parent="palm" xyz="${-48 / 1000} 0 0" rpy="${-pi / 2} 0 ${pi}"
                dh="${dh}" lower="${lower}" upper="${upper}" velocity="5.2" radius="0.008" material="module"/>
</robot>
