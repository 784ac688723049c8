// Checking belay option values against Ipopt's registered options, and setting them.
#pragma once

#include <coin/IpOptionsList.hpp>

#include <string>

#include "belay/nlp/solver.hpp"

namespace belay::ipopt::detail {

// The value converted to the option's type (throws OptionError if unknown or not convertible).
nlp::OptionValue convert(const std::string& name, const nlp::OptionValue& value);

// Sets a converted value; throws OptionError with Ipopt's message if Ipopt refuses it. `errors`
// is the text collected by a journal of `options`' journalist, cleared before the call.
void set(Ipopt::OptionsList& options, const std::string& name, const nlp::OptionValue& value,
         std::string& errors);

// Checks a value on a scratch options list (converted value returned; OptionError if refused).
nlp::OptionValue check(const std::string& name, const nlp::OptionValue& value);

std::string to_string(const nlp::OptionValue& value);

}  // namespace belay::ipopt::detail
