// belay view: the data of the viewer page, computed from a result.json (library belay_view_scene,
// linked by the belay command and by tests/view).
//
// The page's JavaScript only sets transforms: for a model that publishes a URDF in the result
// (result.json's "visual" block, written from ocp::Model::visual(), see ocp/visual.hpp) the world
// pose of every URDF visual at every node is computed here with models/rbd's forward kinematics,
// and written into the page with the visual shapes, the contact points, the model's rope and the
// wall the terms publish (ocp::Term::surface()). Nothing here knows a model or a plugin by name.
// Every model gets the trajectory plots (states, controls, quantities).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "belay/ocp/visual.hpp"
#include "belay/rbd/data.hpp"
#include "belay/rbd/model.hpp"

namespace belay::view {

// A belay result.json, parsed; throws std::invalid_argument naming the file when it cannot be
// read, is not JSON or is not a belay result ("format": "belay-result/...").
nlohmann::json load_result(const std::string& path);

// One <visual> of a URDF link. Box: size = the three dimensions; sphere: size = (r, r, r);
// cylinder: size = (r, r, length) along the visual's z axis; mesh: not loaded, drawn as a small
// box (size = 0.05 x scale), `mesh` names the file.
struct Visual {
  enum class Shape { Box, Sphere, Cylinder, Mesh };
  std::string link;
  Shape shape = Shape::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh;
  std::array<double, 4> rgba{0.7, 0.7, 0.7, 1.0};  // the material's colour, else grey
  rbd::FrameIndex frame = 0;                       // the link's BODY frame in the model
  rbd::SE3<double> origin;                         // the visual in the link frame
};
const char* to_string(Visual::Shape shape);

// The visuals of a URDF document whose model (built from the same document) is `model`, in
// document order of the links. Throws std::invalid_argument naming `source` if urdfdom does not
// parse the document.
std::vector<Visual> urdf_visuals(const std::string& xml, const rbd::Model& model,
                                 const std::string& source);

// The world pose of each visual at configuration q (size nq): forward kinematics, frame
// placements, then the visual's origin. The free-flyer's quaternion is used as given (callers
// normalize it, see drawable_configuration).
std::vector<rbd::SE3<double>> visual_poses(const rbd::Model& model, rbd::Data<double>& data,
                                           const std::vector<Visual>& visuals,
                                           const Eigen::VectorXd& q);

// q with the free-flyer's quaternion (q[3..6] when joint 1 is a free-flyer) divided by its norm,
// so that the drawn bodies are rigid; a zero quaternion becomes the identity.
Eigen::VectorXd drawable_configuration(const rbd::Model& model, Eigen::VectorXd q);

// A robot to draw: its model, visuals, named points (contacts with a force control, other
// points), the rope between two of them, and which states hold its configuration.
struct Robot {
  std::string urdf_source;  // the file, or what the model calls a bundled URDF
  rbd::Model model;
  std::vector<Visual> visuals;
  std::vector<std::pair<std::string, std::string>> contacts;  // {name, frame}: control F_<name>
  std::vector<std::pair<std::string, std::string>> points;    // {name, frame}
  std::optional<ocp::ModelVisual::Rope> rope;                 // names of points or contacts
  // The state names of q in the URDF model's order (nq of them); empty: q[0..nq-1].
  std::vector<std::string> configuration;
};

// The robot of a URDF document; contacts and points are checked against its frames.
Robot make_robot(const std::string& xml, const std::string& source,
                 std::vector<std::pair<std::string, std::string>> contacts,
                 std::vector<std::pair<std::string, std::string>> points);
// The robot a model describes: make_robot of its URDF, with its rope (whose ends must be named
// points or contacts) and its configuration (base position, quaternion, joints: nq names).
// Throws std::invalid_argument naming what does not fit.
Robot make_robot(const ocp::ModelVisual& visual);

// The robot of a result: the one its model describes ("visual": {"model": ...}), or the URDF
// `urdf_override` when not empty (then with those of the described contacts and points whose
// frames it has, and q = the states q[0..nq-1]). Without one, nullopt and `why` says why: the
// model describes none, or the result predates visual descriptions (solve again with this belay,
// or give --urdf). Throws std::invalid_argument for a bad urdf_override, a malformed "visual"
// block or a URDF that does not load.
std::optional<Robot> find_robot(const nlohmann::json& result, const std::string& result_path,
                                const std::string& urdf_override, std::string& why);

// The page's data (format "belay-view/1"): title, status, time, schedule, the plot groups and,
// with a robot, the scene. Nodes whose configuration is not finite hold the previous drawable
// pose (noted in "notes"). Throws std::invalid_argument if the result has no time or no states
// or if the robot's q does not fit its states.
nlohmann::json view_data(const nlohmann::json& result, const std::string& result_path,
                         const std::optional<Robot>& robot, const std::string& no_scene_reason);

// The self-contained page: the template with its three markers replaced by the title, the data
// (as JSON inside a <script type="application/json">, '<' escaped) and the script (any
// "</script" in it escaped). Throws std::invalid_argument if a marker is missing.
std::string assemble_page(const std::string& html_template, const std::string& script,
                          const nlohmann::json& data);

}  // namespace belay::view
