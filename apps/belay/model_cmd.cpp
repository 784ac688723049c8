// belay model: the rigid-body quantities of a URDF model at one state, as a report or as JSON.
//
// The JSON output is meant to be compared against Pinocchio by an independent checker, so it
// has a fixed set of keys and prints doubles so that they read back exactly.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "belay/rbd.hpp"
#include "commands.hpp"

namespace belay::app {

namespace fs = std::filesystem;

namespace {

struct ModelArgs {
  std::string name, urdf, q, v, a, frames;
  bool json = false, fixed_base = false;
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string s;
  for (const std::string& x : items) s += (s.empty() ? "" : sep) + x;
  return s;
}

// "0, 1.5,-2" -> vector; names the option and the entry (from 0) that is not a finite number.
Eigen::VectorXd parse_vector(const std::string& option, const std::string& text) {
  const std::vector<std::string> parts = split(text, ',');
  Eigen::VectorXd x(static_cast<Eigen::Index>(parts.size()));
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string s = trim(parts[k]);
    // from_chars is locale-independent but does not take a leading '+'.
    const char* first = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const char* last = s.data() + s.size();
    double value = 0;
    const auto [end, ec] = std::from_chars(first, last, value);
    const std::string where = fmt::format("{}: entry {} ('{}')", option, k, s);
    if (s.empty() || ec == std::errc::invalid_argument || end != last)
      throw std::invalid_argument(where + " is not a number");
    if (ec == std::errc::result_out_of_range || !std::isfinite(value))
      throw std::invalid_argument(where + " is not a finite number");
    x[static_cast<Eigen::Index>(k)] = value;
  }
  return x;
}

void check_size(const std::string& option, const Eigen::VectorXd& x, int expected, const char* what,
                const std::vector<std::string>& names) {
  if (x.size() != expected)
    throw std::invalid_argument(fmt::format("{} has {} values, the model expects {} = {} ({})",
                                            option, x.size(), what, expected, join(names)));
}

// Where bundled URDFs are looked for, in order: $BELAY_URDF_PATH, the source tree's
// models/*/urdf (this build's own models, usable without installing), and the install
// prefix's share/belay/urdf next to the executable.
std::vector<fs::path> urdf_search_path() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("BELAY_URDF_PATH"))
    for (const std::string& d : split(env, ':'))
      if (!d.empty()) dirs.emplace_back(d);
  std::error_code ec;
  const fs::path models(BELAY_SOURCE_MODELS_DIR);
  if (fs::is_directory(models, ec)) {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(models, ec))
      if (fs::is_directory(entry.path() / "urdf", ec)) found.push_back(entry.path() / "urdf");
    std::sort(found.begin(), found.end());  // directory order is unspecified
    dirs.insert(dirs.end(), found.begin(), found.end());
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    dirs.push_back((exe.parent_path() / ".." / "share" / "belay" / "urdf").lexically_normal());
  return dirs;
}

std::vector<std::string> bundled_names(const std::vector<fs::path>& dirs) {
  std::set<std::string> names;
  std::error_code ec;
  for (const fs::path& d : dirs) {
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& entry : fs::directory_iterator(d, ec))
      if (entry.path().extension() == ".urdf") names.insert(entry.path().stem().string());
  }
  return {names.begin(), names.end()};
}

std::string find_urdf(const std::string& name) {
  const std::vector<fs::path> dirs = urdf_search_path();
  std::error_code ec;
  for (const fs::path& d : dirs) {
    const fs::path p = d / (name + ".urdf");
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  std::vector<std::string> searched;
  for (const fs::path& d : dirs) searched.push_back(d.string());
  const std::vector<std::string> names = bundled_names(dirs);
  throw std::invalid_argument(
      fmt::format("unknown model '{}': no {}.urdf in the search path ({}); models found: {}", name,
                  name, join(searched, ":"), names.empty() ? "none" : join(names)));
}

nlohmann::ordered_json to_json(const Eigen::MatrixXd& A) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < A.cols(); ++c) row.push_back(A(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::ordered_json to_json(const Eigen::VectorXd& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

std::string text(const Eigen::VectorXd& x) {
  std::string s;
  for (Eigen::Index k = 0; k < x.size(); ++k) s += fmt::format(" {:>11.5g}", x[k]);
  return s;
}

std::string text(const Eigen::MatrixXd& A, const char* indent) {
  std::string s;
  for (Eigen::Index r = 0; r < A.rows(); ++r)
    s += indent + text(Eigen::VectorXd(A.row(r).transpose())) + "\n";
  return s;
}

struct FrameResult {
  std::string name;
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
  Eigen::MatrixXd jacobian_lwa, jacobian_local;
};

int run_model(const ModelArgs& a) {
  if (a.name.empty() == a.urdf.empty())
    throw std::invalid_argument(a.urdf.empty()
                                    ? "give a model NAME or --urdf FILE; models found: " +
                                          join(bundled_names(urdf_search_path()))
                                    : "give either a model NAME or --urdf FILE, not both");
  const std::string path = a.urdf.empty() ? find_urdf(a.name) : a.urdf;

  rbd::UrdfOptions options;
  if (a.fixed_base) options.root = rbd::RootJoint::Fixed;
  const rbd::Model m = rbd::build_model_from_urdf_file(path, options);
  rbd::Data<double> d(m);

  const Eigen::VectorXd q = a.q.empty() ? rbd::neutral(m) : parse_vector("--q", a.q);
  const Eigen::VectorXd v = a.v.empty() ? Eigen::VectorXd::Zero(m.nv()) : parse_vector("--v", a.v);
  const Eigen::VectorXd acc =
      a.a.empty() ? Eigen::VectorXd::Zero(m.nv()) : parse_vector("--a", a.a);
  check_size("--q", q, m.nq(), "nq", m.q_names());
  check_size("--v", v, m.nv(), "nv", m.v_names());
  check_size("--a", acc, m.nv(), "nv", m.v_names());

  std::vector<std::string> frame_names;
  std::vector<rbd::FrameIndex> frame_ids;
  if (!a.frames.empty()) {
    for (const std::string& f : split(a.frames, ',')) {
      const std::string name = trim(f);
      if (name.empty())
        throw std::invalid_argument("--frames: empty frame name in '" + a.frames + "'");
      try {
        frame_ids.push_back(m.frame_id(name));
      } catch (const rbd::InputError& e) {
        throw std::invalid_argument(std::string("--frames: ") + e.what());
      }
      frame_names.push_back(name);
    }
  }

  // Copied out of Data: the next algorithm reuses its scratch buffers.
  const Eigen::MatrixXd M = rbd::crba(m, d, q);
  const Eigen::VectorXd h = rbd::nonlinear_effects(m, d, q, v);
  const Eigen::VectorXd g = rbd::generalized_gravity(m, d, q);
  const Eigen::VectorXd tau = rbd::rnea(m, d, q, v, acc);
  const Eigen::Vector3d com = rbd::center_of_mass(m, d, q);
  rbd::compute_joint_jacobians(m, d, q);
  std::vector<FrameResult> frames;
  for (std::size_t k = 0; k < frame_ids.size(); ++k) {
    const rbd::SE3<double>& oMf = rbd::frame_placement(m, d, frame_ids[k]);
    frames.push_back(
        {frame_names[k], oMf.p, oMf.R,
         rbd::get_frame_jacobian(m, d, frame_ids[k], rbd::ReferenceFrame::LocalWorldAligned),
         rbd::get_frame_jacobian(m, d, frame_ids[k], rbd::ReferenceFrame::Local)});
  }

  // The URDF joints with degrees of freedom, without the free-flyer the loader adds.
  std::vector<std::string> joints;
  for (std::size_t i = a.fixed_base ? 1 : 2; i < m.njoints(); ++i)
    joints.push_back(m.joint(i).name);

  if (a.json) {
    // Keys in the documented order; one line, doubles printed so that they read back exactly.
    nlohmann::ordered_json j;
    j["joints"] = joints;
    j["nq"] = m.nq();
    j["nv"] = m.nv();
    j["mass"] = m.total_mass();
    j["q"] = to_json(q);
    j["v"] = to_json(v);
    j["a"] = to_json(acc);
    j["M"] = to_json(M);
    j["h"] = to_json(h);
    j["g"] = to_json(g);
    j["tau"] = to_json(tau);
    j["com"] = to_json(Eigen::VectorXd(com));
    j["frames"] = nlohmann::ordered_json::object();
    for (const FrameResult& f : frames)
      j["frames"][f.name] = {{"position", to_json(Eigen::VectorXd(f.position))},
                             {"rotation", to_json(Eigen::MatrixXd(f.rotation))},
                             {"jacobian_local_world_aligned", to_json(f.jacobian_lwa)},
                             {"jacobian_local", to_json(f.jacobian_local)}};
    std::cout << j.dump() << "\n";
    return 0;
  }

  std::cout << fmt::format("model '{}' from {}\n", m.name(), path);
  std::cout << fmt::format("  root: {}; nq {}, nv {}, total mass {:.6g} kg\n",
                           a.fixed_base ? "fixed to the world" : "free-flyer 'root_joint'", m.nq(),
                           m.nv(), m.total_mass());
  std::cout << "  joints (q order):\n";
  for (std::size_t i = 1; i < m.njoints(); ++i) {
    const rbd::Joint& jt = m.joint(i);
    std::cout << fmt::format("    {:<24} {:<18} q[{}:{}] v[{}:{}]\n", jt.name,
                             rbd::to_string(jt.type), jt.idx_q, jt.idx_q + jt.nq, jt.idx_v,
                             jt.idx_v + jt.nv);
  }
  std::cout << "state:\n  q" << text(q) << "\n  v" << text(v) << "\n  a" << text(acc) << "\n";
  std::cout << "joint-space inertia M (crba):\n" << text(M, "   ");
  std::cout << "nonlinear effects h(q, v):\n   " << text(h) << "\n";
  std::cout << "generalized gravity g(q):\n   " << text(g) << "\n";
  std::cout << "inverse dynamics tau = rnea(q, v, a):\n   " << text(tau) << "\n";
  std::cout << "centre of mass:\n   " << text(Eigen::VectorXd(com)) << "\n";
  for (const FrameResult& f : frames) {
    std::cout << fmt::format("frame '{}':\n  position\n   ", f.name)
              << text(Eigen::VectorXd(f.position)) << "\n  rotation\n"
              << text(Eigen::MatrixXd(f.rotation), "   ")
              << "  Jacobian LOCAL_WORLD_ALIGNED (rows: linear xyz, angular xyz)\n"
              << text(f.jacobian_lwa, "   ") << "  Jacobian LOCAL\n"
              << text(f.jacobian_local, "   ");
  }
  return 0;
}

}  // namespace

Command add_model(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "model",
      "Print a URDF model's joints, M, h, g, tau, centre of mass and frame Jacobians at a state");
  auto a = std::make_shared<ModelArgs>();
  cmd->add_option("name", a->name,
                  "Bundled model: <NAME>.urdf from $BELAY_URDF_PATH, the source tree's "
                  "models/*/urdf or <prefix>/share/belay/urdf");
  cmd->add_option("--urdf", a->urdf, "Any URDF file (instead of NAME)");
  cmd->add_option(
      "--q", a->q,
      "Configuration, nq comma-separated numbers (default: neutral: zero base "
      "position, quaternion x y z w = 0 0 0 1, joints 0, continuous joints cos 1 sin 0)");
  cmd->add_option("--v", a->v, "Velocity, nv comma-separated numbers (default: zero)");
  cmd->add_option("--a", a->a, "Acceleration, nv comma-separated numbers (default: zero)");
  cmd->add_option("--frames", a->frames, "Frames to report, comma-separated names");
  cmd->add_flag("--fixed-base", a->fixed_base,
                "Weld the root link to the world instead of adding a free-flyer root_joint");
  cmd->add_flag("--json", a->json, "Print one JSON object (doubles read back exactly)");
  return [a] {
    try {
      return run_model(*a);
    } catch (const rbd::Error& e) {
      throw std::invalid_argument(e.what());  // model and input errors are bad input: exit 2
    }
  };
}

}  // namespace belay::app
