// belay::transcriptions::DirectCollocation — direct collocation over an ocp::Problem.
//
//   using namespace belay::transcriptions;
//   DirectCollocation dc(CollocationMethod::radau, 3);
//   auto disc = dc.transcribe(problem, nullptr);    // no integrator: the scheme is the method's
//   nlp::StagedProblem& nlp = disc->nlp();          // solve it, then
//   ocp::Trajectories t = disc->trajectories(x);    // the mesh nodes, as multiple shooting
//
// Also the plugin "direct_collocation" of kind "transcription", options
//   method  hermite_simpson (default) | radau
//   degree  1..5, Radau points per interval (default 3; radau only)
// An integrator given to transcribe() (or in the config) is ignored. Built on the transcription
// kit (kit.hpp): the layout, bounds, guesses, terms, boxes and row order are those of
// ocp/transcription.hpp, with the inner points below; a Lie-group model (Model::
// has_discrete_step()) is refused. The defect rows are implicit dynamics in the stage structure
// (nlp/stage_structure.hpp): each couples x_k, u_k and c_k (stage k) with x_{k+1}.
//
// Mesh. N intervals, nodes k = 0..N as for multiple shooting; h_k the length of interval k:
// fixed T/N; free T/N with T the parameter; per_interval the dt control of interval k. Controls
// are piecewise constant: u_k holds on all of interval k, at its collocation points too (so a
// term reading u_k at node k, a cost h_k u_k^2 say, means the same as with multiple shooting).
// Inside interval k, with tau in [0, 1] the local time t = t_k + tau h_k, the method adds
// "inner" state variables:
//
//   hermite_simpson  (separated form) one, the midpoint state x_{k+1/2} at tau = 1/2.
//                    Rows, f_a = f(x_a, u_k):
//                      Simpson defect   x_{k+1} - x_k - h/6 (f_k + 4 f_{k+1/2} + f_{k+1}) = 0
//                      Hermite midpoint x_{k+1/2} - (x_k + x_{k+1})/2 - h/8 (f_k - f_{k+1}) = 0
//   radau            degree d: the Legendre-Gauss-Radau points 0 < tau_1 < ... < tau_d = 1
//                    (radau_scheme below), states X_j at each; X_0 = x_k, X_d = x_{k+1}, so the
//                    interior points X_1 .. X_{d-1} are the inner variables and continuity
//                    between intervals holds by construction (X_d of interval k is x_{k+1}).
//                    Rows, with D the differentiation matrix of the Lagrange basis on tau_0..d:
//                      sum_{i=0..d} D_ji X_i - h f(X_j, u_k) = 0,   j = 1..d.
//                    d = 1 is backward Euler.
//
// The NLP, for nx states, nu model controls and np problem parameters, as the kit lays it out
// (c_k = the inner states of interval k, point by point, n_inner * nx entries):
//
//   defect rows      hermite_simpson: family "simpson_defect" (N*nx rows, interval by interval),
//                    then "hermite_midpoint" (N*nx); radau: family "radau_collocation" (N*d*nx,
//                    interval by interval, point by point). One block per family over
//                    z = [x_k, u_k, c_k, x_{k+1}, p], instantiated for k = 0..N-1.
//   running costs    integrated over interval k by the method's quadrature: hermite_simpson
//                    h/6 (L_k + 4 L_{k+1/2} + L_{k+1}), radau h sum_j b_j L(X_j) (the Radau
//                    weights), all at u_k and the stage parameters of node k, as a cost block of
//                    the term's family over the interval's z.
//
// Trajectories. trajectories() returns the mesh nodes only (time N+1, x nx x (N+1), u nu x N),
// the shape multiple shooting gives, so result files look the same. points() returns every
// state point in time order — the nodes and the inner points — with their times; that is what a
// "collocation" section of result.json (or a finer plot) would be made from.
//
// Errors (an invalid problem, a degree outside 1..5, a term whose output has the wrong sizes or
// cannot be built, a box on an unknown variable) are std::invalid_argument naming the cause.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "belay/ocp/transcription.hpp"
#include "belay/transcriptions/kit.hpp"

namespace belay::transcriptions {

enum class CollocationMethod { hermite_simpson, radau };

// The Legendre-Gauss-Radau scheme of one degree d on [0, 1], computed (not tabulated):
// tau_1..tau_d are the d roots of P_d(2 tau - 1) - P_{d-1}(2 tau - 1), equivalently
// tau = (1 - s)/2 for the roots s of P_{d-1}(s) + P_d(s) (the classic LGR points, mirrored so
// that the end point 1 is included); found as the eigenvalues of the companion matrix of that
// polynomial, then refined by Newton steps on the Legendre recurrence.
struct RadauScheme {
  int degree = 0;
  std::vector<double> tau;      // d + 1 points: tau[0] = 0 (the interval start), tau[1..d]
  Eigen::MatrixXd D;            // d x (d+1): D(j-1, i) = l_i'(tau_j), l_i on tau[0..d]
  std::vector<double> weights;  // d: b_j = integral over [0, 1] of the Lagrange basis
                                // polynomial of tau_j on tau[1..d] (Radau quadrature, exact
                                // for degree 2d - 2)
};
// Throws std::invalid_argument for degree < 1 or degree > 10.
RadauScheme radau_scheme(int degree);

// Where each variable is, and every state point of a solution (kit.hpp).
using CollocationLayout = NodeLayout;
using CollocationPoints = NodePoints;
using CollocationDiscretization = NodeDiscretization;

class DirectCollocation : public ocp::Transcription {
 public:
  // Throws std::invalid_argument for a radau degree outside 1..5 (the degree is not used by
  // hermite_simpson).
  explicit DirectCollocation(CollocationMethod method = CollocationMethod::hermite_simpson,
                             int degree = 3);
  std::string name() const override { return "direct_collocation"; }
  CollocationMethod method() const { return method_; }
  int degree() const { return degree_; }
  // The integrator is not used (may be null). Throws std::invalid_argument (see above).
  std::unique_ptr<ocp::Discretization> transcribe(
      const ocp::Problem& problem,
      std::shared_ptr<const ocp::Integrator> integrator) const override;

 private:
  CollocationMethod method_;
  int degree_;
};

}  // namespace belay::transcriptions
