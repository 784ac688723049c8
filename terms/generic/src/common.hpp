// Internal helpers of the generic terms.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "belay/terms/generic.hpp"

namespace belay::terms::detail {

// Matches numbers to names (see NamedValues). `key` names the numbers' option for errors.
NamedValues match(const std::vector<std::string>& names, const ocp::Numbers& numbers,
                  const config::Options& options, std::string_view key);

// Checks that every name of `values` exists on the stage (as allowed), and that a single base
// name expanded to base[0..k-1] has exactly k components. Errors at `names_key` / `values_key`.
void check_names(const NamedValues& values, const std::vector<std::string>& given_names,
                 const ocp::Stage& stage, const config::Options& options,
                 std::string_view names_key, std::string_view values_key,
                 ocp::VariableKinds allowed);

}  // namespace belay::terms::detail
