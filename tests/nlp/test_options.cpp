// nlp::set_options: a config's options reaching a backend's setter, and the errors at their line.
#include <catch2/catch.hpp>

#include <optional>

#include <belay/config.hpp>

#include "belay/nlp/options.hpp"

namespace cfg = belay::config;
namespace nlp = belay::nlp;

namespace {

// Options of a solver from YAML text, located in "solver.yaml" at solver.options.
cfg::Options solver_options(const std::string& yaml) {
  const cfg::Schema schema{cfg::Option::real("tol"), cfg::Option::integer("max_iter"),
                           cfg::Option::string("strategy"), cfg::Option::boolean("verbose"),
                           cfg::Option::real_vector("scale")};
  return cfg::validate(cfg::parse(yaml, "solver.yaml"), schema, "solver.options");
}

const nlp::ConfigOptionKinds kinds{.backend = "Toy", .accepted = "a number or a string"};

// The ConfigError f throws, if any.
template <class F>
std::optional<cfg::ConfigError> refusal(F&& f) {
  try {
    f();
  } catch (const cfg::ConfigError& e) {
    return e;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("config values become backend option values", "[nlp][options]") {
  nlp::OptionValue v;
  CHECK(nlp::to_option_value(cfg::Value(true), v));
  CHECK(std::get<bool>(v) == true);
  CHECK(nlp::to_option_value(cfg::Value(std::int64_t{42}), v));
  CHECK(std::get<long>(v) == 42);
  CHECK(nlp::to_option_value(cfg::Value(0.25), v));
  CHECK(std::get<double>(v) == 0.25);
  CHECK(nlp::to_option_value(cfg::Value(std::string("adaptive")), v));
  CHECK(std::get<std::string>(v) == "adaptive");
  CHECK_FALSE(nlp::to_option_value(cfg::Value(std::vector<double>{1, 2}), v));
  CHECK(std::get<std::string>(v) == "adaptive");  // untouched
}

TEST_CASE("set_options calls the setter once per option, in order", "[nlp][options]") {
  std::vector<std::pair<std::string, nlp::OptionValue>> seen;
  nlp::set_options(solver_options("tol: 1.0e-8\nmax_iter: 50\nstrategy: adaptive\nverbose: true"),
                   kinds, [&](const std::string& name, const nlp::OptionValue& value) {
                     seen.emplace_back(name, value);
                   });
  REQUIRE(seen.size() == 4);
  CHECK(seen[0].first == "tol");
  CHECK(std::get<double>(seen[0].second) == 1e-8);
  CHECK(seen[1].first == "max_iter");
  CHECK(std::get<long>(seen[1].second) == 50);
  CHECK(std::get<std::string>(seen[2].second) == "adaptive");
  CHECK(std::get<bool>(seen[3].second) == true);
}

TEST_CASE("set_options reports refused values at their line", "[nlp][options]") {
  auto ignore = [](const std::string&, const nlp::OptionValue&) {};
  // A kind the backend does not take.
  const auto list =
      refusal([&] { nlp::set_options(solver_options("tol: 1.0\nscale: [1, 2]"), kinds, ignore); });
  REQUIRE(list);
  CHECK(list->line() == 2);
  CHECK(list->key() == "solver.options.scale");
  CHECK(list->message() == "an Toy option is a number or a string, not a list of numbers");

  // Booleans refused when the backend has none.
  const nlp::ConfigOptionKinds no_bool{
      .backend = "Toy", .accepted = "a number or a name", .booleans = false};
  const auto b =
      refusal([&] { nlp::set_options(solver_options("verbose: false"), no_bool, ignore); });
  REQUIRE(b);
  CHECK(b->line() == 1);
  CHECK(b->message() == "an Toy option is a number or a name, not a boolean");

  // The backend's own refusal, with its message, at the option.
  const auto refused = refusal([&] {
    nlp::set_options(solver_options("tol: 1.0\nmax_iter: -3"), kinds,
                     [](const std::string& name, const nlp::OptionValue& value) {
                       if (std::get_if<long>(&value) && std::get<long>(value) < 0)
                         throw nlp::OptionError(name, "Toy option '" + name + "' must be >= 0");
                     });
  });
  REQUIRE(refused);
  CHECK(refused->line() == 2);
  CHECK(refused->key() == "solver.options.max_iter");
  CHECK(refused->message() == "Toy option 'max_iter' must be >= 0");
}

TEST_CASE("OptionError names its option", "[nlp][options]") {
  const nlp::OptionError e("tol", "Toy option 'tol' must be positive");
  CHECK(e.option() == "tol");
  CHECK(std::string(e.what()) == "Toy option 'tol' must be positive");
  CHECK_THROWS_AS(throw e, std::invalid_argument);
}

namespace {
// A backend with ConfiguredSolver's requirements: default constructor, set_option, schema() and
// config_kinds.
class ToySolver : public nlp::Solver {
 public:
  static constexpr nlp::ConfigOptionKinds config_kinds{
      .backend = "Toy", .accepted = "a number", .booleans = false};
  static cfg::Schema schema() {
    return {cfg::Option::real("tol"), cfg::Option::boolean("verbose")};
  }
  std::string name() const override { return "toy"; }
  void set_option(const std::string& name, const nlp::OptionValue& value) {
    if (std::get<double>(value) <= 0) throw nlp::OptionError(name, "'" + name + "' must be > 0");
    options[name] = value;
  }
  nlp::Result solve(nlp::Problem&, const nlp::Point*, const nlp::IterationCallback&) override {
    return {};
  }
  nlp::OptionMap options;
};
}  // namespace

TEST_CASE("ConfiguredSolver builds a backend from config options", "[nlp][options]") {
  auto parse = [](const std::string& yaml) {
    return cfg::validate(cfg::parse(yaml, "s.yaml"), ToySolver::schema(), "solver.options");
  };
  const nlp::ConfiguredSolver<ToySolver> s(parse("tol: 0.5"));
  CHECK(s.name() == "toy");
  CHECK(std::get<double>(s.options.at("tol")) == 0.5);
  const auto refused = refusal([&] { nlp::ConfiguredSolver<ToySolver> t(parse("tol: -1")); });
  REQUIRE(refused);
  CHECK(refused->key() == "solver.options.tol");
  CHECK(refused->message() == "'tol' must be > 0");
  const auto kind = refusal([&] { nlp::ConfiguredSolver<ToySolver> t(parse("verbose: true")); });
  REQUIRE(kind);
  CHECK(kind->message() == "an Toy option is a number, not a boolean");
}
