// A test plugin built against another plugin API version (BELAY_PLUGIN_API_VERSION_OVERRIDE is
// set by CMake): the registry must refuse it.
#include <belay/plugin/plugin.hpp>

#include "greeter.hpp"

namespace {
struct Future final : belay::test::Greeter {
  [[nodiscard]] std::string greet(const std::string& who) const override { return "Hi " + who; }
};
}  // namespace

BELAY_PLUGIN(belay::test::Greeter, Future, .name = "future", .version = "9.0.0",
             .doc = "From the future")
