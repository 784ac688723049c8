// belay::ocp::TermBase — the plumbing every term built from config options shares: it keeps the
// validated options, reads the placement ("at") and the family ("family", else the term's own
// name), and answers needs_controls() from a flag the derived term sets.
//
//   class Mine : public ocp::TermBase {
//    public:
//     static config::Schema schema() {
//       config::Schema s;
//       s.add(ocp::placement_option("all")).add(ocp::family_option("mine"));
//       ...
//     }
//     explicit Mine(const config::Options& options) : TermBase("mine", options) { ... }
//   };
//
// Anything that can only be checked once the model is known is reported from build() as a
// config::ConfigError located at the option (options().fail(name, message)).
#pragma once

#include <string>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/ocp/term.hpp"

namespace belay::ocp {

class TermBase : public Term {
 public:
  std::string family() const override { return family_; }
  const Placement& placement() const override { return placement_; }
  bool needs_controls() const override { return needs_controls_; }
  const config::Options& options() const { return options_; }

 protected:
  // Reads "at" (see placement_from) and "family" if the options have it, else `family`; a
  // ConfigError at "family" if that is empty.
  TermBase(std::string family, const config::Options& options);
  config::Options options_;
  Placement placement_;
  std::string family_;
  bool needs_controls_ = false;
};

// The "family" option of a term's schema: a string defaulting to `family`, the name the term's
// rows and costs are counted under in NLP size breakdowns.
config::Option family_option(const std::string& family);

}  // namespace belay::ocp
