// core/ocp options helpers: the "at" placement option, number-or-list options, variable names,
// and TermBase (placement, family and options of a term built from a config).
#include <catch2/catch.hpp>

#include <cmath>

#include "belay/ocp/options.hpp"
#include "belay/ocp/term_base.hpp"
#include "fixture.hpp"

using namespace termtest;
using ocp::Placement;

namespace {
cfg::Schema at_schema(const std::string& def = "all") {
  cfg::Schema s;
  s.add(ocp::placement_option(def));
  s.add(ocp::numbers_option("lower"));
  s.add(cfg::Option::string_vector("variables"));
  return s;
}
Placement at(const std::string& yaml) {
  return ocp::placement_from(options(yaml, at_schema()));
}
}  // namespace

TEST_CASE("placement: the forms of 'at'", "[options]") {
  CHECK(at("{}").where == Placement::Where::all);
  CHECK(ocp::placement_from(options("{}", at_schema("final"))).where == Placement::Where::final);
  CHECK(at("at: all").where == Placement::Where::all);
  CHECK(at("at: initial").where == Placement::Where::initial);
  CHECK(at("at: final").where == Placement::Where::final);
  CHECK(at("at: intervals").where == Placement::Where::intervals);
  const Placement a = at("at: action:stance");
  CHECK(a.where == Placement::Where::action);
  CHECK(a.action == "stance");
  CHECK(a.include_final);
  const Placement b = at("at: action:flight:no_final");
  CHECK(b.action == "flight");
  CHECK_FALSE(b.include_final);
  const Placement r = at("at: [2, -3]");
  CHECK(r.where == Placement::Where::range);
  CHECK(r.first == 2);
  CHECK(r.last == -3);
  const Placement k = at("at: 4");
  CHECK(k.where == Placement::Where::range);
  CHECK(k.first == 4);
  CHECK(k.last == 4);
  CHECK(r.resolve(10, {}) == std::vector<int>{2, 3, 4, 5, 6, 7, 8});
  for (const auto* text : {"all", "initial", "final", "intervals", "action:a", "action:a:no_final",
                           "action:a,b:first", "action:a:no_final:first:no_initial"}) {
    Placement p = at(std::string("at: \"") + text + "\"");
    CHECK(ocp::placement_text(p) == text);
  }
  CHECK(ocp::placement_text(r) == "[2, -3]");
}

TEST_CASE("placement: the modifiers of an action placement", "[options]") {
  // Nodes 0-2 a, 3-4 b, 5-7 a, 8-9 b; the final node 10 ends the last span, b.
  ocp::Schedule schedule;
  for (const auto& [action, n] : {std::pair{"a", 3}, {"b", 2}, {"a", 3}, {"b", 2}})
    schedule.append(action, n);
  CHECK(at("at: action:a").resolve(10, schedule) == std::vector<int>{0, 1, 2, 5, 6, 7});
  const Placement first = at("at: \"action:a:first\"");
  CHECK(first.first_of_run);
  CHECK(first.resolve(10, schedule) == std::vector<int>{0, 5});
  CHECK(at("at: \"action:a:first:no_initial\"").resolve(10, schedule) == std::vector<int>{5});
  CHECK(at("at: \"action:a:no_initial\"").resolve(10, schedule) == std::vector<int>{1, 2, 5, 6, 7});
  // The runs of a union: a and b together are one run from node 0 to the final node.
  CHECK(at("at: \"action:a,b:first\"").resolve(10, schedule) == std::vector<int>{0});
  CHECK(at("at: \"action:b:no_final:first\"").resolve(10, schedule) == std::vector<int>{3, 8});
  CHECK(at("at: \"action:b:first\"").resolve(10, schedule) == std::vector<int>{3, 8});
  CHECK(at("at: \"action:b\"").resolve(10, schedule) == std::vector<int>{3, 4, 8, 9, 10});
  // Modifiers in any order; an unknown one is named.
  CHECK(at("at: \"action:a:no_initial:first\"").resolve(10, schedule) == std::vector<int>{5});
  auto e = config_error([&] { (void)at("at: \"action:a:last\""); });
  CHECK(e.message().find("unknown modifier 'last'") != std::string::npos);
}

TEST_CASE("placement: errors are located at the key", "[options]") {
  for (const auto* bad : {"at: everywhere", "at: [1, 2, 3]", "at: [a, 2]", "at: [5, 2]",
                          "at: {x: 1}", "at: \"action:\"", "at: \"action:a:b\""}) {
    INFO(bad);
    auto e = config_error([&] { (void)at(std::string("variables: [x]\n") + bad); });
    CHECK(e.file() == "terms.yaml");
    CHECK(e.line() == 2);
    CHECK(e.key().rfind("terms[0].options.at", 0) == 0);
  }
  auto e = config_error([&] { (void)at("at: everywhere"); });
  CHECK(e.message().find("unknown placement 'everywhere'") != std::string::npos);
  CHECK(e.message().find("action:NAME") != std::string::npos);
  auto f = config_error([&] { (void)at("at: [0, x]"); });
  CHECK(f.key() == "terms[0].options.at[1]");
}

TEST_CASE("numbers: a number or a list", "[options]") {
  auto n = ocp::numbers_from(options("lower: 2.5", at_schema()), "lower");
  REQUIRE(n);
  CHECK(n->scalar);
  CHECK(n->values == std::vector<double>{2.5});
  auto l = ocp::numbers_from(options("lower: [1, -.inf, .inf, -2e-3]", at_schema()), "lower");
  REQUIRE(l);
  CHECK_FALSE(l->scalar);
  REQUIRE(l->values.size() == 4);
  CHECK(std::isinf(l->values[1]));
  CHECK(l->values[1] < 0);
  CHECK(l->values[3] == Approx(-2e-3));
  CHECK_FALSE(ocp::numbers_from(options("{}", at_schema()), "lower"));
  const auto o = options("lower: [1, 2]", at_schema());
  CHECK(ocp::numbers_from(o, "lower")->sized(2, o, "lower", "") == std::vector<double>{1, 2});
  auto e =
      config_error([&] { (void)ocp::numbers_from(o, "lower")->sized(3, o, "lower", "3 things"); });
  CHECK(e.key() == "terms[0].options.lower");
  CHECK(e.message().find("wrong size") != std::string::npos);
  auto bad = config_error(
      [&] { (void)ocp::numbers_from(options("lower: [1, x]", at_schema()), "lower"); });
  CHECK(bad.key() == "terms[0].options.lower[1]");
  CHECK(bad.line() == 1);
  auto quoted =
      config_error([&] { (void)ocp::numbers_from(options("lower: '3'", at_schema()), "lower"); });
  CHECK(quoted.key() == "terms[0].options.lower");
}

TEST_CASE("variables: names, vector bases and unknown names", "[options]") {
  Fixture fx;
  const auto o = options("\nvariables: [q2, v, \"w[1]\", T, dt]", at_schema());
  const auto vars = ocp::resolve_variables(o.get<std::vector<std::string>>("variables"), fx.stage(),
                                           o, "variables");
  REQUIRE(vars.size() == 7);
  using K = ocp::StageVariable::Kind;
  CHECK((vars[0].kind == K::state && vars[0].index == 1 && vars[0].name == "q2"));
  CHECK((vars[1].kind == K::state && vars[1].index == 2 && vars[1].name == "v[0]"));
  CHECK((vars[3].kind == K::state && vars[3].index == 4));
  CHECK((vars[4].kind == K::control && vars[4].index == 2 && vars[4].name == "w[1]"));
  CHECK((vars[5].kind == K::parameter && vars[5].index == 0));
  CHECK(vars[6].kind == K::dt);
  CHECK(ocp::stage_value(fx.stage(), vars[4]).is_same(fx.u[2]));
  CHECK_FALSE(ocp::available(fx.stage(false), vars[4]));
  CHECK(ocp::available(fx.stage(false), vars[0]));
  CHECK_THROWS_AS(ocp::stage_value(fx.stage(false), vars[4]), std::out_of_range);

  const auto bad = options("\nvariables: [q1, foo]", at_schema());
  auto e = config_error([&] {
    (void)ocp::resolve_variables(bad.get<std::vector<std::string>>("variables"), fx.stage(), bad,
                                 "variables");
  });
  CHECK(e.key() == "terms[0].options.variables");
  CHECK(e.file() == "terms.yaml");
  CHECK(e.line() == 2);
  CHECK(e.message().find("unknown variable 'foo'") != std::string::npos);
  CHECK(e.message().find("q1, q2, v[0], v[1], v[2], u, w[0], w[1], T, dt") != std::string::npos);

  // A kind that is not allowed.
  auto k = config_error([&] {
    (void)ocp::resolve_variables({"u"}, fx.stage(), bad, "variables",
                                 {.states = true, .controls = false});
  });
  CHECK(k.message().find("cannot be used here") != std::string::npos);
  auto dup = config_error([&] {
    (void)ocp::resolve_variables({"v", "v[1]"}, fx.stage(), bad, "variables");
  });
  CHECK(dup.message().find("twice") != std::string::npos);
}

namespace {
// The smallest TermBase: its schema has "at" (default intervals) and "family".
class Probe : public ocp::TermBase {
 public:
  explicit Probe(const cfg::Options& options, bool controls = false) : TermBase("probe", options) {
    needs_controls_ = controls;
  }
  static cfg::Schema schema() {
    cfg::Schema s;
    s.add(ocp::placement_option("intervals"));
    s.add(ocp::family_option("probe"));
    s.add(cfg::Option::real("weight").default_value(1.0));
    return s;
  }
  ocp::TermOutput build(const ocp::Stage&) const override { return {}; }
};
}  // namespace

TEST_CASE("TermBase: placement, family and options from the config", "[options][term_base]") {
  const Probe p(options("weight: 2", Probe::schema()));
  CHECK(p.placement().where == Placement::Where::intervals);
  CHECK(p.family() == "probe");
  CHECK_FALSE(p.needs_controls());
  CHECK(p.options().get<double>("weight") == 2.0);
  CHECK(p.options().path() == "terms[0].options");

  const Probe q(options("at: final\nfamily: contact", Probe::schema()), true);
  CHECK(q.placement().where == Placement::Where::final);
  CHECK(q.family() == "contact");
  CHECK(q.needs_controls());

  // The family option's default is the term's name, documented for `belay plugins`.
  const cfg::Option family = ocp::family_option("probe");
  CHECK(family.name() == "family");
  REQUIRE(family.default_value());
  CHECK(std::get<std::string>(*family.default_value()) == "probe");

  const auto empty = config_error([] { Probe e(options("family: ''", Probe::schema())); });
  CHECK(empty.key() == "terms[0].options.family");
  CHECK(empty.line() == 1);
  CHECK_THAT(empty.message(), Catch::Contains("must not be empty"));
  const auto bad_at = config_error([] { Probe e(options("at: nowhere", Probe::schema())); });
  CHECK(bad_at.key() == "terms[0].options.at");
}
