<?xml version="1.0"?>
<!--
  A finger as a serial chain of revolute joints given by classical (distal) Denavit-Hartenberg rows,
  SynGrasp's convention: T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), the joint value replacing theta.

  Link i carries the frame of DH frame i-1 rotated by q_i, so joint i turns about its own z axis and the
  constant part Tz(d_i) Tx(a_i) Rx(alpha_i) becomes the origin of joint i+1 (or of the tip frame). The
  fingertip frame `<name>_tip` is SynGrasp's fingertip: the origin of the last DH frame.

  Parameters
    name        finger name; joints <name>_j1..n, links <name>_link1..n, tip frame <name>_tip
    parent      link the finger is attached to (the palm)
    xyz rpy     the finger base pose in the parent link [m, rad]
    dh          list of [alpha, a, d] rows, proximal to distal [rad, m, m]
    lower upper lists of joint limits [rad], one per joint
    velocity    joint velocity limit [rad/s]
    radius      radius of the phalanx capsules [m]
    mimic_last  when true the last joint is a URDF mimic of the one before it (1:1 coupling)
    material    name of a material the including file defines (the phalanges' colour)
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- One phalanx: joint i, link i, then recurse on i+1; the tip frame closes the chain. -->
  <xacro:macro name="phalanx" params="name parent i dh lower upper velocity radius mimic_last material xyz rpy">
    <xacro:property name="row" value="${dh[i - 1]}"/>
    <xacro:property name="seg_len" value="${sqrt(row[1]**2 + row[2]**2)}"/>
    <joint name="${name}_j${i}" type="revolute">
      <parent link="${parent}"/>
      <child link="${name}_link${i}"/>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <axis xyz="0 0 1"/>
      <limit lower="${lower[i - 1]}" upper="${upper[i - 1]}" effort="1.0" velocity="${velocity}"/>
      <xacro:if value="${mimic_last and i == len(dh)}">
        <mimic joint="${name}_j${i - 1}" multiplier="1.0" offset="0.0"/>
      </xacro:if>
    </joint>
    <link name="${name}_link${i}">
      <!-- knuckle at the joint, then the phalanx from the joint to the next DH frame -->
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><sphere radius="${radius}"/></geometry>
        <material name="${material}"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><sphere radius="${radius}"/></geometry>
      </collision>
      <xacro:if value="${seg_len > 0}">
        <visual>
          <origin xyz="${row[1] / 2} 0 ${row[2] / 2}" rpy="0 ${atan2(row[1], row[2])} 0"/>
          <geometry><cylinder radius="${radius}" length="${seg_len}"/></geometry>
          <material name="${material}"/>
        </visual>
        <collision>
          <origin xyz="${row[1] / 2} 0 ${row[2] / 2}" rpy="0 ${atan2(row[1], row[2])} 0"/>
          <geometry><cylinder radius="${radius}" length="${seg_len}"/></geometry>
        </collision>
      </xacro:if>
    </link>
    <xacro:if value="${i &lt; len(dh)}">
      <xacro:phalanx name="${name}" parent="${name}_link${i}" i="${i + 1}" dh="${dh}"
                     lower="${lower}" upper="${upper}" velocity="${velocity}" radius="${radius * 0.92}"
                     mimic_last="${mimic_last}" material="${material}"
                     xyz="${row[1]} 0 ${row[2]}" rpy="${row[0]} 0 0"/>
    </xacro:if>
    <xacro:if value="${i == len(dh)}">
      <joint name="${name}_tip_joint" type="fixed">
        <parent link="${name}_link${i}"/>
        <child link="${name}_tip"/>
        <origin xyz="${row[1]} 0 ${row[2]}" rpy="${row[0]} 0 0"/>
      </joint>
      <link name="${name}_tip">
        <visual>
          <origin xyz="0 0 0" rpy="0 0 0"/>
          <geometry><sphere radius="${radius}"/></geometry>
          <material name="${material}"/>
        </visual>
        <collision>
          <origin xyz="0 0 0" rpy="0 0 0"/>
          <geometry><sphere radius="${radius}"/></geometry>
        </collision>
      </link>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="finger"
               params="name parent xyz rpy dh lower upper velocity radius mimic_last:=False material">
    <xacro:phalanx name="${name}" parent="${parent}" i="1" dh="${dh}" lower="${lower}" upper="${upper}"
                   velocity="${velocity}" radius="${radius}" mimic_last="${mimic_last}" material="${material}"
                   xyz="${xyz}" rpy="${rpy}"/>
  </xacro:macro>

</robot>
