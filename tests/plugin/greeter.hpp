// The plugin interface used by the plugin tests.
#pragma once

#include <string>

namespace belay::test {

struct Greeter {
  static constexpr const char* plugin_interface = "belay::test::Greeter/1";
  static constexpr const char* plugin_kind = "greeter";
  virtual ~Greeter() = default;
  [[nodiscard]] virtual std::string greet(const std::string& who) const = 0;
};

}  // namespace belay::test
