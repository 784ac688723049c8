// belay::config — reading YAML documents, base overlays and command-line overrides.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "belay/config/node.hpp"

namespace belay::config {

/// Limits on what a config may ask of the parser, so that a hostile or broken file is refused with
/// a ConfigError naming it instead of exhausting the stack (yaml-cpp and the conversion to Node
/// recurse once per level) or the memory (an alias expanded again and again). The largest config
/// of the project is a few KB, nested 7 deep, with a few hundred values.
inline constexpr std::size_t max_config_bytes = std::size_t{4} << 20;  ///< a file, 4 MiB
inline constexpr int max_config_depth = 64;  ///< block and flow collections inside each other
inline constexpr std::size_t max_config_nodes = 200000;  ///< values, aliases counted expanded

/// An upper estimate of the nesting of a YAML text without parsing it (linear, no recursion):
/// indentation levels plus compact "- - " entries plus open flow brackets outside quotes and
/// comments. Stops counting once `limit` is exceeded (returns limit + 1). Block scalars (| and >)
/// are skipped.
[[nodiscard]] int yaml_nesting_depth(std::string_view yaml, int limit = max_config_depth);

/// Parses one YAML document from text. `origin` names it in locations (a file name, "<string>").
/// Syntax errors and duplicate keys throw ConfigError with origin, line and column; so does a
/// text nested deeper than max_config_depth or with more than max_config_nodes values.
[[nodiscard]] Node parse(std::string_view yaml, std::string origin = "<string>");

/// Reads one YAML file as is (no base overlay). A missing or unreadable file, one larger than
/// max_config_bytes, a syntax error or a duplicate key throws ConfigError naming the file (and
/// line, column).
[[nodiscard]] Node load_file_raw(const std::filesystem::path& file);

/// Reads a YAML file and resolves its base overlays: if the top-level map has a key `base` (a file
/// name, or a list of them, relative to the including file), those files are loaded (recursively,
/// cycles are refused), merged in order, and this file is deep-merged over them (see merge()); the
/// `base` key is removed. A file reached a second time (e.g. `base: [jump_improved.yaml,
/// jump_code_weights.yaml]`, both overlays of jump.yaml) is merged once, at its first appearance,
/// so that the second overlay adds its own changes without undoing the first one's. Every node
/// keeps the location of the file it came from.
[[nodiscard]] Node load_file(const std::filesystem::path& file);

/// Deep merge of `overlay` into `target`: maps merge key by key (recursively), anything else
/// (scalars, lists, null) replaces. A null value in a map therefore resets an option to its
/// default.
void merge(Node& target, const Node& overlay);

/// One step of a key path: a map key or a sequence index.
struct PathStep {
  std::string key;  ///< empty for an index
  std::size_t index = 0;
  [[nodiscard]] bool is_index() const { return key.empty(); }
};

/// Parses "terms[3].options.weight" into steps; throws ConfigError (at `where`) if malformed.
[[nodiscard]] std::vector<PathStep> parse_path(std::string_view path, const Location& where = {});

/// The node at a key path, or nullptr.
[[nodiscard]] const Node* find_path(const Node& root, std::string_view path);

/// Sets the node at a key path, creating missing maps on the way; a sequence index must exist or
/// be equal to the size (append). Throws ConfigError (at `where`) when the path crosses a scalar or
/// an index is out of range.
void set_path(Node& root, std::string_view path, Node value, const Location& where = {});

/// Applies one override "key.path=value" (as given to `--set`): the value is parsed as YAML (a
/// scalar, a flow sequence `[1, 2]` or a flow map `{a: 1}`; empty means null, i.e. "default").
/// Its location is the origin "--set key.path=value", so errors name the override.
void apply_override(Node& root, std::string_view assignment);
void apply_overrides(Node& root, const std::vector<std::string>& assignments);

/// Emits a node as YAML text (block style).
[[nodiscard]] std::string to_yaml(const Node& node);

}  // namespace belay::config
