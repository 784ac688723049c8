// A test plugin that has the record but cannot be loaded: it needs a symbol nobody defines.
#include <belay/plugin/plugin.hpp>

#include "greeter.hpp"

extern "C" int belay_test_symbol_that_does_not_exist(int);

namespace {
struct Broken final : belay::test::Greeter {
  [[nodiscard]] std::string greet(const std::string& who) const override {
    return who + std::to_string(belay_test_symbol_that_does_not_exist(1));
  }
};
}  // namespace

BELAY_PLUGIN(belay::test::Greeter, Broken, .name = "broken")
