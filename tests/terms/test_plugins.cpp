// The generic terms as "term" plugins, loaded through plugin::Registry from the build tree.
#include <catch2/catch.hpp>

#include <belay/config.hpp>

#include "belay/ocp/term.hpp"
#include "belay/plugin/registry.hpp"
#include "fixture.hpp"

using namespace termtest;
namespace plugin = belay::plugin;

namespace {
const plugin::Registry& registry() {
  static const plugin::Registry r = [] {
    const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
    return plugin::Registry(o);
  }();
  return r;
}
}  // namespace

TEST_CASE("every generic term loads as a plugin and builds", "[terms][plugins]") {
  Fixture fx;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bounds", "variables: [q1, u]\nlower: -1\nupper: 1"},
      {"initial_state", "values: [0, 0, 0, 0, 0]"},
      {"final_state", "values: {q1: 1}"},
      {"tracking", "variables: [q1]\nreference: 2"},
      {"regularization", "variables: [u]"},
      {"min_time", "{}"},
      {"expression", "cost: q1 * q2"},
  };
  for (const auto& [name, yaml] : cases) {
    INFO(name);
    const plugin::PluginInfo& info = registry().find("term", name);
    CHECK(info.kind == "term");
    CHECK(info.interface == std::string(ocp::Term::plugin_interface));
    CHECK_FALSE(info.schema.empty());
    auto term =
        registry().create<ocp::Term>("term", name, cfg::parse(yaml, "p.yaml"), "terms[0].options");
    REQUIRE(term);
    CHECK(term->family() == name);
    const bool with_controls = term->needs_controls() || name == "regularization";
    (void)term->build(fx.stage(with_controls));
  }
  CHECK(registry().list("term").size() >= cases.size());
}

TEST_CASE("plugin option errors carry the key path and the file", "[terms][plugins]") {
  auto e = config_error([&] {
    (void)registry().create<ocp::Term>(
        "term", "tracking", cfg::parse("variables: [q1]\nreference: 0\nwieght: 2", "p.yaml"),
        "terms[3].options");
  });
  CHECK(e.key() == "terms[3].options.wieght");
  CHECK(e.file() == "p.yaml");
  CHECK(e.line() == 3);
  Fixture fx;
  auto term = registry().create<ocp::Term>(
      "term", "expression", cfg::parse("\ncost: q1 + foo", "p.yaml"), "terms[1].options");
  auto u = config_error([&] { (void)term->build(fx.stage()); });
  CHECK(u.key() == "terms[1].options.cost");
  CHECK(u.line() == 2);
  CHECK(u.message().find("unknown variable 'foo'") != std::string::npos);
}
