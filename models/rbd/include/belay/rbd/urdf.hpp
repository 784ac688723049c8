// belay::rbd URDF loader (urdfdom), building a Model as Pinocchio's buildModel does.
//
// Tree and joint order. The model is built depth-first from the URDF root link.
// The sub-trees hanging from one link are visited in urdfdom's order of that
// link's child joints, which is the order of the joint NAMES (urdfdom stores
// joints in a std::map<name, joint>), NOT the order in the file. Pinocchio's
// URDF parser visits them the same way, so q / v / frame indices agree with
// Pinocchio's for the same file.
//
// Root. With RootJoint::FreeFlyer (default) a free-flyer named "root_joint" is
// added between the universe and the root link (Pinocchio's
// buildModel(urdf, JointModelFreeFlyer(), model)). With RootJoint::Fixed the
// root link is welded to the universe (its inertia then belongs to the
// universe and takes no part in the dynamics), and a URDF "floating" joint
// whose parent link is welded to the universe becomes a free-flyer, as in
// Pinocchio; any other floating joint is refused.
//
// Joints. revolute -> Revolute, continuous -> RevoluteUnbounded (nq 2: cos, sin;
// Pinocchio's JointModelRUB*), prismatic -> Prismatic, fixed -> merged into the
// parent joint's body (inertia added, frames kept); planar is refused.
// Axes are normalised.
//
// Frames (in this order, as Pinocchio): "universe"; for the root: "root_joint"
// (JOINT; free-flyer only) and the root link (BODY); then, depth-first, for each joint a JOINT
// (movable) or FIXED_JOINT (fixed) frame named after the joint followed by a BODY frame named after
// its child link. Every link and every joint therefore has a frame.
//
// Limits: revolute / prismatic position, effort and velocity limits from
// <limit>; continuous joints get [-1.01, 1.01] on cos and sin (as Pinocchio);
// the free-flyer has infinite translation bounds and [-1.01, 1.01] on the
// quaternion; missing values are +-infinity.
//
// Limits. Before any XML parser sees the text (TinyXML recurses once per element level, and
// urdfdom parses the document twice), a linear scan refuses a document nested deeper than
// max_urdf_depth elements, and a file or string larger than max_urdf_bytes is refused unread:
// ModelError "<source>: ..." naming the limit. A URDF is 5 levels deep (robot, link, visual,
// geometry, mesh); meshes are separate files.
//
// Errors are ModelError with the source (file name or "<string>"), the element
// and the reason: a document that does not parse (urdfdom's own message is
// included), a file that cannot be read (or is a directory), an unsupported joint type, more than
// one root, a link with more than one parent, a cycle / link not connected to
// the root, non-finite or invalid numbers (negative mass, zero axis).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "belay/rbd/model.hpp"

namespace belay::rbd {

enum class RootJoint { FreeFlyer, Fixed };

struct UrdfOptions {
  RootJoint root = RootJoint::FreeFlyer;
  std::string root_joint_name = "root_joint";  // name of the free-flyer root joint
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
};

inline constexpr std::size_t max_urdf_bytes = std::size_t{64} << 20;  // 64 MiB
inline constexpr int max_urdf_depth = 64;

// The deepest nesting of elements in an XML text, found without parsing it (comments, CDATA,
// processing instructions, declarations and quoted attribute values are skipped; a malformed
// text is counted as well as it goes). Stops counting once `limit` is exceeded (returns
// limit + 1).
int xml_nesting_depth(std::string_view xml, int limit = max_urdf_depth);

Model build_model_from_urdf_file(const std::string& path, const UrdfOptions& options = {});
Model build_model_from_urdf_string(const std::string& xml, const UrdfOptions& options = {},
                                   const std::string& source_name = "<string>");

}  // namespace belay::rbd
