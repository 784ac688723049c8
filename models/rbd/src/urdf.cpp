#include "belay/rbd/urdf.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

namespace belay::rbd {

namespace {

// Collects urdfdom's console_bridge messages while one document is parsed.
// urdfdom reports some malformed values (e.g. a mass that is not a number) only
// as an error message and still returns a model: any error message is fatal.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors_.empty()) errors_ += "; ";
      errors_ += text;
    }
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

// Refuses a document whose joints form a directed cycle, before urdfdom sees
// it: urdfdom links such a graph with shared_ptrs in both directions and leaks
// it when it then fails ("No root link found"). Anything else that is wrong is
// left to urdfdom and to the Builder.
void check_no_cycle(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  struct Edge {
    std::string child, joint;
  };
  std::map<std::string, std::vector<Edge>> children;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* pl = p ? p->Attribute("link") : nullptr;
    const char* cl = c ? c->Attribute("link") : nullptr;
    if (!name || !pl || !cl) continue;
    children[pl].push_back(Edge{cl, name});
  }
  // Iterative depth-first search with colours (0 new, 1 on the path, 2 done).
  std::map<std::string, int> colour;
  for (const auto& [start, edges] : children) {
    if (colour[start] != 0) continue;
    std::vector<std::pair<std::string, std::size_t>> stack{{start, 0}};
    colour[start] = 1;
    while (!stack.empty()) {
      auto& [link, next] = stack.back();
      const auto it = children.find(link);
      if (it == children.end() || next >= it->second.size()) {
        colour[link] = 2;
        stack.pop_back();
        continue;
      }
      const Edge e = it->second[next++];
      const int c = colour[e.child];
      if (c == 1) {
        std::string path;
        bool on = false;
        for (const auto& [l, n] : stack) {
          if (l == e.child) on = true;
          if (on) path += l + " -> ";
        }
        path += e.child;
        throw ModelError(source + ": joint '" + e.joint + "': the joints form a cycle (" + path +
                         ")");
      }
      if (c == 0) {
        colour[e.child] = 1;
        stack.emplace_back(e.child, 0);
      }
    }
  }
}

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, const std::string& source) {
  check_no_cycle(xml, source);
  std::lock_guard<std::mutex> lock(parse_mutex());
  CaptureHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model || !thrown.empty() || !handler.errors().empty()) {
    std::string why = handler.errors();
    if (!thrown.empty()) why += (why.empty() ? "" : "; ") + thrown;
    if (why.empty()) why = "urdfdom rejected the document";
    throw ModelError(source + ": URDF does not parse: " + why);
  }
  return model;
}

class Builder {
 public:
  Builder(const urdf::ModelInterface& urdf, const UrdfOptions& options, std::string source)
      : urdf_(urdf), options_(options), source_(std::move(source)) {}

  Model build() {
    model_.set_name(urdf_.getName());
    model_.set_gravity(options_.gravity);
    urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) fail("robot", urdf_.getName(), "no root link");
    check_tree(root);
    const Inertia<double> Y = inertia(*root);
    if (options_.root == RootJoint::FreeFlyer) {
      const JointIndex id = model_.add_joint(0, JointType::FreeFlyer, Eigen::Vector3d::UnitZ(),
                                             SE3<double>(), options_.root_joint_name);
      const FrameIndex jf = model_.nframes() - 1;
      model_.append_body(id, Y);
      body_frame_[root->name] =
          model_.add_frame(Frame{root->name, FrameType::Body, id, jf, SE3<double>()});
    } else {
      // As Pinocchio's buildModel without a root joint: only a BODY frame, on the universe.
      model_.append_body(0, Y);
      body_frame_[root->name] =
          model_.add_frame(Frame{root->name, FrameType::Body, 0, 0, SE3<double>()});
    }
    for (const urdf::LinkSharedPtr& child : root->child_links) visit(*child);
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& name,
                         const std::string& why) const {
    throw ModelError(source_ + ": " + element + " '" + name + "': " + why);
  }

  // Every link reachable exactly once from the root: no link with two parents,
  // no cycle, no link disconnected from the root.
  void check_tree(const urdf::LinkConstSharedPtr& root) {
    std::set<std::string> seen;
    std::vector<urdf::LinkConstSharedPtr> stack{root};
    seen.insert(root->name);
    while (!stack.empty()) {
      urdf::LinkConstSharedPtr l = stack.back();
      stack.pop_back();
      for (const urdf::JointSharedPtr& j : l->child_joints) {
        if (!seen.insert(j->child_link_name).second)
          fail("link", j->child_link_name,
               "reached twice (it is the child of more than one joint, e.g. '" + j->name +
                   "', or the joints form a cycle)");
      }
      for (const urdf::LinkSharedPtr& c : l->child_links) stack.push_back(c);
    }
    for (const auto& [name, link] : urdf_.links_) {
      if (!seen.count(name))
        fail("link", name,
             "not connected to the root link '" + root->name +
                 "' (the joints form a cycle or the tree is split)");
    }
  }

  static bool finite(const urdf::Vector3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  }

  SE3<double> pose(const urdf::Pose& P, const std::string& element, const std::string& name) const {
    const urdf::Rotation& r = P.rotation;
    if (!finite(P.position) || !std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) ||
        !std::isfinite(r.w))
      fail(element, name, "non-finite origin");
    const Eigen::Matrix3d R = Eigen::Quaterniond(r.w, r.x, r.y, r.z).matrix();
    return SE3<double>(R, Eigen::Vector3d(P.position.x, P.position.y, P.position.z));
  }

  // The link's inertia about its frame origin (Pinocchio: Inertia(m, c, R I R^T)).
  Inertia<double> inertia(const urdf::Link& link) const {
    if (!link.inertial) return Inertia<double>::Zero();
    const urdf::Inertial& in = *link.inertial;
    const SE3<double> P = pose(in.origin, "link", link.name);
    const double vals[] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    for (double x : vals)
      if (!std::isfinite(x)) fail("link", link.name, "non-finite <inertial> value");
    if (in.mass < 0) fail("link", link.name, "negative mass " + std::to_string(in.mass));
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    return Inertia<double>::from_com(in.mass, P.p, P.R * I * P.R.transpose());
  }

  JointLimits limits(const urdf::Joint& j, JointType type) const {
    JointLimits L;
    const double inf = std::numeric_limits<double>::infinity();
    if (j.limits) {
      const urdf::JointLimits& l = *j.limits;
      const double vals[] = {l.lower, l.upper, l.effort, l.velocity};
      for (double x : vals)
        if (std::isnan(x)) fail("joint", j.name, "NaN in <limit>");
      L.effort = Eigen::VectorXd::Constant(1, l.effort);
      L.velocity = Eigen::VectorXd::Constant(1, l.velocity);
      if (type != JointType::RevoluteUnbounded) {
        L.lower_position = Eigen::VectorXd::Constant(1, l.lower);
        L.upper_position = Eigen::VectorXd::Constant(1, l.upper);
      }
    } else {
      L.effort = Eigen::VectorXd::Constant(1, inf);
      L.velocity = Eigen::VectorXd::Constant(1, inf);
    }
    return L;
  }

  void visit(const urdf::Link& link) {
    const urdf::JointSharedPtr& jp = link.parent_joint;
    if (!jp) fail("link", link.name, "has no parent joint");
    const urdf::Joint& j = *jp;
    const auto pit = body_frame_.find(j.parent_link_name);
    if (pit == body_frame_.end())
      fail("joint", j.name, "parent link '" + j.parent_link_name + "' not yet built");
    const FrameIndex parent_frame = pit->second;
    const Frame pf = model_.frame(parent_frame);
    const SE3<double> placement =
        pf.placement * pose(j.parent_to_joint_origin_transform, "joint", j.name);
    const Inertia<double> Y = inertia(link);
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite()) fail("joint", j.name, "non-finite axis");

    auto movable = [&](JointType type, JointIndex parent_joint) {
      if (type != JointType::FreeFlyer && !(axis.norm() > 1e-12))
        fail("joint", j.name, "zero axis");
      JointLimits L = type == JointType::FreeFlyer ? JointLimits{} : limits(j, type);
      const JointIndex id =
          model_.add_joint(parent_joint, type, axis, placement, j.name, L, parent_frame);
      const FrameIndex jf = model_.nframes() - 1;
      model_.append_body(id, Y);
      body_frame_[link.name] =
          model_.add_frame(Frame{link.name, FrameType::Body, id, jf, SE3<double>()});
    };

    switch (j.type) {
      case urdf::Joint::REVOLUTE:
        movable(JointType::Revolute, pf.parent_joint);
        break;
      case urdf::Joint::CONTINUOUS:
        movable(JointType::RevoluteUnbounded, pf.parent_joint);
        break;
      case urdf::Joint::PRISMATIC:
        movable(JointType::Prismatic, pf.parent_joint);
        break;
      case urdf::Joint::FIXED: {
        const FrameIndex fid = model_.add_frame(
            Frame{j.name, FrameType::FixedJoint, pf.parent_joint, parent_frame, placement});
        model_.append_body(pf.parent_joint, Y, placement);
        body_frame_[link.name] =
            model_.add_frame(Frame{link.name, FrameType::Body, pf.parent_joint, fid, placement});
        break;
      }
      case urdf::Joint::FLOATING:
        if (pf.parent_joint != 0)
          fail("joint", j.name,
               "unsupported joint type 'floating' inside the tree (only allowed directly below a "
               "link fixed to "
               "the world, with a fixed-base root)");
        movable(JointType::FreeFlyer, 0);
        break;
      case urdf::Joint::PLANAR:
        fail("joint", j.name, "unsupported joint type 'planar'");
      default:
        fail("joint", j.name, "unknown joint type");
    }
    for (const urdf::LinkSharedPtr& child : link.child_links) visit(*child);
  }

  const urdf::ModelInterface& urdf_;
  const UrdfOptions& options_;
  std::string source_;
  Model model_;
  std::map<std::string, FrameIndex> body_frame_;
};

}  // namespace

int xml_nesting_depth(std::string_view x, int limit) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  auto skip_past = [&](std::string_view end) {
    const std::size_t at = x.find(end, i);
    i = at == std::string_view::npos ? x.size() : at + end.size();
  };
  while (i < x.size()) {
    const std::size_t lt = x.find('<', i);
    if (lt == std::string_view::npos) break;
    i = lt + 1;
    const std::string_view rest = x.substr(i);
    if (rest.starts_with("!--")) {
      skip_past("-->");
    } else if (rest.starts_with("![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("?")) {
      skip_past("?>");
    } else if (rest.starts_with("!")) {
      skip_past(">");  // <!DOCTYPE ...>: no elements inside that TinyXML would nest
    } else if (rest.starts_with("/")) {
      if (depth > 0) --depth;
      skip_past(">");
    } else {
      // A start tag: up to its '>' outside quoted attribute values; "/>" closes it at once.
      char quote = 0, prev = 0;
      while (i < x.size()) {
        const char c = x[i++];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
        prev = c;
      }
      if (prev != '/') {
        if (++depth > deepest) deepest = depth;
        if (deepest > limit) return limit + 1;
      }
    }
  }
  return deepest;
}

Model build_model_from_urdf_string(const std::string& xml, const UrdfOptions& options,
                                   const std::string& source_name) {
  if (xml.size() > max_urdf_bytes)
    throw ModelError(source_name + ": " + std::to_string(xml.size()) +
                     " bytes, more than the limit for a URDF (" + std::to_string(max_urdf_bytes) +
                     " bytes)");
  if (xml_nesting_depth(xml) > max_urdf_depth)
    throw ModelError(source_name + ": elements nested deeper than " +
                     std::to_string(max_urdf_depth) + " levels (the limit for a URDF)");
  urdf::ModelInterfaceSharedPtr urdf = parse(xml, source_name);
  try {
    return Builder(*urdf, options, source_name).build();
  } catch (const ModelError&) {
    throw;
  } catch (const Error& e) {
    throw ModelError(source_name + ": " + e.what());
  }
}

Model build_model_from_urdf_file(const std::string& path, const UrdfOptions& options) {
  // An ifstream opens a directory and then reads nothing: say what is wrong instead of
  // letting urdfdom report an empty document.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ModelError(path + ": is a directory, not a URDF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > max_urdf_bytes)
    throw ModelError(path + ": " + std::to_string(size) +
                     " bytes, more than the limit for a URDF (" + std::to_string(max_urdf_bytes) +
                     " bytes)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ModelError(path + ": cannot read URDF file");
  return build_model_from_urdf_string(ss.str(), options, path);
}

}  // namespace belay::rbd
