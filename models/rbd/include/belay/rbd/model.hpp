// belay::rbd::Model — the immutable description of a kinematic tree (double parameters).
//
// The layout follows Pinocchio:
//  * Joint 0 is the "universe" (fixed world). Joints 1..njoints-1 are stored in
//    depth-first order from the root, so parent(i) < i.
//  * Each joint carries the body attached to it: the inertias of the link it
//    moves and of every link welded to it by fixed joints, all expressed in the
//    joint frame.
//  * q and v are the concatenation of the joints' configuration / velocity
//    segments in joint order (idx_q / idx_v).
//  * Frames name points of interest: "universe", every movable joint (JOINT),
//    every fixed joint (FIXED_JOINT), every link (BODY), and user frames (OP_FRAME).
//    A frame is attached to a joint with a constant placement.
//
// Joint types and their configuration:
//   FreeFlyer          nq 7, nv 6: q = [p (3); quaternion x y z w (4)],
//                      v = [linear; angular] in the LOCAL (child) frame.
//   Revolute           nq 1, nv 1: angle.
//   RevoluteUnbounded  nq 2, nv 1: q = (cos θ, sin θ) — Pinocchio's convention for
//                      URDF "continuous" joints; the placement uses the two raw
//                      entries (no renormalisation), integrate() keeps them on the circle.
//   Prismatic          nq 1, nv 1: displacement along the axis.
// Axes are unit vectors; X/Y/Z-aligned axes are flagged so the algorithms use
// the cheaper specialised formulas (Pinocchio's JointModelRX, PY, RUBZ, ...).
//
// A Model is built once (by the URDF loader or by the add_* functions) and then
// treated as immutable: a Data created from it caches its constants, so create
// the Data after the model is complete.
#pragma once

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "belay/rbd/spatial.hpp"

namespace belay::rbd {

using JointIndex = std::size_t;
using FrameIndex = std::size_t;

// Base of every error thrown by belay::rbd.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// A model description that cannot be built (bad URDF, unsupported joint, ...).
class ModelError : public Error {
 public:
  using Error::Error;
};
// A bad argument to an algorithm or query (wrong size, non-finite value, unknown name).
class InputError : public Error {
 public:
  using Error::Error;
};

enum class JointType { Universe, FreeFlyer, Revolute, RevoluteUnbounded, Prismatic };
enum class AxisKind { X, Y, Z, Unaligned };
enum class FrameType { OpFrame, Joint, FixedJoint, Body };
// Reference frame of a Jacobian, velocity or acceleration (Pinocchio semantics):
//  LOCAL:               the frame's own axes, at the frame's origin.
//  LOCAL_WORLD_ALIGNED: world axes, at the frame's origin (linear = d/dt of the
//                       world position of the origin).
//  WORLD:               world axes, at the world origin (spatial velocity).
enum class ReferenceFrame { Local, LocalWorldAligned, World };

const char* to_string(JointType t);
const char* to_string(FrameType t);
const char* to_string(ReferenceFrame rf);

struct Joint {
  std::string name;
  JointType type = JointType::Universe;
  AxisKind axis_kind = AxisKind::Unaligned;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit; unused for FreeFlyer
  JointIndex parent = 0;
  SE3<double> placement;    // joint frame (q = neutral) in the parent joint frame
  Inertia<double> inertia;  // attached bodies, in the joint frame
  int idx_q = 0, idx_v = 0, nq = 0, nv = 0;
  // placement.R is exactly the identity (set by add_joint). For a prismatic
  // joint liMi is then a pure translation and the algorithms skip the rotations.
  bool placement_rotation_identity = false;
  bool pure_translation() const {
    return type == JointType::Prismatic && placement_rotation_identity;
  }
};

struct Frame {
  std::string name;
  FrameType type = FrameType::OpFrame;
  JointIndex parent_joint = 0;
  FrameIndex parent_frame = 0;
  SE3<double> placement;  // in the parent joint frame
};

// Limits of one joint as given to add_joint (sizes nq / nv of the joint; empty = unbounded).
struct JointLimits {
  Eigen::VectorXd lower_position, upper_position;  // nq
  Eigen::VectorXd effort, velocity;                // nv
};

class Model {
 public:
  // An empty model: only the universe joint and frame.
  Model();

  // ---- building ----
  // Adds a joint below `parent` with the given placement; returns its index.
  // The axis (ignored for FreeFlyer) is normalised; an axis within 1e-12 of a
  // unit X, Y or Z vector is treated as exactly that axis (as Pinocchio does).
  // Also adds a JOINT frame with the joint's name.
  JointIndex add_joint(JointIndex parent, JointType type, const Eigen::Vector3d& axis,
                       const SE3<double>& placement, const std::string& name,
                       const JointLimits& limits = {}, FrameIndex parent_frame = 0);
  // Adds an inertia, given in a frame placed at `placement` in the joint frame.
  void append_body(JointIndex joint, const Inertia<double>& Y, const SE3<double>& placement = {});
  // Adds a frame; returns its index. Throws ModelError for a bad parent joint.
  FrameIndex add_frame(const Frame& frame);
  void set_gravity(const Eigen::Vector3d& g) { gravity_ = g; }
  void set_name(std::string name) { name_ = std::move(name); }

  // ---- sizes ----
  const std::string& name() const { return name_; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  std::size_t njoints() const { return joints_.size(); }  // including the universe
  std::size_t nframes() const { return frames_.size(); }

  // ---- access ----
  const Joint& joint(JointIndex i) const { return joints_.at(i); }
  const std::vector<Joint>& joints() const { return joints_; }
  const Frame& frame(FrameIndex i) const { return frames_.at(i); }
  const std::vector<Frame>& frames() const { return frames_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }
  // Sum of the masses of joints 1..njoints-1 (as Pinocchio's computeTotalMass:
  // bodies welded to the universe, e.g. a fixed base's root link, are excluded).
  double total_mass() const;

  // Index of a joint by name; throws InputError listing the known joints.
  JointIndex joint_id(std::string_view name) const;
  bool has_joint(std::string_view name) const;
  // Index of the first frame with that name (frame order; a link and a joint
  // may share a name); throws InputError listing the known frames.
  FrameIndex frame_id(std::string_view name) const;
  // Same, restricted to one frame type.
  FrameIndex frame_id(std::string_view name, FrameType type) const;
  bool has_frame(std::string_view name) const;

  // Joint names in joint order (without the universe).
  std::vector<std::string> joint_names() const;
  // Name of each velocity / configuration coordinate: "<joint>" for 1-dof
  // joints, "<joint>[k]" for the others.
  std::vector<std::string> q_names() const;
  std::vector<std::string> v_names() const;

  // ---- limits (size nq / nv; unbounded = +-infinity) ----
  const Eigen::VectorXd& lower_position_limit() const { return lower_; }
  const Eigen::VectorXd& upper_position_limit() const { return upper_; }
  const Eigen::VectorXd& effort_limit() const { return effort_; }
  const Eigen::VectorXd& velocity_limit() const { return velocity_; }

  // Joints on the path from the universe to joint i, root first (excluding 0).
  std::vector<JointIndex> support(JointIndex i) const;

  // Human-readable summary (joints with q/v indices, frames, masses).
  std::string describe() const;

 private:
  std::string name_;
  int nq_ = 0, nv_ = 0;
  std::vector<Joint> joints_;
  std::vector<Frame> frames_;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  Eigen::VectorXd lower_, upper_, effort_, velocity_;
};

// Throws InputError unless q has size nq and v, a have size nv (pass -1 to skip).
void check_sizes(const Model& model, Eigen::Index q_size, Eigen::Index v_size, Eigen::Index a_size,
                 const char* where);

}  // namespace belay::rbd
