#include "belay/config/suggest.hpp"

#include <algorithm>
#include <utility>

namespace belay::config {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Two rows of the dynamic-programming table: distances from a[0..i) to every prefix of b.
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> suggestions(std::string_view word,
                                     const std::vector<std::string>& candidates, std::size_t most) {
  std::vector<std::pair<std::size_t, std::size_t>> close;  // {distance, index}
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const std::string& c = candidates[i];
    const std::size_t d = edit_distance(word, c);
    const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), c.size()) / 3);
    // A prefix or part of a long name is a likely slip even when many letters are missing.
    const bool contains = word.size() >= 5 && c.size() >= 5 &&
                          (c.find(word) != std::string::npos || word.find(c) != std::string::npos);
    if (d <= limit || contains) close.emplace_back(d, i);
  }
  std::stable_sort(close.begin(), close.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (std::size_t k = 0; k < close.size() && k < most; ++k)
    out.push_back(candidates[close[k].second]);
  return out;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates,
                         std::size_t most) {
  const std::vector<std::string> close = suggestions(word, candidates, most);
  if (close.empty()) return {};
  std::string s = "; did you mean ";
  for (std::size_t i = 0; i < close.size(); ++i) {
    if (i > 0) s += i + 1 == close.size() ? " or " : ", ";
    s += "'" + close[i] + "'";
  }
  return s + "?";
}

}  // namespace belay::config
