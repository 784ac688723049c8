// A test library with several plugins: two declared in this file, one in family_b.cpp.
#include <belay/plugin/plugin.hpp>

#include "greeter.hpp"

namespace {
struct Cheerful final : belay::test::Greeter {
  [[nodiscard]] std::string greet(const std::string& who) const override { return "Yay, " + who; }
};
struct Grumpy final : belay::test::Greeter {
  [[nodiscard]] std::string greet(const std::string& who) const override {
    return "Go away, " + who;
  }
};
}  // namespace

BELAY_PLUGIN(belay::test::Greeter, Cheerful, .name = "cheerful", .version = "2.0.0")
BELAY_PLUGIN(belay::test::Greeter, Grumpy, .name = "grumpy", .version = "2.1.0", .doc = "Grumbles")
