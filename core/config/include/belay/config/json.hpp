// belay::config — JSON views of configs, options and schemas (for result files).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "belay/config/node.hpp"
#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"

namespace belay::config {

/// A document as JSON. Plain scalars are typed as YAML reads them (null, booleans, integers,
/// reals, otherwise strings); quoted scalars are strings. Non-finite reals become the strings
/// "inf", "-inf", "nan" (JSON has no such numbers).
[[nodiscard]] nlohmann::json to_json(const Node& node);
/// Resolved options (defaults included), typed. Intervals are [lower, upper].
[[nodiscard]] nlohmann::json to_json(const Options& options);
[[nodiscard]] nlohmann::json to_json(const Value& value);
/// A schema as JSON: per option name, type, doc, required, default, min, max, size, allowed,
/// nested.
[[nodiscard]] nlohmann::json to_json(const Schema& schema);
/// A JSON value as a document (strings quoted, so they stay strings), e.g. to replay a result's
/// config. `location` is given to every node.
[[nodiscard]] Node from_json(const nlohmann::json& json, const Location& location = {});

}  // namespace belay::config
