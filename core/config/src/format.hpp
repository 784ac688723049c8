// Private helpers of belay::config: scalar parsing and formatting.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace belay::config::detail {

/// Shortest text that parses back to the same double; ".inf", "-.inf", ".nan" for non-finite.
std::string format_yaml_number(double value);
/// Shortest text, for messages ("inf", "-inf", "nan").
std::string format_number(double value);

/// YAML 1.2 core schema scalars (plain, i.e. unquoted, text).
bool parse_bool(std::string_view text, bool& out);
bool parse_int(std::string_view text, std::int64_t& out);
bool parse_real(std::string_view text, double& out);
bool is_null_text(std::string_view text);

/// "a, b, c" (each quoted with 'q' if given).
std::string join(const std::vector<std::string>& items, std::string_view quote = "");

}  // namespace belay::config::detail
