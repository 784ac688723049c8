// belay::config — "did you mean ...?" for a misspelt name: the one policy every belay message
// uses (config keys and choices, plugin names, backend options).
//
//   msg += config::did_you_mean("wieght", {"weight", "target"});   // "; did you mean 'weight'?"
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace belay::config {

/// Levenshtein distance: the fewest one-character insertions, deletions and substitutions that
/// turn `a` into `b`.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// Up to `most` candidates close to `word`, closest first (ties in the candidates' order). A
/// candidate is close when its edit distance is at most a third of the shorter name (at least 1),
/// or when, both being 5 characters or more, one contains the other ("max_iterations" and
/// "max_iter"). Empty when none is close.
[[nodiscard]] std::vector<std::string> suggestions(std::string_view word,
                                                   const std::vector<std::string>& candidates,
                                                   std::size_t most = 1);

/// "; did you mean 'a'?" ("'a', 'b' or 'c'" for several) from suggestions(), or "" when none is
/// close: to append to an error message.
[[nodiscard]] std::string did_you_mean(std::string_view word,
                                       const std::vector<std::string>& candidates,
                                       std::size_t most = 1);

}  // namespace belay::config
