// Test models (URDF strings) and helpers shared by the rbd tests.
#pragma once

#include <random>
#include <string>

#include <Eigen/Geometry>

#include "belay/rbd.hpp"

namespace rbd_test {

using namespace belay::rbd;

inline std::string rope_biped_path() {
  return BELAY_ROPE_BIPED_URDF;
}

// A branching tree: rpy origins, unnormalised / unaligned / negative axes,
// inertial origins with rpy, off-diagonal inertias, offset CoMs, fixed joints
// (one with mass, one between two moving joints), a continuous joint, and
// sibling joint names out of file order (z_arm is written before a_leg).
// Placeholders: @ELBOW@ (joint type of "elbow") and @TOOL@ (type of "tool_fixed").
inline std::string tree_urdf_template() {
  return R"(<?xml version="1.0"?>
<robot name="tree">
  <link name="torso">
    <inertial>
      <origin xyz="0.02 -0.01 0.05" rpy="0.1 -0.2 0.3"/>
      <mass value="5.0"/>
      <inertia ixx="0.30" ixy="0.01" ixz="-0.02" iyy="0.25" iyz="0.015" izz="0.20"/>
    </inertial>
  </link>
  <joint name="z_arm" type="revolute">
    <parent link="torso"/>
    <child link="arm1"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="10"/>
  </joint>
  <link name="arm1">
    <inertial>
      <origin xyz="0.05 -0.02 0.1" rpy="-0.4 0.25 0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.020" ixy="0.002" ixz="-0.001" iyy="0.015" iyz="0.003" izz="0.010"/>
    </inertial>
  </link>
  <joint name="elbow" type="@ELBOW@">
    <parent link="arm1"/>
    <child link="arm2"/>
    <origin xyz="0.0 0.05 0.25" rpy="0 0.4 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="10"/>
  </joint>
  <link name="arm2">
    <inertial>
      <origin xyz="0.0 0.0 0.12" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.012" ixy="-0.001" ixz="0.0005" iyy="0.011" iyz="0.0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="tool_fixed" type="@TOOL@">
    <parent link="arm2"/>
    <child link="tool"/>
    <origin xyz="0.02 0.0 0.24" rpy="0.2 0.1 -0.3"/>
    <axis xyz="0.6 0.0 0.8"/>
    <limit lower="-1" upper="1" effort="30" velocity="10"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.01 0.02 0.03" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="tool"/>
    <child link="finger"/>
    <origin xyz="0 0 0.05" rpy="0 -0.3 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="10" velocity="1"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="a_leg" type="prismatic">
    <parent link="torso"/>
    <child link="leg1"/>
    <origin xyz="0 -0.1 -0.2" rpy="0.1 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.2" upper="0.2" effort="100" velocity="1"/>
  </joint>
  <link name="leg1">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <joint name="knee" type="revolute">
    <parent link="leg1"/>
    <child link="shin"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0.2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="10"/>
  </joint>
  <link name="shin">
    <inertial>
      <origin xyz="0.01 0 -0.14" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="m_sensor_fixed" type="fixed">
    <parent link="torso"/>
    <child link="sensor"/>
    <origin xyz="0.1 0 0.4" rpy="0 0.5 0"/>
  </joint>
  <link name="sensor">
    <inertial>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
)";
}

inline std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t pos = s.find(from); pos != std::string::npos;
       pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
  return s;
}

inline std::string tree_urdf(const std::string& elbow = "continuous",
                             const std::string& tool = "fixed") {
  return replace_all(replace_all(tree_urdf_template(), "@ELBOW@", elbow), "@TOOL@", tool);
}

inline Model tree_model(RootJoint root = RootJoint::FreeFlyer,
                        const std::string& elbow = "continuous",
                        const std::string& tool = "fixed") {
  UrdfOptions o;
  o.root = root;
  return build_model_from_urdf_string(tree_urdf(elbow, tool), o, "tree.urdf");
}

// Random state with moderate velocities / accelerations.
inline Eigen::VectorXd random_q(const Model& m, std::mt19937& rng) {
  return random_configuration(m, rng);
}
inline Eigen::VectorXd random_v(const Model& m, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(m.nv());
  for (int k = 0; k < m.nv(); ++k) v[k] = u(rng);
  return v;
}

// Rotation vector of a rotation matrix.
inline Eigen::Vector3d log3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

inline double max_abs(const Eigen::MatrixXd& a) {
  return a.size() ? a.cwiseAbs().maxCoeff() : 0.0;
}

}  // namespace rbd_test
