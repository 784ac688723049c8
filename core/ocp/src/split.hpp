// core/ocp internal: splitting placement texts ("action:L,D:first") at a delimiter.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace belay::ocp::detail {

// The pieces of `text` between `delimiter`s, empty ones included ("a,,b" -> a, "", b).
inline std::vector<std::string> split(std::string_view text, char delimiter) {
  std::vector<std::string> parts;
  for (std::size_t b = 0;;) {
    const std::size_t e = text.find(delimiter, b);
    parts.emplace_back(
        text.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) return parts;
    b = e + 1;
  }
}

}  // namespace belay::ocp::detail
