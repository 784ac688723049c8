// The generic terms: build() on a symbolic stage, evaluated through a Function, against the hand
// formulas; boxes; placements; option errors located at their keys.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "belay/models/classic.hpp"
#include "belay/terms/generic.hpp"
#include "fixture.hpp"

using namespace termtest;
namespace terms = belay::terms;
using ocp::Placement;

// Fixture layout: x = [q1, q2, v[0], v[1], v[2]], u = [u, w[0], w[1]], p = [T].

TEST_CASE("bounds: boxes per variable, vector bases, broadcast", "[terms][bounds]") {
  Fixture fx;
  terms::Bounds b(
      options("variables: [q1, u]\nlower: -2\nupper: [2, 20]", terms::Bounds::schema()));
  CHECK(b.family() == "bounds");
  CHECK(b.placement().where == Placement::Where::all);
  CHECK_FALSE(b.needs_controls());
  const auto boxes = b.boxes();
  REQUIRE(boxes.size() == 2);
  CHECK(boxes[0].variable == "q1");
  CHECK(boxes[0].lower == -2);
  CHECK(boxes[0].upper == 2);
  CHECK(boxes[1].variable == "u");
  CHECK(boxes[1].upper == 20);
  const auto out = b.build(fx.stage());
  CHECK_FALSE(out.has_cost);
  CHECK(out.rows.g.size() == 0);

  // One vector name with one value per component.
  terms::Bounds v(options("variables: [v]\nupper: [1, 2, 3]\nat: final", terms::Bounds::schema()));
  REQUIRE(v.boxes().size() == 3);
  CHECK(v.boxes()[2].variable == "v[2]");
  CHECK(v.boxes()[2].upper == 3);
  CHECK(std::isinf(v.boxes()[2].lower));
  CHECK(v.placement().where == Placement::Where::final);
  (void)v.build(fx.stage(false));
  // A vector base with one value: the same bound on every component (Box names the base).
  terms::Bounds w(options("variables: [w, dt]\nlower: 0", terms::Bounds::schema()));
  REQUIRE(w.boxes().size() == 2);
  CHECK(w.boxes()[0].variable == "w");
  CHECK(w.boxes()[1].variable == "dt");
  (void)w.build(fx.stage());
}

TEST_CASE("bounds: option errors", "[terms][bounds]") {
  Fixture fx;
  auto schema = terms::Bounds::schema();
  auto unknown = config_error([&] {
    terms::Bounds b(options("at: all\nvariables: [q1, nope]\nlower: 0", schema));
    (void)b.build(fx.stage());
  });
  CHECK(unknown.key() == "terms[0].options.variables");
  CHECK(unknown.line() == 2);
  CHECK(unknown.message().find("unknown variable 'nope'") != std::string::npos);
  CHECK(unknown.message().find("q1, q2, v[0]") != std::string::npos);

  auto size = config_error([&] {
    terms::Bounds b(options("variables: [v]\nlower: [0, 1]", schema));
    (void)b.build(fx.stage());
  });
  CHECK(size.key() == "terms[0].options.lower");
  CHECK(size.message().find("wrong size") != std::string::npos);
  CHECK(size.message().find("3 components") != std::string::npos);

  auto mismatch = config_error(
      [&] { terms::Bounds b(options("variables: [q1, q2]\nlower: [0, 1, 2]", schema)); });
  CHECK(mismatch.key() == "terms[0].options.lower");
  auto crossed = config_error(
      [&] { terms::Bounds b(options("variables: [q1]\nlower: 1\nupper: 0", schema)); });
  CHECK(crossed.message().find("lower bound") != std::string::npos);
  auto none = config_error([&] { terms::Bounds b(options("variables: [q1]", schema)); });
  CHECK(none.message().find("lower") != std::string::npos);
  auto missing = config_error([&] { terms::Bounds b(options("lower: 0", schema)); });
  CHECK(missing.key() == "terms[0].options.variables");
  // Parameters (the free horizon's T) have boxes too.
  terms::Bounds T(options("variables: [T]\nlower: 0.5\nupper: 10", schema));
  (void)T.build(fx.stage());
  CHECK(T.boxes().front().variable == "T");
}

TEST_CASE("initial_state and final_state: equality rows", "[terms][state]") {
  Fixture fx;
  terms::InitialState s(options("values: [1, 2, 3, 4, 5]", terms::InitialState::schema()));
  CHECK(s.family() == "initial_state");
  CHECK(s.placement().where == Placement::Where::initial);
  CHECK(s.boxes().empty());
  const auto out = s.build(fx.stage());
  REQUIRE(out.rows.g.size() == 5);
  const auto g = fx.eval(out.rows.g);
  for (int i = 0; i < 5; ++i) CHECK(g[i] == Approx(fx.xv[i] - (i + 1)));
  CHECK(out.rows.lower == std::vector<double>(5, 0.0));
  CHECK(out.rows.upper == std::vector<double>(5, 0.0));

  terms::FinalState f(options("values: {q2: 3.14, v: 0}", terms::FinalState::schema()));
  CHECK(f.family() == "final_state");
  CHECK(f.placement().where == Placement::Where::final);
  const auto fo = f.build(fx.stage(false));
  REQUIRE(fo.rows.g.size() == 4);
  const auto fg = fx.eval(fo.rows.g);
  CHECK(fg[0] == Approx(fx.xv[1] - 3.14));
  CHECK(fg[3] == Approx(fx.xv[4]));

  terms::FinalState named(
      options("variables: [v]\nvalues: [7, 8, 9]", terms::FinalState::schema()));
  const auto no = named.build(fx.stage(false));
  REQUIRE(no.rows.g.size() == 3);
  CHECK(fx.eval(no.rows.g)[1] == Approx(fx.xv[3] - 8));

  terms::InitialState zero(options("values: 0", terms::InitialState::schema()));
  CHECK(zero.build(fx.stage()).rows.g.size() == 5);
}

TEST_CASE("initial_state: box mode", "[terms][state]") {
  Fixture fx;
  terms::InitialState s(
      options("mode: box\nvalues: {q1: 0, q2: 1.5}", terms::InitialState::schema()));
  const auto boxes = s.boxes();
  REQUIRE(boxes.size() == 2);
  CHECK(boxes[1].variable == "q2");
  CHECK(boxes[1].lower == 1.5);
  CHECK(boxes[1].upper == 1.5);
  const auto out = s.build(fx.stage());
  CHECK(out.rows.g.size() == 0);
  terms::InitialState v(
      options("mode: box\nvariables: [v]\nvalues: [1, 2, 3]", terms::InitialState::schema()));
  REQUIRE(v.boxes().size() == 3);
  CHECK(v.boxes()[1].variable == "v[1]");
}

TEST_CASE("initial_state: option errors", "[terms][state]") {
  Fixture fx;
  auto schema = terms::InitialState::schema();
  auto size = config_error([&] {
    terms::InitialState s(options("mode: equality\nvalues: [0, 0, 0]", schema));
    (void)s.build(fx.stage());
  });
  CHECK(size.key() == "terms[0].options.values");
  CHECK(size.line() == 2);
  CHECK(size.message().find("expected 5 values") != std::string::npos);
  CHECK(size.message().find("q1, q2, v[0], v[1], v[2]") != std::string::npos);
  auto unknown = config_error([&] {
    terms::InitialState s(options("values: {q1: 0, speed: 1}", schema));
    (void)s.build(fx.stage());
  });
  CHECK(unknown.key() == "terms[0].options.values");
  CHECK(unknown.message().find("unknown state 'speed'") != std::string::npos);
  auto control = config_error([&] {
    terms::InitialState s(options("values: {u: 0}", schema));
    (void)s.build(fx.stage());
  });
  CHECK(control.message().find("unknown state 'u'") != std::string::npos);
  auto box = config_error(
      [&] { terms::InitialState s(options("mode: box\nvalues: [0, 0, 0, 0, 0]", schema)); });
  CHECK(box.key() == "terms[0].options.mode");
  auto bad = config_error([&] { terms::InitialState s(options("values: {q1: zero}", schema)); });
  CHECK(bad.key() == "terms[0].options.values.q1");
  auto mode =
      config_error([&] { terms::InitialState s(options("values: 0\nmode: soft", schema)); });
  CHECK(mode.key() == "terms[0].options.mode");
}

TEST_CASE("tracking: constant and vector references", "[terms][tracking]") {
  Fixture fx;
  terms::Tracking t(options("variables: [q1, v]\nreference: [1, 2, 3, 4]\nweight: [1, 2, 3, 4]",
                            terms::Tracking::schema()));
  CHECK(t.family() == "tracking");
  CHECK(t.placement().where == Placement::Where::all);
  CHECK_FALSE(t.needs_controls());
  CHECK(t.n_stage_params() == 0);
  const auto out = t.build(fx.stage(false));
  REQUIRE(out.has_cost);
  CHECK_FALSE(out.has_running_cost);
  const auto& x = fx.xv;
  const double expected = 1 * std::pow(x[0] - 1, 2) + 2 * std::pow(x[2] - 2, 2) +
                          3 * std::pow(x[3] - 3, 2) + 4 * std::pow(x[4] - 4, 2);
  CHECK(fx.eval(out.cost) == Approx(expected));

  terms::Tracking d(options("variables: [u, q2]\nreference: 0.5\nweight: 3\nscale_by_dt: true",
                            terms::Tracking::schema()));
  CHECK(d.needs_controls());
  const auto od = d.build(fx.stage());
  CHECK(fx.eval(od.cost) ==
        Approx(3 * fx.dtv * (std::pow(fx.uv[0] - 0.5, 2) + std::pow(x[1] - 0.5, 2))));
  CHECK_FALSE(d.build(fx.stage(false)).has_cost);

  terms::Tracking r(
      options("variables: [w]\nreference: [1, -1]\nrunning: true", terms::Tracking::schema()));
  CHECK(r.needs_controls());
  const auto orr = r.build(fx.stage());
  CHECK_FALSE(orr.has_cost);
  REQUIRE(orr.has_running_cost);
  CHECK(fx.eval(orr.running_cost) == Approx(std::pow(fx.uv[1] - 1, 2) + std::pow(fx.uv[2] + 1, 2)));
  // A control on the final node: not applied there.
  terms::Tracking c(options("variables: [u]\nreference: 1", terms::Tracking::schema()));
  CHECK_FALSE(c.build(fx.stage(false)).has_cost);
  CHECK(c.build(fx.stage()).has_cost);
}

TEST_CASE("tracking: per-node references are stage parameters", "[terms][tracking]") {
  Fixture fx(2);
  terms::Tracking t(options("variables: [q1, q2]\nreference: [[0, 1], [2, 3], [4, 5]]",
                            terms::Tracking::schema()));
  CHECK(t.n_stage_params() == 2);
  std::vector<double> row(2);
  t.stage_params(1, row);
  CHECK(row == std::vector<double>{2, 3});
  t.stage_params(2, row);
  CHECK(row == std::vector<double>{4, 5});
  auto out_of_range = config_error([&] { t.stage_params(3, row); });
  CHECK(out_of_range.key() == "terms[0].options.reference");
  const auto out = t.build(fx.stage());
  CHECK(fx.eval(out.cost) ==
        Approx(std::pow(fx.xv[0] - fx.paramv[0], 2) + std::pow(fx.xv[1] - fx.paramv[1], 2)));

  auto rows = config_error([&] {
    terms::Tracking b(
        options("variables: [q1]\nreference:\n  - [0, 1]\n  - [2]", terms::Tracking::schema()));
  });
  CHECK(rows.key() == "terms[0].options.reference[1]");
  CHECK(rows.line() == 4);
  auto width = config_error([&] {
    terms::Tracking b(
        options("variables: [q1]\nreference: [[0, 1], [2, 3]]", terms::Tracking::schema()));
    (void)b.build(fx.stage());
  });
  CHECK(width.key() == "terms[0].options.reference");
  CHECK(width.message().find("wrong size") != std::string::npos);
}

TEST_CASE("tracking: option errors", "[terms][tracking]") {
  Fixture fx;
  auto schema = terms::Tracking::schema();
  auto size = config_error([&] {
    terms::Tracking t(options("variables: [v]\nreference: [1, 2]", schema));
    (void)t.build(fx.stage());
  });
  CHECK(size.key() == "terms[0].options.reference");
  CHECK(size.line() == 2);
  CHECK(size.message().find("3 components: v[0], v[1], v[2]") != std::string::npos);
  auto weight = config_error([&] {
    terms::Tracking t(options("variables: [v]\nreference: 0\nweight: [1, 2]", schema));
    (void)t.build(fx.stage());
  });
  CHECK(weight.key() == "terms[0].options.weight");
  auto unknown = config_error([&] {
    terms::Tracking t(options("variables: [q3]\nreference: 0", schema));
    (void)t.build(fx.stage());
  });
  CHECK(unknown.key() == "terms[0].options.variables");
  CHECK(unknown.message().find("'q3'") != std::string::npos);
  auto both = config_error([&] {
    terms::Tracking t(
        options("variables: [u]\nreference: 0\nrunning: true\nscale_by_dt: true", schema));
  });
  CHECK(both.key() == "terms[0].options.scale_by_dt");
  auto no_ref = config_error([&] { terms::Tracking t(options("variables: [u]", schema)); });
  CHECK(no_ref.key() == "terms[0].options.reference");
}

TEST_CASE("regularization", "[terms][regularization]") {
  Fixture fx;
  terms::Regularization r(options("variables: [u, w]\nweight: 0.5\nscale_by_dt: true",
                                  terms::Regularization::schema()));
  CHECK(r.family() == "regularization");
  CHECK(r.placement().where == Placement::Where::intervals);
  CHECK(r.needs_controls());
  const auto out = r.build(fx.stage());
  const auto& u = fx.uv;
  CHECK(fx.eval(out.cost) == Approx(0.5 * fx.dtv * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])));
  terms::Regularization s(options("variables: [v]\nweight: [1, 2, 3]\nat: all\nfamily: damping",
                                  terms::Regularization::schema()));
  CHECK(s.family() == "damping");
  CHECK_FALSE(s.needs_controls());
  const auto& x = fx.xv;
  CHECK(fx.eval(s.build(fx.stage(false)).cost) ==
        Approx(x[2] * x[2] + 2 * x[3] * x[3] + 3 * x[4] * x[4]));
  auto unknown = config_error([&] {
    terms::Regularization t(options("variables: [torque]", terms::Regularization::schema()));
    (void)t.build(fx.stage());
  });
  CHECK(unknown.key() == "terms[0].options.variables");
  CHECK(unknown.line() == 1);
}

TEST_CASE("min_time", "[terms][min_time]") {
  Fixture fx;
  terms::MinTime d(options("weight: 2", terms::MinTime::schema()));
  CHECK(d.family() == "min_time");
  CHECK(d.placement().where == Placement::Where::intervals);
  CHECK(d.needs_controls());
  CHECK(fx.eval(d.build(fx.stage()).cost) == Approx(2 * fx.dtv));
  CHECK_FALSE(d.build(fx.stage(false)).has_cost);

  terms::MinTime t(options("mode: T", terms::MinTime::schema()));
  CHECK(t.placement().where == Placement::Where::initial);
  CHECK_FALSE(t.needs_controls());
  CHECK(fx.eval(t.build(fx.stage()).cost) == Approx(fx.pv[0]));

  Fixture fixed(0, false);
  auto no_T = config_error([&] { (void)t.build(fixed.stage()); });
  CHECK(no_T.key() == "terms[0].options.mode");
  CHECK(no_T.message().find("free horizon") != std::string::npos);
  auto many = config_error(
      [&] { terms::MinTime m(options("mode: T\nat: all", terms::MinTime::schema())); });
  CHECK(many.key() == "terms[0].options.at");
}

TEST_CASE("expression: costs", "[terms][expression]") {
  Fixture fx;
  terms::Expression e(
      options("cost: \"sin(q1) * v[1]^2 + 1e-3 * u\"\nweight: 2", terms::Expression::schema()));
  CHECK(e.family() == "expression");
  CHECK_FALSE(e.needs_controls());
  CHECK(e.names() == std::vector<std::string>{"q1", "v[1]", "u"});
  const auto out = e.build(fx.stage());
  REQUIRE(out.has_cost);
  const auto& x = fx.xv;
  CHECK(fx.eval(out.cost) == Approx(2 * (std::sin(x[0]) * x[3] * x[3] + 1e-3 * fx.uv[0])));
  CHECK_FALSE(e.build(fx.stage(false)).has_cost);  // reads a control

  terms::Expression s(options("cost: q1^2 + pi * T", terms::Expression::schema()));
  CHECK(fx.eval(s.build(fx.stage(false)).cost) ==
        Approx(x[0] * x[0] + std::numbers::pi * fx.pv[0]));

  terms::Expression r(options("cost: q1^2 + w[0]^2\nrunning: true", terms::Expression::schema()));
  CHECK(r.needs_controls());
  const auto ro = r.build(fx.stage());
  REQUIRE(ro.has_running_cost);
  CHECK(fx.eval(ro.running_cost) == Approx(x[0] * x[0] + fx.uv[1] * fx.uv[1]));

  terms::Expression d(options("cost: dt * q2", terms::Expression::schema()));
  CHECK(d.needs_controls());
  CHECK(fx.eval(d.build(fx.stage()).cost) == Approx(fx.dtv * x[1]));
}

TEST_CASE("expression: constraints", "[terms][expression]") {
  Fixture fx;
  const auto& x = fx.xv;
  terms::Expression b(
      options("constraint: q1 * q2\nlower: -1\nupper: 2", terms::Expression::schema()));
  const auto out = b.build(fx.stage(false));
  REQUIRE(out.rows.g.size() == 1);
  CHECK(fx.eval(out.rows.g)[0] == Approx(x[0] * x[1]));
  CHECK(out.rows.lower == std::vector<double>{-1});
  CHECK(out.rows.upper == std::vector<double>{2});

  terms::Expression ge(options("constraint: q1 >= -0.25", terms::Expression::schema()));
  const auto go = ge.build(fx.stage());
  CHECK(fx.eval(go.rows.g)[0] == Approx(x[0]));
  CHECK(go.rows.lower == std::vector<double>{-0.25});
  CHECK(std::isinf(go.rows.upper[0]));

  terms::Expression le(options("constraint: \"v[0]^2 <= 2 * q2\"", terms::Expression::schema()));
  const auto lo = le.build(fx.stage());
  CHECK(fx.eval(lo.rows.g)[0] == Approx(x[2] * x[2] - 2 * x[1]));
  CHECK(lo.rows.upper == std::vector<double>{0});
  CHECK(std::isinf(lo.rows.lower[0]));

  terms::Expression eq(options("constraint: q2 == 3", terms::Expression::schema()));
  const auto eo = eq.build(fx.stage());
  CHECK(eo.rows.lower == std::vector<double>{3});
  CHECK(eo.rows.upper == std::vector<double>{3});

  terms::Expression eqs(options("constraint: q1 + q2\nequals: 1", terms::Expression::schema()));
  CHECK(eqs.build(fx.stage()).rows.lower == std::vector<double>{1});
}

TEST_CASE("expression: errors name the variable, the key, the file and line",
          "[terms][expression]") {
  Fixture fx;
  auto schema = terms::Expression::schema();
  auto unknown = config_error([&] {
    terms::Expression e(options("at: all\ncost: q1 + 2 * speed", schema));
    (void)e.build(fx.stage());
  });
  CHECK(unknown.key() == "terms[0].options.cost");
  CHECK(unknown.file() == "terms.yaml");
  CHECK(unknown.line() == 2);
  CHECK(unknown.message().find("unknown variable 'speed' at column 10") != std::string::npos);
  CHECK(unknown.message().find("q1, q2") != std::string::npos);
  CHECK(std::string(unknown.what()).find("terms.yaml:2") != std::string::npos);

  auto syntax =
      config_error([&] { terms::Expression e(options("constraint: q1 +\nupper: 0", schema)); });
  CHECK(syntax.key() == "terms[0].options.constraint");
  CHECK(syntax.message().find("column") != std::string::npos);
  auto vector = config_error([&] {
    terms::Expression e(options("cost: v * 2", schema));
    (void)e.build(fx.stage());
  });
  CHECK(vector.message().find("is a vector") != std::string::npos);
  auto none = config_error([&] { terms::Expression e(options("weight: 1", schema)); });
  CHECK(none.key() == "terms[0].options.cost");
  auto both = config_error(
      [&] { terms::Expression e(options("cost: q1\nconstraint: q2\nupper: 0", schema)); });
  CHECK(both.key() == "terms[0].options.constraint");
  auto no_bounds =
      config_error([&] { terms::Expression e(options("constraint: q1 * q2", schema)); });
  CHECK(no_bounds.message().find("lower") != std::string::npos);
  auto bounds_on_cost =
      config_error([&] { terms::Expression e(options("cost: q1\nupper: 1", schema)); });
  CHECK(bounds_on_cost.key() == "terms[0].options.upper");
}

namespace {
// A stage of the cart-pole, a model with a quantity ("energy").
struct CartPoleStage {
  const belay::models::CartPole model;
  const ocp::VariableSet states = model.states(), controls = model.controls(), parameters;
  ocp::Stage st;
  CartPoleStage() {
    st.model = &model;
    st.states = &states;
    st.controls = &controls;
    st.parameters = &parameters;
    st.x = sym::symbols("x", 4);
    st.u = sym::symbols("u", 1);
    st.dt = sym::Expr::symbol("dt");
  }
};
}  // namespace

TEST_CASE("tracking: a model quantity instead of variables", "[terms][tracking]") {
  CartPoleStage cp;
  const auto& model = cp.model;
  const ocp::Stage& st = cp.st;
  const auto schema = terms::Tracking::schema();
  terms::Tracking t(options("quantity: energy\nreference: 2\nweight: 3", schema));
  const auto out = t.build(st);
  REQUIRE(out.has_cost);
  sym::Function f("f", {{"x", st.x}}, {{"c", out.cost}});
  const Eigen::Vector4d x(0.3, 1.1, -0.4, 0.9);
  CHECK(f({{x[0], x[1], x[2], x[3]}})[0][0] ==
        Approx(3 * std::pow(model.energy<double>(x) - 2, 2)));
  // Its size is the quantity's: a reference list must match it, and the message names it.
  auto size = config_error([&] {
    terms::Tracking b(options("quantity: energy\nreference: [1, 2]", schema));
    (void)b.build(st);
  });
  CHECK(size.key() == "terms[0].options.reference");
  CHECK(size.message().find("energy[0]") != std::string::npos);
  auto unknown = config_error([&] {
    terms::Tracking b(options("quantity: enrgy\nreference: 0", schema));
    (void)b.build(st);
  });
  CHECK(unknown.key() == "terms[0].options.quantity");
  CHECK(unknown.message().find("energy") != std::string::npos);  // the model's list
  auto both = config_error([&] {
    terms::Tracking b(options("quantity: energy\nvariables: [q1]\nreference: 0", schema));
  });
  CHECK(both.key() == "terms[0].options.quantity");
  auto neither = config_error([&] { terms::Tracking b(options("reference: 0", schema)); });
  CHECK(neither.key() == "terms[0].options.variables");
}

TEST_CASE("expression: model quantities by name", "[terms][expression]") {
  CartPoleStage cp;
  const auto& model = cp.model;
  const ocp::Stage& st = cp.st;
  terms::Expression e(options("cost: energy + q1", terms::Expression::schema()));
  const auto out = e.build(st);
  REQUIRE(out.has_cost);
  sym::Function f("f", {{"x", st.x}}, {{"c", out.cost}});
  const Eigen::Vector4d x(0.3, 1.1, -0.4, 0.9);
  CHECK(f({{x[0], x[1], x[2], x[3]}})[0][0] == Approx(model.energy<double>(x) + x[0]));
  auto unknown = config_error([&] {
    terms::Expression bad(options("cost: enrgy", terms::Expression::schema()));
    (void)bad.build(st);
  });
  CHECK(unknown.message().find("energy") != std::string::npos);  // listed among the known names
}
