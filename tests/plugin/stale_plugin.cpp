// A test plugin compiled as if against another belay version, another ABI, or an older version
// of the Greeter interface (one of BELAY_TEST_STALE_BELAY, BELAY_TEST_STALE_ABI,
// BELAY_TEST_STALE_INTERFACE, set by CMake with the plugin name): the registry must refuse it.
#include <belay/plugin/plugin.hpp>

#include "greeter.hpp"

namespace {

/// The Greeter interface as it was before its "/1" version.
struct OldGreeter {
  static constexpr const char* plugin_interface = "belay::test::Greeter/0";
  static constexpr const char* plugin_kind = "greeter";
  virtual ~OldGreeter() = default;
  [[nodiscard]] virtual std::string greet(const std::string& who) const = 0;
};

#ifdef BELAY_TEST_STALE_INTERFACE
using Interface = OldGreeter;
#else
using Interface = belay::test::Greeter;
#endif

struct Stale final : Interface {
  [[nodiscard]] std::string greet(const std::string& who) const override { return "Old " + who; }
};

}  // namespace

BELAY_PLUGIN(Interface, Stale, .name = BELAY_TEST_STALE_NAME, .version = "0.5.0")
