#include "belay/nlp/options.hpp"

#include <utility>

namespace belay::nlp {

OptionError::OptionError(std::string option, const std::string& message)
    : std::invalid_argument(message), option_(std::move(option)) {}
OptionError::~OptionError() = default;

bool to_option_value(const config::Value& value, OptionValue& out) {
  if (const auto* b = std::get_if<bool>(&value))
    out = *b;
  else if (const auto* i = std::get_if<std::int64_t>(&value))
    out = static_cast<long>(*i);
  else if (const auto* d = std::get_if<double>(&value))
    out = *d;
  else if (const auto* s = std::get_if<std::string>(&value))
    out = *s;
  else
    return false;
  return true;
}

void set_options(const config::Options& options, const ConfigOptionKinds& kinds,
                 const OptionSetter& set) {
  for (const auto& e : options.entries()) {
    OptionValue value;
    const bool refused_bool = !kinds.booleans && std::holds_alternative<bool>(e.value);
    if (refused_bool || !to_option_value(e.value, value))
      options.fail(e.name, "an " + std::string(kinds.backend) + " option is " +
                               std::string(kinds.accepted) + ", not " + config::describe(e.value));
    try {
      set(e.name, value);
    } catch (const OptionError& error) {
      options.fail(e.name, error.what());
    }
  }
}

}  // namespace belay::nlp
