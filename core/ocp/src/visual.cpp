#include "belay/ocp/visual.hpp"

#include <stdexcept>

namespace belay::ocp {

using nlohmann::json;

namespace {

json frames_json(const std::vector<NamedFrame>& frames) {
  json a = json::array();
  for (const auto& f : frames) a.push_back({{"name", f.name}, {"frame", f.frame}});
  return a;
}

[[noreturn]] void bad(const std::string& where, const std::string& expected) {
  throw std::invalid_argument("result.json: " + where + " must be " + expected);
}

const json& member(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object()) bad(where, "an object");
  const auto it = j.find(key);
  if (it == j.end()) bad(where + "." + key, "given");
  return *it;
}

std::string text(const json& j, const std::string& where) {
  if (!j.is_string()) bad(where, "a string");
  return j.get<std::string>();
}

std::vector<std::string> texts(const json& j, const std::string& where) {
  if (!j.is_array()) bad(where, "a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(text(j[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<NamedFrame> frames(const json& j, const std::string& where) {
  if (!j.is_array()) bad(where, "a list of {name, frame}");
  std::vector<NamedFrame> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    out.push_back({text(member(j[i], "name", at), at + ".name"),
                   text(member(j[i], "frame", at), at + ".frame")});
  }
  return out;
}

double number(const json& j, const std::string& where) {
  if (!j.is_number()) bad(where, "a number");
  return j.get<double>();
}

}  // namespace

json to_json(const ModelVisual& v) {
  return {{"urdf", v.urdf},
          {"urdf_source", v.urdf_source},
          {"contacts", frames_json(v.contacts)},
          {"points", frames_json(v.points)},
          {"rope", v.rope ? json{{"from", v.rope->from}, {"to", v.rope->to}} : json(nullptr)},
          {"base_position", v.base_position},
          {"base_quaternion", v.base_quaternion},
          {"joint_positions", v.joint_positions}};
}

json to_json(const Surface& s) {
  return {{"normal", s.normal},
          {"offset", s.offset},
          {"gap", s.gap ? json{(*s.gap)[0], (*s.gap)[1]} : json(nullptr)}};
}

ModelVisual model_visual_from_json(const json& j, const std::string& where) {
  ModelVisual v;
  v.urdf = text(member(j, "urdf", where), where + ".urdf");
  v.urdf_source = text(member(j, "urdf_source", where), where + ".urdf_source");
  v.contacts = frames(member(j, "contacts", where), where + ".contacts");
  v.points = frames(member(j, "points", where), where + ".points");
  const json& rope = member(j, "rope", where);
  if (!rope.is_null())
    v.rope = ModelVisual::Rope{text(member(rope, "from", where + ".rope"), where + ".rope.from"),
                               text(member(rope, "to", where + ".rope"), where + ".rope.to")};
  v.base_position = texts(member(j, "base_position", where), where + ".base_position");
  v.base_quaternion = texts(member(j, "base_quaternion", where), where + ".base_quaternion");
  v.joint_positions = texts(member(j, "joint_positions", where), where + ".joint_positions");
  if (v.base_position.size() != 3) bad(where + ".base_position", "a list of 3 state names");
  if (v.base_quaternion.size() != 4) bad(where + ".base_quaternion", "a list of 4 state names");
  return v;
}

Surface surface_from_json(const json& j, const std::string& where) {
  Surface s;
  const json& n = member(j, "normal", where);
  if (!n.is_array() || n.size() != 3) bad(where + ".normal", "a list of 3 numbers");
  for (std::size_t i = 0; i < 3; ++i)
    s.normal[i] = number(n[i], where + ".normal[" + std::to_string(i) + "]");
  s.offset = number(member(j, "offset", where), where + ".offset");
  const json& gap = member(j, "gap", where);
  if (!gap.is_null()) {
    if (!gap.is_array() || gap.size() != 2) bad(where + ".gap", "null or a list of 2 numbers");
    s.gap =
        std::array<double, 2>{number(gap[0], where + ".gap[0]"), number(gap[1], where + ".gap[1]")};
  }
  return s;
}

}  // namespace belay::ocp
