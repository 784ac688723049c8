// belay::integrators::Cvodes — the step of an interval by SUNDIALS CVODES (BDF or Adams), a
// numeric ocp::Integrator with exact sensitivities.
//
//   auto cvodes =
//   std::make_shared<belay::integrators::Cvodes>(belay::integrators::CvodesOptions{});
//   sym::Function F = cvodes->step_function(f, nx, nu);   // F(x, u, h) -> xf
//
// Also the plugin "cvodes" of kind "integrator", with the options of CvodesOptions (method,
// reltol, abstol, max_steps, hessian).
//
// What the step Function computes. F(x, u, h) = y(1) for y' = h f(y, u), y(0) = x: the interval
// is integrated in the scaled time tau = t / h in [0, 1], so h is an ordinary input (any sign, 0
// included) and the derivatives with respect to it come from the same sensitivity system. The
// right-hand side, its Jacobian d(h f)/dy (dense matrix and dense LU, SUNDenseMatrix /
// SUNLinSol_Dense) and the sensitivity right-hand sides are compiled once from the symbolic ODE
// with core/sym.
//
// Derivatives, all numeric Functions (sym::NumericFunction):
// - jacobian(xf, x | u | h): first-order forward sensitivities S = dy/dw, w = (x, u, h),
//   integrated with the state under CVODES's error control (CV_STAGGERED, errconS on), so they
//   are exact to the integrator's tolerance, not finite differences. Dense nx x n patterns.
//   The three Jacobians share one solve: the last point is cached.
// - hessian exact: lagrangian_hessian(wrt, -1, xf) = lambda^T d2 y(1) / dw2 from second-order
//   forward sensitivities s_ij' = phi_y s_ij + D2 phi[(S_i, e_i), (S_j, e_j)] (phi = h f),
//   one vector per pair i <= j, integrated and error-controlled with the first-order ones. Cost
//   grows as n^2 / 2 sensitivity vectors of nx entries (n = nx + nu + 1): fine for the small
//   stage systems of multiple shooting, expensive for large ones.
// - hessian limited_memory: no second derivatives (Function::has_hessian() false). A
//   transcription then builds an NLP without a Hessian (nlp::Problem::has_hessian() false) and
//   the NLP backend approximates it (Ipopt: hessian_approximation limited-memory, L-BFGS). The
//   first derivatives stay exact.
//
// Failures. If CVODES fails (too many steps, error test or convergence failures, a non-finite
// right-hand side), the outputs are NaN, which the NLP layer reports as a failed evaluation
// (Ipopt then shortens its step). CVODES's own messages are not printed.
//
// Thread safety: several threads may evaluate the Functions; each kind of solve (value, first
// order, second order) owns one CVODES instance behind a mutex, so evaluations of one kind are
// serialised.
#pragma once

#include <string>

#include "belay/ocp/integrator.hpp"

namespace belay::integrators {

struct CvodesOptions {
  enum class Method { bdf, adams };
  enum class Hessian { exact, limited_memory };
  Method method = Method::bdf;  // BDF for stiff problems, Adams-Moulton for non-stiff ones
  double reltol = 1e-10;        // relative tolerance (states and sensitivities)
  double abstol = 1e-10;        // absolute tolerance (states and sensitivities)
  long max_steps = 20000;       // internal steps per interval before CVODES gives up
  Hessian hessian = Hessian::exact;
};

class Cvodes : public ocp::Integrator {
 public:
  // Throws std::invalid_argument for tolerances that are negative or both zero, or
  // max_steps < 1.
  explicit Cvodes(CvodesOptions options = {});
  std::string name() const override { return "cvodes"; }
  const CvodesOptions& options() const { return options_; }

  bool is_numeric() const override { return true; }
  // Throws std::logic_error: CVODES has no symbolic step; use step_function().
  sym::VectorX step(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                    const sym::Expr& h) const override;
  // The numeric step Function described above. Throws std::invalid_argument if nx < 1, nu < 0
  // or f does not return nx entries.
  sym::Function step_function(const ocp::Ode& f, int nx, int nu) const override;

 private:
  CvodesOptions options_;
};

}  // namespace belay::integrators
