// The third plugin of the family library (see family_a.cpp), in another translation unit.
#include <belay/plugin/plugin.hpp>

#include "greeter.hpp"

namespace {
struct Sleepy final : belay::test::Greeter {
  [[nodiscard]] std::string greet(const std::string& who) const override { return "Zzz " + who; }
};
}  // namespace

BELAY_PLUGIN(belay::test::Greeter, Sleepy, .name = "sleepy", .version = "2.2.0")
