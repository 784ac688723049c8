#include "scene.hpp"

#include "belay/rbd/urdf.hpp"
#include "belay/run/result_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include "belay/rbd.hpp"

namespace belay::view {

namespace fs = std::filesystem;
using nlohmann::json;
using NamedFrames = std::vector<std::pair<std::string, std::string>>;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A JSON value as a double: numbers, and the strings "inf", "-inf", "nan" the config writes;
// anything else is NaN.
double number(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "inf" || s == "+inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return nan;
}

std::vector<double> numbers(const json& v) {
  std::vector<double> out;
  if (v.is_array())
    for (const json& x : v) out.push_back(number(x));
  return out;
}

// A finite double for the page, rounded to `digits` decimals (shorter JSON); NaN and infinities
// become null.
json rounded(double x, int digits = 6) {
  if (!std::isfinite(x)) return nullptr;
  const double scale = std::pow(10.0, digits);
  const double r = std::round(x * scale) / scale;
  return std::isfinite(r) ? json(r) : json(x);
}

// j[key] if j is an object that has it, else null.
const json& member(const json& j, const char* key) {
  static const json null_value;
  if (!j.is_object()) return null_value;
  const auto it = j.find(key);
  return it == j.end() ? null_value : *it;
}

json finite_or_null(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

// "q[10]" -> {"q", 10}; "x" -> {"x", -1}.
std::pair<std::string, long> split_name(const std::string& name) {
  const auto open = name.find('[');
  if (open == std::string::npos || name.empty() || name.back() != ']') return {name, -1};
  const std::string digits = name.substr(open + 1, name.size() - open - 2);
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; }))
    return {name, -1};
  return {name.substr(0, open), std::stol(digits)};
}

// Sorts "q[2]" before "q[10]" (result.json keeps its keys in character order).
bool natural_less(const std::string& a, const std::string& b) {
  const auto [ba, ia] = split_name(a);
  const auto [bb, ib] = split_name(b);
  if (ba != bb) return ba < bb;
  return ia < ib;
}

std::vector<std::string> sorted_keys(const json& object) {
  std::vector<std::string> keys;
  if (object.is_object())
    for (const auto& [k, v] : object.items()) keys.push_back(k);
  std::sort(keys.begin(), keys.end(), natural_less);
  return keys;
}

std::string read_file(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw std::invalid_argument(path.string() + ": is a directory, not " + what);
  std::ifstream is(path, std::ios::binary);
  if (!is) throw std::invalid_argument(path.string() + ": cannot open " + what);
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

// Silences urdfdom's console messages while it parses (rbd's loader has already reported the
// problems of the document).
class QuietConsole : public console_bridge::OutputHandler {
 public:
  void log(const std::string&, console_bridge::LogLevel, const char*, int) override {}
};

rbd::SE3<double> to_se3(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  const Eigen::Quaterniond r(w, x, y, z);
  return {r.normalized().toRotationMatrix(),
          Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z)};
}

// A pose as [x, y, z, qx, qy, qz, qw] (rounded).
void append_pose(json& out, const rbd::SE3<double>& X) {
  const Eigen::Quaterniond r(X.R);
  for (int i = 0; i < 3; ++i) out.push_back(rounded(X.p[i]));
  out.push_back(rounded(r.x()));
  out.push_back(rounded(r.y()));
  out.push_back(rounded(r.z()));
  out.push_back(rounded(r.w()));
}

json point_json(const Eigen::Vector3d& p) {
  return json::array({rounded(p[0]), rounded(p[1]), rounded(p[2])});
}

NamedFrames to_pairs(const std::vector<ocp::NamedFrame>& frames) {
  NamedFrames out;
  for (const auto& f : frames) out.emplace_back(f.name, f.frame);
  return out;
}

// Only the entries whose frame the model has (points described for another URDF).
NamedFrames existing(const std::string& xml, const std::string& source, const NamedFrames& in) {
  const rbd::Model m = rbd::build_model_from_urdf_string(xml, {}, source);
  NamedFrames out;
  for (const auto& p : in)
    if (m.has_frame(p.second)) out.push_back(p);
  return out;
}

// The wall the terms publish (result.json's visual.surfaces): the first surface's plane, and the
// first gap [z_lo, z_hi] of any of them. Null without surfaces (or in an older result).
json wall_of(const json& result) {
  const json& surfaces = member(member(result, "visual"), "surfaces");
  if (!surfaces.is_array()) return nullptr;
  json wall = nullptr;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const ocp::Surface s =
        ocp::surface_from_json(surfaces[i], "visual.surfaces[" + std::to_string(i) + "]");
    const double len = std::sqrt(s.normal[0] * s.normal[0] + s.normal[1] * s.normal[1] +
                                 s.normal[2] * s.normal[2]);
    if (!(len > 0) || !std::isfinite(len) || !std::isfinite(s.offset)) continue;
    if (wall.is_null())
      wall = {{"normal", {s.normal[0] / len, s.normal[1] / len, s.normal[2] / len}},
              {"offset", s.offset / len},
              {"gap", nullptr}};
    if (s.gap && wall["gap"].is_null() && std::isfinite((*s.gap)[0]) &&
        std::isfinite((*s.gap)[1]) && (*s.gap)[0] < (*s.gap)[1])
      wall["gap"] = {(*s.gap)[0], (*s.gap)[1]};
  }
  return wall;
}

// The schedule: the result's spans, else those of the config's schedule section.
json schedule_of(const json& result) {
  json out = json::array();
  if (result.contains("schedule") && result["schedule"].is_array()) {
    for (const json& s : result["schedule"])
      if (s.is_object() && s.contains("first_interval") && s["first_interval"].is_number() &&
          s.contains("intervals") && s["intervals"].is_number())
        out.push_back({{"action", s.contains("action") && s["action"].is_string()
                                      ? s["action"].get<std::string>()
                                      : std::string("?")},
                       {"first_interval", s["first_interval"].get<long>()},
                       {"intervals", s["intervals"].get<long>()}});
    return out;
  }
  const json config = member(result, "config");
  if (!config.is_object() || !config.contains("schedule") || !config["schedule"].is_array())
    return out;
  long first = 0;
  for (const json& e : config["schedule"]) {
    if (!e.is_object() || !e.contains("intervals") || !e["intervals"].is_number_integer())
      return json::array();
    json actions = e.contains("action") ? json::array({e["action"]}) : e.value("actions", json());
    const long repeat = member(e, "repeat").is_number_integer() ? e["repeat"].get<long>() : 1;
    if (!actions.is_array()) return json::array();
    const long count = e["intervals"].get<long>();
    for (long r = 0; r < repeat; ++r)
      for (const json& a : actions) {
        out.push_back({{"action", a.is_string() ? a.get<std::string>() : a.dump()},
                       {"first_interval", first},
                       {"intervals", count}});
        first += count;
      }
  }
  return out;
}

std::string stem_of(const json& result) {
  if (!result.contains("config_file") || !result["config_file"].is_string()) return "";
  return fs::path(result["config_file"].get<std::string>()).stem().string();
}

}  // namespace

// The one reader of result files (its limits, and every JSON error reported as "not JSON").
json load_result(const std::string& path) {
  return run::read_result(path);
}

const char* to_string(Visual::Shape shape) {
  switch (shape) {
    case Visual::Shape::Box:
      return "box";
    case Visual::Shape::Sphere:
      return "sphere";
    case Visual::Shape::Cylinder:
      return "cylinder";
    case Visual::Shape::Mesh:
      return "mesh";
  }
  return "?";
}

std::vector<Visual> urdf_visuals(const std::string& xml, const rbd::Model& model,
                                 const std::string& source) {
  urdf::ModelInterfaceSharedPtr doc;
  {
    static std::mutex mutex;  // console_bridge's handler is global
    const std::lock_guard<std::mutex> lock(mutex);
    QuietConsole quiet;
    console_bridge::useOutputHandler(&quiet);
    doc = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!doc) throw std::invalid_argument(source + ": URDF does not parse");
  std::vector<Visual> out;
  for (rbd::FrameIndex f = 0; f < model.nframes(); ++f) {
    const rbd::Frame& frame = model.frame(f);
    if (frame.type != rbd::FrameType::Body) continue;
    const urdf::LinkConstSharedPtr link = doc->getLink(frame.name);
    if (!link) continue;
    for (const urdf::VisualSharedPtr& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      Visual vis;
      vis.link = frame.name;
      vis.frame = f;
      vis.origin = to_se3(v->origin);
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*v->geometry);
          vis.shape = Visual::Shape::Box;
          vis.size = {b.dim.x, b.dim.y, b.dim.z};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(*v->geometry);
          vis.shape = Visual::Shape::Sphere;
          vis.size.setConstant(s.radius);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*v->geometry);
          vis.shape = Visual::Shape::Cylinder;
          vis.size = {c.radius, c.radius, c.length};
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*v->geometry);
          vis.shape = Visual::Shape::Mesh;
          vis.mesh = m.filename;
          vis.size = 0.05 * Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z).cwiseAbs();
          break;
        }
      }
      urdf::MaterialSharedPtr material = v->material;
      if (!material && !v->material_name.empty()) material = doc->getMaterial(v->material_name);
      if (material)
        vis.rgba = {material->color.r, material->color.g, material->color.b, material->color.a};
      out.push_back(std::move(vis));
    }
  }
  return out;
}

std::vector<rbd::SE3<double>> visual_poses(const rbd::Model& model, rbd::Data<double>& data,
                                           const std::vector<Visual>& visuals,
                                           const Eigen::VectorXd& q) {
  rbd::forward_kinematics(model, data, q);
  rbd::update_frame_placements(model, data);
  std::vector<rbd::SE3<double>> poses;
  poses.reserve(visuals.size());
  for (const Visual& v : visuals) poses.push_back(data.oMf.at(v.frame) * v.origin);
  return poses;
}

Eigen::VectorXd drawable_configuration(const rbd::Model& model, Eigen::VectorXd q) {
  if (model.njoints() < 2 || model.joint(1).type != rbd::JointType::FreeFlyer) return q;
  const int i = model.joint(1).idx_q + 3;
  if (q.size() < i + 4) return q;
  const double n = q.segment<4>(i).norm();
  if (n > 0 && std::isfinite(n))
    q.segment<4>(i) /= n;
  else
    q.segment<4>(i) << 0, 0, 0, 1;
  return q;
}

Robot make_robot(const std::string& xml, const std::string& source, NamedFrames contacts,
                 NamedFrames points) {
  Robot r;
  r.urdf_source = source;
  try {
    r.model = rbd::build_model_from_urdf_string(xml, {}, source);
  } catch (const rbd::Error& e) {
    throw std::invalid_argument(e.what());
  }
  r.visuals = urdf_visuals(xml, r.model, source);
  for (const auto* list : {&contacts, &points})
    for (const auto& [name, frame] : *list)
      if (!r.model.has_frame(frame))
        throw std::invalid_argument(
            fmt::format("{}: no frame '{}' (of point '{}') in the URDF", source, frame, name));
  r.contacts = std::move(contacts);
  r.points = std::move(points);
  return r;
}

Robot make_robot(const ocp::ModelVisual& visual) {
  Robot r = make_robot(visual.urdf, visual.urdf_source, to_pairs(visual.contacts),
                       to_pairs(visual.points));
  if (visual.rope) {
    auto named = [&](const std::string& name) {
      for (const auto* list : {&r.points, &r.contacts})
        for (const auto& p : *list)
          if (p.first == name) return true;
      return false;
    };
    for (const std::string* end : {&visual.rope->from, &visual.rope->to})
      if (!named(*end))
        throw std::invalid_argument(fmt::format(
            "{}: the rope's end '{}' is no named point or contact", visual.urdf_source, *end));
    r.rope = visual.rope;
  }
  for (const auto* names :
       {&visual.base_position, &visual.base_quaternion, &visual.joint_positions})
    r.configuration.insert(r.configuration.end(), names->begin(), names->end());
  if (static_cast<int>(r.configuration.size()) != r.model.nq())
    throw std::invalid_argument(fmt::format(
        "{}: the model describes {} configuration states (base position, quaternion, joints) "
        "but the URDF has nq = {}",
        visual.urdf_source, r.configuration.size(), r.model.nq()));
  return r;
}

std::optional<Robot> find_robot(const json& result, const std::string& /*result_path*/,
                                const std::string& urdf_override, std::string& why) {
  why.clear();
  const json& visual = member(result, "visual");
  const json& block = member(visual, "model");
  std::optional<ocp::ModelVisual> described;
  if (!block.is_null()) described = ocp::model_visual_from_json(block, "visual.model");

  if (!urdf_override.empty()) {
    const std::string xml = read_file(urdf_override, "the URDF file");
    // existing() parses the text before make_robot() would check it: the URDF limits first.
    if (xml.size() > rbd::max_urdf_bytes)
      throw std::invalid_argument(fmt::format("{}: larger than {} bytes (the limit for a URDF)",
                                              urdf_override, rbd::max_urdf_bytes));
    if (rbd::xml_nesting_depth(xml) > rbd::max_urdf_depth)
      throw std::invalid_argument(
          fmt::format("{}: elements nested deeper than {} levels (the limit for a URDF)",
                      urdf_override, rbd::max_urdf_depth));
    NamedFrames contacts, points;
    if (described) {
      contacts = existing(xml, urdf_override, to_pairs(described->contacts));
      points = existing(xml, urdf_override, to_pairs(described->points));
    }
    return make_robot(xml, urdf_override, std::move(contacts), std::move(points));
  }
  if (described) return make_robot(*described);

  const json& model = member(member(result, "config"), "model");
  const std::string name =
      member(model, "plugin").is_string() ? member(model, "plugin").get<std::string>() : "";
  if (!visual.is_object())
    why =
        "the result has no visual description of its model (written by an older belay: solve "
        "again, or give the URDF with --urdf)";
  else if (member(visual, "model_error").is_string())
    why = "the model's visual description failed: " + visual["model_error"].get<std::string>();
  else
    why = name.empty() ? std::string("the result's model has no URDF")
                       : fmt::format("model '{}' has no URDF", name);
  return std::nullopt;
}

namespace {

// The plot groups: one per vector of states, controls and quantities.
json plot_groups(const json& result, const std::optional<Robot>& robot, std::size_t n_nodes) {
  std::vector<std::string> q_names, v_names;
  if (robot) {
    q_names = robot->model.q_names();
    v_names = robot->model.v_names();
  }
  auto label = [&](const std::string& base, long i) -> std::string {
    if (i < 0) return base;
    const auto k = static_cast<std::size_t>(i);
    if (base == "q" && k < q_names.size()) return q_names[k];
    if ((base == "v" || base == "a" || base == "tau") && k < v_names.size()) return v_names[k];
    if (base.rfind("F_", 0) == 0 && k < 3) return std::string(1, "xyz"[k]) + " (world)";
    const bool point = base.ends_with("_position") || base.ends_with("_velocity") || base == "com";
    if (point && k < 3) return std::string(1, "xyz"[k]);
    return base + "[" + std::to_string(i) + "]";
  };
  json groups = json::array();
  auto add_vectors = [&](const json& section, const char* kind, bool per_interval) {
    std::vector<std::string> order;
    std::map<std::string, json> by_base;
    for (const std::string& name : sorted_keys(section)) {
      const auto [base, index] = split_name(name);
      if (!by_base.count(base)) {
        order.push_back(base);
        by_base[base] = {{"name", base},
                         {"kind", kind},
                         {"per_interval", per_interval},
                         {"components", json::array()}};
      }
      json values = json::array();
      for (double x : numbers(section[name])) values.push_back(finite_or_null(x));
      by_base[base]["components"].push_back(
          {{"name", name}, {"label", label(base, index)}, {"values", std::move(values)}});
    }
    for (const std::string& b : order) groups.push_back(std::move(by_base[b]));
  };
  add_vectors(member(result, "states"), "state", false);
  add_vectors(member(result, "controls"), "control", true);
  const json quantities = member(result, "quantities");
  for (const std::string& name : sorted_keys(quantities)) {
    const json& per_node = quantities[name];
    if (!per_node.is_array()) continue;
    std::size_t dim = 0;
    for (const json& v : per_node)
      if (v.is_array()) dim = std::max(dim, v.size());
    if (dim == 0) continue;
    json g = {{"name", name},
              {"kind", "quantity"},
              {"per_interval", per_node.size() + 1 == n_nodes},
              {"components", json::array()}};
    for (std::size_t i = 0; i < dim; ++i) {
      json values = json::array();
      for (const json& v : per_node)
        values.push_back(v.is_array() && i < v.size() ? finite_or_null(number(v[i])) : nullptr);
      g["components"].push_back({{"name", fmt::format("{}[{}]", name, i)},
                                 {"label", label(name, static_cast<long>(i))},
                                 {"values", std::move(values)}});
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

// The node times: the result's, else the sums of the dt's, else the node indices.
std::vector<double> node_times(const json& result, std::size_t n_nodes, bool& in_seconds) {
  std::vector<double> t = numbers(member(result, "time"));
  auto finite = [](const std::vector<double>& x) {
    return !x.empty() && std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  };
  in_seconds = true;
  if (finite(t)) return t;
  const json controls = member(result, "controls");
  const std::vector<double> dt = numbers(member(controls, "dt"));
  if (finite(dt)) {
    t = {0.0};
    for (double d : dt) t.push_back(t.back() + d);
    return t;
  }
  in_seconds = false;
  t.clear();
  for (std::size_t k = 0; k < n_nodes; ++k) t.push_back(static_cast<double>(k));
  return t;
}

// A component "NAME[i]" of the result's quantity NAME, one value per node (NaN where it has
// none); nullopt if there is no such quantity. A model whose states do not hold its configuration
// (the floating base's orientation: mrp) describes it by its quantities.
std::optional<std::vector<double>> quantity_series(const json& result, const std::string& name) {
  const auto open = name.find('[');
  if (open == std::string::npos || name.back() != ']') return std::nullopt;
  const json quantities = member(result, "quantities");
  const std::string base = name.substr(0, open);
  if (!quantities.is_object() || !quantities.contains(base) || !quantities[base].is_array())
    return std::nullopt;
  std::size_t index = 0;
  try {
    index = std::stoul(name.substr(open + 1, name.size() - open - 2));
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::vector<double> out;
  for (const json& row : quantities[base])
    out.push_back(row.is_array() && index < row.size() && row[index].is_number()
                      ? row[index].get<double>()
                      : std::numeric_limits<double>::quiet_NaN());
  return out;
}

json scene_of(const json& result, const Robot& robot, std::size_t n_nodes, json& notes) {
  const rbd::Model& m = robot.model;
  const json states = member(result, "states");
  std::vector<std::vector<double>> q_series;
  for (int i = 0; i < m.nq(); ++i) {
    const bool described = !robot.configuration.empty();
    const std::string name =
        described ? robot.configuration[static_cast<std::size_t>(i)] : fmt::format("q[{}]", i);
    if (described && !(states.is_object() && states.contains(name))) {
      if (auto series = quantity_series(result, name)) {
        q_series.push_back(std::move(*series));
        if (q_series.back().size() < n_nodes)
          throw std::invalid_argument(fmt::format("quantity {} has {} values for {} nodes", name,
                                                  q_series.back().size(), n_nodes));
        continue;
      }
    }
    if (!states.is_object() || !states.contains(name))
      throw std::invalid_argument(
          described ? fmt::format("the states have no {} (configuration coordinate {} of {})", name,
                                  i, robot.urdf_source)
                    : fmt::format("the states have no {}: the URDF {} needs q[0..{}] (nq = {})",
                                  name, robot.urdf_source, m.nq() - 1, m.nq()));
    q_series.push_back(numbers(states[name]));
    if (q_series.back().size() < n_nodes)
      throw std::invalid_argument(fmt::format("state {} has {} values for {} nodes", name,
                                              q_series.back().size(), n_nodes));
  }
  if (robot.configuration.empty() && states.contains(fmt::format("q[{}]", m.nq())))
    throw std::invalid_argument(
        fmt::format("the states have q[{}] and more: the URDF {} has nq = {}", m.nq(),
                    robot.urdf_source, m.nq()));
  rbd::Data<double> data(m);
  auto frame_of = [&](const std::string& name) { return m.frame_id(name); };
  std::vector<rbd::FrameIndex> contact_frames;
  for (const auto& c : robot.contacts) contact_frames.push_back(frame_of(c.second));
  // A named point, else a contact, of that name.
  auto named_frame = [&](const std::string& name) -> std::optional<rbd::FrameIndex> {
    for (const auto* list : {&robot.points, &robot.contacts})
      for (const auto& p : *list)
        if (p.first == name) return frame_of(p.second);
    return std::nullopt;
  };
  std::optional<rbd::FrameIndex> rope_start, rope_end;
  if (robot.rope) {
    rope_start = named_frame(robot.rope->from);
    rope_end = named_frame(robot.rope->to);
  }
  const bool rope = rope_end && rope_start;
  // The contact at the rope's end pulls with the rope's force.
  auto is_rope_contact = [&](std::size_t c) { return rope && contact_frames[c] == *rope_end; };

  json poses = json::array(), base = json::array(), rope_from = json::array(),
       rope_to = json::array();
  std::vector<json> contact_positions(robot.contacts.size(), json::array());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  auto extend = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  Eigen::VectorXd last = rbd::neutral(m);
  std::vector<long> held;
  for (std::size_t k = 0; k < n_nodes; ++k) {
    Eigen::VectorXd q(m.nq());
    for (int i = 0; i < m.nq(); ++i) q[i] = q_series[static_cast<std::size_t>(i)][k];
    if (q.allFinite())
      last = drawable_configuration(m, q);
    else
      held.push_back(static_cast<long>(k));
    const std::vector<rbd::SE3<double>> X = visual_poses(m, data, robot.visuals, last);
    json node = json::array();
    for (const auto& x : X) {
      append_pose(node, x);
      extend(x.p);
    }
    poses.push_back(std::move(node));
    base.push_back(point_json(m.njoints() > 1 ? data.oMi[1].p : Eigen::Vector3d::Zero()));
    for (std::size_t c = 0; c < contact_frames.size(); ++c) {
      const Eigen::Vector3d p = data.oMf[contact_frames[c]].p;
      contact_positions[c].push_back(point_json(p));
      extend(p);
    }
    if (rope) {
      rope_from.push_back(point_json(data.oMf[*rope_start].p));
      rope_to.push_back(point_json(data.oMf[*rope_end].p));
      extend(data.oMf[*rope_end].p);
    }
  }
  if (!held.empty())
    notes.push_back(
        fmt::format("{} node(s) have a non-finite configuration; the robot holds its "
                    "previous pose there (first: node {})",
                    held.size(), held.front()));
  const json controls = member(result, "controls");
  // Arrow scales: the rope's force (hundreds to thousands of newtons) would dwarf the feet's, so
  // the rope contact has its own scale; each scale makes its largest force 0.5 m long.
  json contacts = json::array();
  double max_foot = 0, max_rope = 0;
  std::vector<double> max_of(robot.contacts.size(), 0.0);
  for (std::size_t c = 0; c < robot.contacts.size(); ++c) {
    const std::string control = "F_" + robot.contacts[c].first;
    json forces = json::array();
    std::vector<std::vector<double>> comp;
    for (int i = 0; i < 3; ++i) {
      const std::string name = fmt::format("{}[{}]", control, i);
      if (controls.is_object() && controls.contains(name)) comp.push_back(numbers(controls[name]));
    }
    if (comp.size() == 3) {
      const std::size_t n = std::min({comp[0].size(), comp[1].size(), comp[2].size()});
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d f(comp[0][k], comp[1][k], comp[2][k]);
        if (f.allFinite()) max_of[c] = std::max(max_of[c], f.norm());
        forces.push_back(f.allFinite() ? point_json(f) : json(nullptr));
      }
    }
    contacts.push_back({{"name", robot.contacts[c].first},
                        {"frame", robot.contacts[c].second},
                        {"control", comp.size() == 3 ? json(control) : json(nullptr)},
                        {"positions", std::move(contact_positions[c])},
                        {"forces", std::move(forces)}});
    double& group = is_rope_contact(c) ? max_rope : max_foot;
    group = std::max(group, max_of[c]);
  }
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const double m = is_rope_contact(c) ? max_rope : max_foot;
    contacts[c]["max_force"] = max_of[c];
    contacts[c]["scale"] = m > 0 ? 0.5 / m : 0.0;  // metres per newton
  }
  json visuals = json::array();
  for (const Visual& v : robot.visuals) {
    json vis = {{"link", v.link},
                {"shape", to_string(v.shape)},
                {"size", {v.size[0], v.size[1], v.size[2]}},
                {"rgba", {v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]}}};
    if (v.shape == Visual::Shape::Mesh) vis["mesh"] = v.mesh;
    visuals.push_back(std::move(vis));
  }
  if (std::any_of(robot.visuals.begin(), robot.visuals.end(),
                  [](const Visual& v) { return v.shape == Visual::Shape::Mesh; }))
    notes.push_back("mesh visuals are not loaded: each is drawn as a small box at its origin");
  if (robot.visuals.empty()) notes.push_back("the URDF has no visuals: only points are drawn");
  if (!lo.allFinite()) {
    lo.setConstant(-1);
    hi.setConstant(1);
  }
  json scene = {{"urdf", robot.urdf_source},
                {"visuals", std::move(visuals)},
                {"poses", std::move(poses)},
                {"base", std::move(base)},
                {"contacts", std::move(contacts)},
                {"rope", rope ? json{{"from", std::move(rope_from)}, {"to", std::move(rope_to)}}
                              : json(nullptr)},
                {"wall", wall_of(result)},
                {"bounds", {{"min", point_json(lo)}, {"max", point_json(hi)}}}};
  return scene;
}

}  // namespace

json view_data(const json& result, const std::string& result_path,
               const std::optional<Robot>& robot, const std::string& no_scene_reason) {
  const json states = member(result, "states");
  std::size_t n_nodes = 0;
  if (states.is_object())
    for (const auto& [name, values] : states.items())
      if (values.is_array()) n_nodes = std::max(n_nodes, values.size());
  if (n_nodes == 0) throw std::invalid_argument(result_path + ": the result has no states to show");
  bool in_seconds = true;
  const std::vector<double> t = node_times(result, n_nodes, in_seconds);
  if (t.size() != n_nodes)
    throw std::invalid_argument(
        fmt::format("{}: {} node times for {} nodes", result_path, t.size(), n_nodes));
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] >= t[k - 1]))
      throw std::invalid_argument(fmt::format(
          "{}: the node times decrease at node {} ({} after {})", result_path, k, t[k], t[k - 1]));
  json notes = json::array();
  json data = {{"format", "belay-view/1"},
               {"title", stem_of(result).empty() ? fs::path(result_path).filename().string()
                                                 : stem_of(result)},
               {"source", result_path},
               {"config_file", result.value("config_file", json(""))},
               {"status", result.value("status", json("unknown status"))},
               {"success", result.value("success", json(nullptr))},
               {"model", nullptr},
               {"time", t},
               {"time_label", in_seconds ? "time [s]" : "node"},
               {"schedule", schedule_of(result)}};
  const json config = member(result, "config");
  if (config.is_object() && config.contains("model") && config["model"].is_object())
    data["model"] = config["model"].value("plugin", json(nullptr));
  json stats = json::object();
  if (result.contains("stats") && result["stats"].is_object())
    for (const char* key : {"iterations", "objective", "constraint_violation", "wall_time"})
      if (result["stats"].contains(key) && result["stats"][key].is_number())
        stats[key] = result["stats"][key];
  data["stats"] = stats;
  data["groups"] = plot_groups(result, robot, n_nodes);
  data["scene"] = robot ? scene_of(result, *robot, n_nodes, notes) : json(nullptr);
  data["no_scene_reason"] = robot ? "" : no_scene_reason;
  data["notes"] = notes;
  return data;
}

std::string assemble_page(const std::string& html_template, const std::string& script,
                          const json& data) {
  std::string json_text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string safe_json;
  safe_json.reserve(json_text.size());
  for (char c : json_text) {
    if (c == '<')
      safe_json += "\\u003c";  // only inside strings: no "</script>" or "<!--" in the block
    else
      safe_json += c;
  }
  // "</script" can only be inside a string, template or regular expression literal of the
  // bundle, where "<\/script" means the same.
  std::string safe_script;
  safe_script.reserve(script.size());
  for (std::size_t i = 0; i < script.size(); ++i) {
    if (script[i] == '<' && i + 7 < script.size() && script[i + 1] == '/') {
      std::string word = script.substr(i + 2, 6);
      std::transform(word.begin(), word.end(), word.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (word == "script") {
        safe_script += "<\\/";
        ++i;
        continue;
      }
    }
    safe_script += script[i];
  }
  std::string title;
  for (char c : data.value("title", std::string("belay view"))) {
    switch (c) {
      case '<':
        title += "&lt;";
        break;
      case '>':
        title += "&gt;";
        break;
      case '&':
        title += "&amp;";
        break;
      case '"':
        title += "&quot;";
        break;
      default:
        title += c;
    }
  }
  struct Marker {
    std::string text;
    const std::string* value;
    std::size_t at = std::string::npos;
  };
  std::vector<Marker> markers = {{"{{BELAY_VIEW_TITLE}}", &title},
                                 {"{{BELAY_VIEW_DATA}}", &safe_json},
                                 {"{{BELAY_VIEW_SCRIPT}}", &safe_script}};
  for (Marker& m : markers) {
    m.at = html_template.find(m.text);
    if (m.at == std::string::npos)
      throw std::invalid_argument("the viewer's page template has no " + m.text + " marker");
  }
  std::sort(markers.begin(), markers.end(),
            [](const Marker& a, const Marker& b) { return a.at < b.at; });
  std::string page;
  page.reserve(html_template.size() + safe_json.size() + safe_script.size());
  std::size_t from = 0;
  for (const Marker& m : markers) {
    page.append(html_template, from, m.at - from);
    page += *m.value;
    from = m.at + m.text.size();
  }
  page.append(html_template, from, std::string::npos);
  return page;
}

}  // namespace belay::view
