// belay::run — reading a result.json safely: a file that is not one (too large, nested deeper
// than any result, not JSON, not a belay result) is refused with a message naming the file
// before it can exhaust the memory or the stack.
//
// Limits (a result of the largest benchmark is a few MB, nested 4 deep):
//   max_result_bytes  1 GiB   the file's size, checked before it is read
//   max_result_depth  64      arrays and objects inside each other, checked by a linear scan
//                             of the text before the (recursive) JSON parser sees it
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace belay::run {

inline constexpr std::uintmax_t max_result_bytes = std::uintmax_t{1} << 30;
inline constexpr int max_result_depth = 64;

// The deepest nesting of '[' and '{' in a JSON text (brackets inside strings do not count),
// without parsing it; stops counting once `limit` is exceeded (returns limit + 1).
int json_nesting_depth(std::string_view text, int limit = max_result_depth);

// Parses a result.json's text; `source` names it in messages. Throws std::invalid_argument
// "<source>: ..." when the text is nested deeper than max_result_depth, is not JSON, or is not a
// belay result (an object with "format": "belay-result/...").
nlohmann::json parse_result(std::string_view text, const std::string& source);

// Reads and parses a result.json: as parse_result, and also refuses a file that cannot be read,
// is a directory or is larger than max_result_bytes.
nlohmann::json read_result(const std::filesystem::path& file);

}  // namespace belay::run
