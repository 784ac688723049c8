// belay::ocp visual descriptions — what a model and its terms publish so that a viewer can draw a
// solution from result.json alone, without the model's library or any knowledge of plugin names.
//
// A model with a body returns a ModelVisual from Model::visual(); a term that confines points to a
// plane returns a Surface from Term::surface(). core/run writes both into result.json:
//
//   "visual": {"model": {"urdf": "<robot ...>", "urdf_source": "rope_biped.urdf (bundled)",
//                        "contacts": [{"name": "left", "frame": "left_foot"}, ...],
//                        "points": [...], "rope": {"from": "master_point", "to": "anchor"},
//                        "base_position": ["q[0]", ...], "base_quaternion": [...],
//                        "joint_positions": [...]},
//              "surfaces": [{"normal": [1, 0, 0], "offset": -0.15, "gap": null}, ...]}
//
// and belay view reads it back with visual_from_json (an older result has no "visual": then the
// viewer draws plots only, or the URDF given with --urdf).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace belay::ocp {

// A named frame of a model's URDF: a contact or a point of interest.
struct NamedFrame {
  std::string name;   // "left"
  std::string frame;  // URDF frame (link or joint) name, "left_foot"
  friend bool operator==(const NamedFrame&, const NamedFrame&) = default;
};

// A model drawn from a URDF. The configuration of the URDF's rigid-body model (a free-flyer root:
// base position, quaternion x y z w, then one position per joint in the URDF model's order) is
// read from the named states at every node.
struct ModelVisual {
  std::string urdf;         // the URDF document itself
  std::string urdf_source;  // where it came from, for messages: a path or "name.urdf (bundled)"
  std::vector<NamedFrame> contacts;  // each with a force control F_<name>[0..2] (world axes)
  std::vector<NamedFrame> points;    // other named points
  // A rope drawn from one named point (or contact) to another, when the model has one.
  struct Rope {
    std::string from, to;
    friend bool operator==(const Rope&, const Rope&) = default;
  };
  std::optional<Rope> rope;
  std::vector<std::string> base_position;    // 3 state names
  std::vector<std::string> base_quaternion;  // 4 state names, x y z w (or "Q[i]": quantity Q)
  std::vector<std::string> joint_positions;  // one state name per joint coordinate
  friend bool operator==(const ModelVisual&, const ModelVisual&) = default;
};

// A plane n.p + offset = 0 (unit n) that a term keeps points on, with an optional gap
// [lower, upper] along z where there is no footing.
struct Surface {
  std::array<double, 3> normal{1, 0, 0};
  double offset = 0;
  std::optional<std::array<double, 2>> gap;
  friend bool operator==(const Surface&, const Surface&) = default;
};

// The "visual" block of result.json and back. from_json throws std::invalid_argument naming the
// member (e.g. "visual.model.contacts[1].frame") that is missing or of the wrong type.
[[nodiscard]] nlohmann::json to_json(const ModelVisual& visual);
[[nodiscard]] nlohmann::json to_json(const Surface& surface);
[[nodiscard]] ModelVisual model_visual_from_json(const nlohmann::json& j,
                                                 const std::string& where = "visual.model");
[[nodiscard]] Surface surface_from_json(const nlohmann::json& j,
                                        const std::string& where = "visual.surfaces[0]");

}  // namespace belay::ocp
