#include "belay/ocp/term_base.hpp"

#include <utility>

#include "belay/ocp/options.hpp"

namespace belay::ocp {

TermBase::TermBase(std::string family, const config::Options& options)
    : options_(options),
      placement_(placement_from(options, "at")),
      family_(options.has("family") ? options.get<std::string>("family") : std::move(family)) {
  if (family_.empty()) options.fail("family", "must not be empty");
}

config::Option family_option(const std::string& family) {
  config::Option o = config::Option::string("family");
  o.default_value(config::Value(family)).doc("Family name of the term in NLP size breakdowns");
  return o;
}

}  // namespace belay::ocp
