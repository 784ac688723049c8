// A stage with symbols for the tests of the generic terms, and numeric evaluation of term outputs.
#pragma once

#include <random>
#include <string>
#include <vector>

#include <belay/config.hpp>

#include "belay/ocp/term.hpp"
#include "belay/ocp/variables.hpp"
#include "belay/sym/function.hpp"

namespace termtest {

namespace cfg = belay::config;
namespace ocp = belay::ocp;
namespace sym = belay::sym;

// Options of a term from YAML text, located in "terms.yaml" at terms[0].options.
inline cfg::Options options(const std::string& yaml, const cfg::Schema& schema) {
  return cfg::validate(cfg::parse(yaml, "terms.yaml"), schema, "terms[0].options");
}

// Runs f, which must throw a ConfigError, and returns it.
template <class F>
cfg::ConfigError config_error(F&& f) {
  try {
    f();
  } catch (const cfg::ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError thrown");
  throw std::logic_error("unreachable");
}

// States q1, q2, v[0..2]; controls u, w[0], w[1]; parameter T; with symbols and random values.
struct Fixture {
  ocp::VariableSet states, controls, parameters;
  sym::VectorX x, u, p, params;
  sym::Expr dt = sym::Expr::symbol("dt");
  std::vector<double> xv, uv, pv, paramv;
  double dtv = 0;

  explicit Fixture(int n_params = 0, bool with_T = true, unsigned seed = 7) {
    states.add("q1");
    states.add("q2");
    states.add_vector("v", 3);
    controls.add("u");
    controls.add_vector("w", 2);
    if (with_T) parameters.add("T", 0.5, 10.0, 2.0);
    x = sym::symbols("x", states.size());
    u = sym::symbols("u", controls.size());
    p = sym::symbols("p", parameters.size());
    params = sym::symbols("params", n_params);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-2.0, 2.0);
    for (int i = 0; i < states.size(); ++i) xv.push_back(d(rng));
    for (int i = 0; i < controls.size(); ++i) uv.push_back(d(rng));
    for (int i = 0; i < parameters.size(); ++i) pv.push_back(1.0 + std::abs(d(rng)));
    for (int i = 0; i < n_params; ++i) paramv.push_back(d(rng));
    dtv = 0.05 + 0.1 * std::abs(d(rng));
  }

  // The stage at an interval node (with controls) or at the final node (without).
  ocp::Stage stage(bool with_controls = true) const {
    ocp::Stage s;
    s.states = &states;
    s.controls = &controls;
    s.parameters = &parameters;
    s.x = x;
    if (with_controls) {
      s.u = u;
      s.dt = dt;
    } else {
      s.u = sym::VectorX(0);
      s.dt = 0.0;
    }
    s.p = p;
    s.params = params;
    return s;
  }

  // Numeric value of expressions at the fixture's values, through a compiled Function.
  std::vector<double> eval(const sym::VectorX& out) const {
    std::vector<sym::Port> in{{"x", x}, {"u", u}, {"dt", dt}};
    std::vector<std::vector<double>> values{xv, uv, {dtv}};
    if (p.size() > 0) {
      in.push_back({"p", p});
      values.push_back(pv);
    }
    if (params.size() > 0) {
      in.push_back({"params", params});
      values.push_back(paramv);
    }
    sym::Function f("f", in, {{"out", out}});
    return f(values)[0];
  }
  double eval(const sym::Expr& e) const {
    sym::VectorX v(1);
    v[0] = e;
    return eval(v)[0];
  }
};

}  // namespace termtest
