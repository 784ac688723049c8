// The classic models B1-B4: variables, dynamics against the cards' formulas at random points (in
// double and traced through sym::Function), and loading as "model" plugins.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <belay/config.hpp>

#include "belay/models/classic.hpp"
#include "belay/plugin/registry.hpp"
#include "belay/sym/function.hpp"

namespace models = belay::models;
namespace ocp = belay::ocp;
namespace sym = belay::sym;
namespace cfg = belay::config;
namespace plugin = belay::plugin;

namespace {

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale = 1.0) {
  std::uniform_real_distribution<double> d(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

// The model's symbolic dynamics evaluated at (x, u) through a compiled Function.
Eigen::VectorXd traced(const ocp::Model& m, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const int nx = m.states().size(), nu = m.controls().size();
  sym::VectorX xs = sym::symbols("x", nx), us = sym::symbols("u", nu);
  sym::Function f("f", {{"x", xs}, {"u", us}}, {{"dx", m.dynamics(xs, us)}});
  auto out = f({std::vector<double>(x.data(), x.data() + nx),
                std::vector<double>(u.data(), u.data() + nu)})[0];
  return Eigen::Map<Eigen::VectorXd>(out.data(), static_cast<Eigen::Index>(out.size()));
}

void check_close(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  REQUIRE(a.size() == b.size());
  for (int i = 0; i < a.size(); ++i) {
    INFO("component " << i);
    CHECK(a[i] == Approx(b[i]).epsilon(1e-12).margin(1e-12));
  }
}

const plugin::Registry& registry() {
  static const plugin::Registry r = [] {
    const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
    return plugin::Registry(o);
  }();
  return r;
}

}  // namespace

TEST_CASE("cart_pole (B1): variables and dynamics", "[models][cart_pole]") {
  const models::CartPole m;
  CHECK(m.name() == "cart_pole");
  CHECK(m.states().names() == std::vector<std::string>{"q1", "q2", "dq1", "dq2"});
  CHECK(m.controls().names() == std::vector<std::string>{"u"});
  const auto states = m.states();
  for (const auto& c : states.components()) CHECK(std::isinf(c.lower));
  const double m1 = 1.0, m2 = 0.3, l = 0.5, g = 9.81;
  std::mt19937 rng(1);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = random_vector(rng, 4, 3.0), u = random_vector(rng, 1, 20.0);
    const double q2 = x[1], dq1 = x[2], dq2 = x[3], s = std::sin(q2), c = std::cos(q2);
    Eigen::VectorXd card(4);
    card << dq1, dq2, (l * m2 * s * dq2 * dq2 + u[0] + m2 * g * c * s) / (m1 + m2 * (1 - c * c)),
        -(l * m2 * c * s * dq2 * dq2 + u[0] * c + (m1 + m2) * g * s) /
            (l * m1 + l * m2 * (1 - c * c));
    check_close(m.rhs<double>(x, u), card);
    check_close(traced(m, x, u), card);
  }
  // Options change the parameters.
  const models::CartPole heavy({2.0, 0.5, 1.0, 9.0});
  const Eigen::VectorXd x = Eigen::Vector4d(0.1, 0.7, -0.3, 1.2),
                        u = Eigen::VectorXd::Constant(1, 3.0);
  const double s = std::sin(0.7), c = std::cos(0.7);
  CHECK(heavy.rhs<double>(x, u)[2] ==
        Approx((1.0 * 0.5 * s * 1.44 + 3.0 + 0.5 * 9.0 * c * s) / (2.0 + 0.5 * s * s)));
  // The energy quantity: conserved by the unforced dynamics to first order (dE/dt = u * dq1 = 0 at
  // u = 0).
  sym::VectorX xs = sym::symbols("x", 4), us = sym::symbols("u", 1);
  REQUIRE(m.quantities() == std::vector<std::string>{"energy"});
  CHECK(m.quantity("energy", xs, us).size() == 1);
  CHECK_THROWS_AS(m.quantity("momentum", xs, us), std::out_of_range);
  const Eigen::VectorXd x0 = Eigen::Vector4d(0.2, 1.0, 0.4, -0.8), u0 = Eigen::VectorXd::Zero(1);
  const double h = 1e-6;
  const Eigen::VectorXd dx = m.rhs<double>(x0, u0);
  const double dE = (m.energy<double>(x0 + h * dx) - m.energy<double>(x0 - h * dx)) / (2 * h);
  CHECK(dE == Approx(0.0).margin(1e-6));
}

TEST_CASE("van_der_pol (B2): variables and dynamics", "[models][van_der_pol]") {
  const models::VanDerPol m;
  CHECK(m.states().names() == std::vector<std::string>{"x1", "x2"});
  CHECK(m.controls().names() == std::vector<std::string>{"u"});
  std::mt19937 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = random_vector(rng, 2, 2.0), u = random_vector(rng, 1);
    const Eigen::VectorXd card = Eigen::Vector2d((1 - x[1] * x[1]) * x[0] - x[1] + u[0], x[0]);
    check_close(m.rhs<double>(x, u), card);
    check_close(traced(m, x, u), card);
  }
}

TEST_CASE("brachistochrone (B3): variables and dynamics", "[models][brachistochrone]") {
  const models::Brachistochrone m;
  CHECK(m.params().gravity == 9.80665);
  CHECK(m.states().names() == std::vector<std::string>{"x", "y", "v"});
  CHECK(m.controls().names() == std::vector<std::string>{"theta"});
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = random_vector(rng, 3, 5.0), u = random_vector(rng, 1, 3.0);
    const double g = 9.80665, th = u[0];
    const Eigen::VectorXd card =
        Eigen::Vector3d(x[2] * std::sin(th), -x[2] * std::cos(th), g * std::cos(th));
    check_close(m.rhs<double>(x, u), card);
    check_close(traced(m, x, u), card);
  }
}

namespace {
// B4 written from the card, independently of the model's indexing helpers.
Eigen::VectorXd chain_card(int n, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const double m = 0.1, D = 20, L = 0.2;
  const Eigen::Vector3d gvec(0, 0, -9.81);
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(n + 2), Eigen::Vector3d::Zero());
  for (int i = 1; i <= n; ++i) p[i] = x.segment<3>(3 * (i - 1));
  p[n + 1] = x.segment<3>(6 * n);
  std::vector<Eigen::Vector3d> f(static_cast<std::size_t>(n + 2), Eigen::Vector3d::Zero());
  for (int k = 1; k <= n + 1; ++k) {
    const Eigen::Vector3d d = p[k] - p[k - 1];
    f[k] = D * (1 - L / d.norm()) * d;
  }
  Eigen::VectorXd dx(6 * n + 3);
  for (int i = 1; i <= n; ++i) {
    dx.segment<3>(3 * (i - 1)) = x.segment<3>(3 * n + 3 * (i - 1));
    dx.segment<3>(3 * n + 3 * (i - 1)) = (f[i + 1] - f[i]) / m + gvec;
  }
  dx.segment<3>(6 * n) = u;
  return dx;
}
}  // namespace

TEST_CASE("hanging_chain (B4): variables and dynamics", "[models][hanging_chain]") {
  const models::HangingChain m;
  CHECK(m.params().n == 5);
  const auto states = m.states();
  REQUIRE(states.size() == 33);
  CHECK(states[0].name == "p1[0]");
  CHECK(states[14].name == "p5[2]");
  CHECK(states[15].name == "v1[0]");
  CHECK(states[30].name == "pe[0]");
  CHECK(states.indices("v3") == std::vector<int>{21, 22, 23});
  CHECK(m.controls().names() == std::vector<std::string>{"u[0]", "u[1]", "u[2]"});
  // Guesses: the card's x(0).
  CHECK(states[3].guess == Approx(0.4));
  CHECK(states[30].guess == Approx(1.2));
  CHECK(states[31].guess == 0.0);
  for (int n : {1, 2, 5}) {
    models::HangingChain::Params p;
    p.n = n;
    const models::HangingChain chain(p);
    CHECK(chain.states().size() == 6 * n + 3);
    std::mt19937 rng(static_cast<unsigned>(4 + n));
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd x = chain.rest_state() + random_vector(rng, 6 * n + 3, 0.05);
      const Eigen::VectorXd u = random_vector(rng, 3);
      const Eigen::VectorXd card = chain_card(n, x, u);
      check_close(chain.rhs<double>(x, u), card);
      check_close(traced(chain, x, u), card);
    }
  }
  // At rest the links are unstretched: only gravity acts.
  const Eigen::VectorXd rest = m.rest_state();
  const Eigen::VectorXd dx = m.rhs<double>(rest, Eigen::Vector3d::Zero());
  CHECK(dx[15 + 2] == Approx(-9.81));
  CHECK(dx[15 + 0] == Approx(0.0).margin(1e-12));
  CHECK_THROWS_AS(models::HangingChain(models::HangingChain::Params{0, 0.1, 20, 0.2, 9.81}),
                  std::invalid_argument);
}

TEST_CASE("every classic model loads as a plugin", "[models][plugins]") {
  for (const char* name : {"cart_pole", "van_der_pol", "brachistochrone", "hanging_chain"}) {
    INFO(name);
    const plugin::PluginInfo& info = registry().find("model", name);
    CHECK(info.interface == std::string(ocp::Model::plugin_interface));
    auto model = registry().create<ocp::Model>("model", name);
    REQUIRE(model);
    CHECK(model->name() == name);
    CHECK(model->states().size() > 0);
  }
  auto chain = registry().create<ocp::Model>("model", "hanging_chain", cfg::parse("n: 2", "m.yaml"),
                                             "model.options");
  CHECK(chain->states().size() == 15);
  auto pole = registry().create<ocp::Model>(
      "model", "cart_pole", cfg::parse("length: 1.0\ngravity: 10", "m.yaml"), "model.options");
  const auto* cp = dynamic_cast<const models::CartPole*>(pole.get());
  if (cp) CHECK(cp->params().length == 1.0);  // (RTTI across the plugin boundary is not guaranteed)
  try {
    (void)registry().create<ocp::Model>("model", "hanging_chain", cfg::parse("\nn: 0", "m.yaml"),
                                        "model.options");
    FAIL("no ConfigError");
  } catch (const cfg::ConfigError& e) {
    CHECK(e.key() == "model.options.n");
    CHECK(e.file() == "m.yaml");
    CHECK(e.line() == 2);
  }
  try {
    (void)registry().create<ocp::Model>("model", "cart_pole", cfg::parse("mass: 2", "m.yaml"),
                                        "model.options");
    FAIL("no ConfigError");
  } catch (const cfg::ConfigError& e) {
    CHECK(e.key() == "model.options.mass");
  }
}
