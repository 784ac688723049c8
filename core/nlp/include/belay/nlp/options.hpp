// belay::nlp — a backend's options from a validated config, and the error for a refused one.
//
// Every backend (Ipopt, NLopt, ...) keeps its own table of options and checks a value when it is
// set; what they share is how a config's options reach it: each validated config value becomes
// an nlp::OptionValue, the backend's setter is called, and anything refused becomes a
// config::ConfigError at the option's line in the config file.
//
//   nlp::set_options(options, {.backend = "Ipopt", .accepted = "a number or a string"},
//                    [&](const std::string& name, const nlp::OptionValue& value) {
//                      solver->set_option(name, value);  // throws nlp::OptionError
//                    });
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "belay/config/options.hpp"
#include "belay/nlp/solver.hpp"

namespace belay::nlp {

// An option a backend refuses: unknown name, wrong type, value out of range or not among the
// choices. option() names it.
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string option, const std::string& message);
  ~OptionError() override;
  [[nodiscard]] const std::string& option() const { return option_; }

 private:
  std::string option_;
};

// What a backend takes from a config, for the message about a value of another kind:
// "an <backend> option is <accepted>, not a list of numbers".
struct ConfigOptionKinds {
  std::string_view backend;   // "Ipopt"
  std::string_view accepted;  // "a number or a string"
  bool booleans = true;       // false: a boolean is refused with that message too
};

// Called once per option with its converted value; throws OptionError to refuse it.
using OptionSetter = std::function<void(const std::string& name, const OptionValue& value)>;

// A config value as a backend option: a boolean, an integer (as long), a real or a string; false
// (and `out` untouched) for any other kind (a list, a map, ...).
[[nodiscard]] bool to_option_value(const config::Value& value, OptionValue& out);

// Calls `set` for every option of `options`, in order. A value of a kind the backend does not
// take (see ConfigOptionKinds), or an OptionError thrown by `set`, throws config::ConfigError
// located at that option's value, with the backend's message.
void set_options(const config::Options& options, const ConfigOptionKinds& kinds,
                 const OptionSetter& set);

// A backend built from a config's validated options: the class a solver plugin registers (the
// convention of plugin/plugin.hpp, constructor from options and static schema()). Backend has a
// default constructor, set_option(name, value) throwing OptionError, static config::Schema
// schema() and a static ConfigOptionKinds config_kinds.
//
//   BELAY_PLUGIN(nlp::Solver, nlp::ConfiguredSolver<ipopt::IpoptSolver>, .name = "ipopt", ...,
//                .schema = &ipopt::IpoptSolver::schema)
template <class Backend>
class ConfiguredSolver final : public Backend {
 public:
  explicit ConfiguredSolver(const config::Options& options) {
    set_options(options, Backend::config_kinds,
                [this](const std::string& name, const OptionValue& value) {
                  this->set_option(name, value);
                });
  }
};

}  // namespace belay::nlp
