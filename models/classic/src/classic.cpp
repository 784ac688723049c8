#include "belay/models/classic.hpp"

#include <stdexcept>

namespace belay::models {

using config::Option;

// ---- cart_pole ----------------------------------------------------------------------------------

config::Schema CartPole::schema() {
  return {
      Option::real("m_cart").default_value(1.0).min(0.0).doc("Cart mass m1 [kg]"),
      Option::real("m_pole").default_value(0.3).min(0.0).doc("Pole (tip) mass m2 [kg]"),
      Option::real("length").default_value(0.5).min(0.0).doc("Pole length l [m]"),
      Option::real("gravity").default_value(9.81).doc("Gravity g [m/s^2]"),
  };
}

CartPole::CartPole(const config::Options& o)
    : p_{o.get<double>("m_cart"), o.get<double>("m_pole"), o.get<double>("length"),
         o.get<double>("gravity")} {
  if (!(p_.m_cart > 0)) o.fail("m_cart", "must be positive");
  if (!(p_.length > 0)) o.fail("length", "must be positive");
}

ocp::VariableSet CartPole::states() const {
  ocp::VariableSet s;
  s.add("q1");
  s.add("q2");
  s.add("dq1");
  s.add("dq2");
  return s;
}

ocp::VariableSet CartPole::controls() const {
  ocp::VariableSet s;
  s.add("u");
  return s;
}

sym::VectorX CartPole::quantity(std::string_view name, const sym::VectorX& x,
                                const sym::VectorX& u) const {
  if (name == "energy") {
    sym::VectorX e(1);
    e[0] = energy(x);
    return e;
  }
  return Model::quantity(name, x, u);
}

// ---- van_der_pol --------------------------------------------------------------------------------

ocp::VariableSet VanDerPol::states() const {
  ocp::VariableSet s;
  s.add("x1");
  s.add("x2");
  return s;
}

ocp::VariableSet VanDerPol::controls() const {
  ocp::VariableSet s;
  s.add("u");
  return s;
}

// ---- brachistochrone ----------------------------------------------------------------------------

config::Schema Brachistochrone::schema() {
  return {Option::real("gravity").default_value(9.80665).doc("Gravity g [m/s^2]")};
}

Brachistochrone::Brachistochrone(const config::Options& o) : p_{o.get<double>("gravity")} {}

ocp::VariableSet Brachistochrone::states() const {
  ocp::VariableSet s;
  s.add("x");
  s.add("y");
  s.add("v");
  return s;
}

ocp::VariableSet Brachistochrone::controls() const {
  ocp::VariableSet s;
  s.add("theta");
  return s;
}

// ---- hanging_chain ------------------------------------------------------------------------------

config::Schema HangingChain::schema() {
  return {
      Option::integer("n").default_value(5).bounds(1, 10000).doc("Number of free masses"),
      Option::real("m").default_value(0.1).doc("Mass of each free mass [kg]"),
      Option::real("D").default_value(20.0).doc("Link stiffness D [N/m]"),
      Option::real("L").default_value(0.2).doc("Link rest length L [m]"),
      Option::real("g").default_value(9.81).doc("Gravity g [m/s^2], along -z"),
  };
}

HangingChain::HangingChain(const Params& p) : p_(p) {
  if (p_.n < 1)
    throw std::invalid_argument("hanging_chain: n must be >= 1, got " + std::to_string(p_.n));
  if (!(p_.m > 0)) throw std::invalid_argument("hanging_chain: m must be positive");
  if (!(p_.L > 0)) throw std::invalid_argument("hanging_chain: L must be positive");
}

HangingChain::HangingChain(const config::Options& o)
    : p_{o.get<int>("n"), o.get<double>("m"), o.get<double>("D"), o.get<double>("L"),
         o.get<double>("g")} {
  if (!(p_.m > 0)) o.fail("m", "must be positive");
  if (!(p_.L > 0)) o.fail("L", "must be positive");
}

Eigen::VectorXd HangingChain::rest_state() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nx());
  for (int i = 1; i <= p_.n; ++i) x[3 * (i - 1)] = i * p_.L;
  x[6 * p_.n] = (p_.n + 1) * p_.L;
  return x;
}

ocp::VariableSet HangingChain::states() const {
  ocp::VariableSet s;
  const Eigen::VectorXd rest = rest_state();
  for (int i = 1; i <= p_.n; ++i)
    for (int j = 0; j < 3; ++j)
      s.add("p" + std::to_string(i) + "[" + std::to_string(j) + "]", -ocp::inf, ocp::inf,
            rest[3 * (i - 1) + j]);
  for (int i = 1; i <= p_.n; ++i) s.add_vector("v" + std::to_string(i), 3);
  for (int j = 0; j < 3; ++j)
    s.add("pe[" + std::to_string(j) + "]", -ocp::inf, ocp::inf, rest[6 * p_.n + j]);
  return s;
}

ocp::VariableSet HangingChain::controls() const {
  ocp::VariableSet s;
  s.add_vector("u", 3);
  return s;
}

}  // namespace belay::models
