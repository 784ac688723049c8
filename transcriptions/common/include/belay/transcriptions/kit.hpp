// belay::transcriptions kit — what every node-based transcription shares.
//
// A transcription of belay (multiple shooting, direct collocation, trapezoidal collocation) is a
// subclass of Kit that writes only its own rows between nodes and its own quadrature of running
// costs; everything else that ocp/transcription.hpp asks of a transcription is done here, once:
// the layout of the decision vector, variable bounds and guesses, dt_per_action, the tracing and
// placement of terms, boxes, the clipped guess, the stage structure and the Discretization that
// reads trajectories back.
//
//   class Euler final : public Kit {            // a toy: forward Euler "defects"
//    public:
//     using Kit::Kit;
//    protected:
//     void add_interval_rows() override {
//       const IntervalSymbols s = interval_symbols(sym::symbols("x", layout().nx),
//                                                  sym::symbols("u", layout().nu),
//                                                  sym::symbols("p", layout().np));
//       const sym::VectorX g = s.xn - s.x - interval_length(s.u, s.p) * dynamics(s.x, s.u);
//       add_interval_instances(nlp().add_block("euler_defect", s.z(), {}, nullptr, g),
//                              layout().nx);
//     }
//     RunningCost add_running_cost(const ocp::Term&, const TermSymbols& at,
//                                  const sym::Expr& L) override {
//       const sym::Expr q = at.stage.dt * L;   // rectangle rule over [x_k, u_k, p]
//       return {nlp().add_block(at.family, at.z(), at.stage.params, &q, {}), false};
//     }
//   };
//   auto disc = Euler("euler", problem, {}).build();
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "belay/nlp/staged.hpp"
#include "belay/ocp/problem.hpp"
#include "belay/ocp/transcription.hpp"
#include "belay/sym/expr.hpp"

namespace belay::transcriptions {

// Where each variable is in the decision vector (ocp/transcription.hpp):
//   [x_0, u_0, c_0, x_1, u_1, c_1, ..., x_{N-1}, u_{N-1}, c_{N-1}, x_N, p]
struct NodeLayout {
  int intervals = 0;        // N
  int nx = 0;               // states per point
  int nu = 0;               // entries of u_k: the model's controls, plus dt if dt_control
  int nu_model = 0;         // the model's controls
  int np = 0;               // problem parameters
  int n_inner = 0;          // inner state points per interval (c_k holds n_inner * nx)
  bool dt_control = false;  // TimeMode::per_interval

  int stride() const { return nx + nu + n_inner * nx; }
  int x(int k) const { return k * stride(); }                   // x_k, k = 0..N
  int u(int k) const { return x(k) + nx; }                      // u_k, k = 0..N-1
  int dt(int k) const { return u(k) + nu_model; }               // dt of interval k
  int inner(int k, int j) const { return u(k) + nu + j * nx; }  // inner point j of interval k
  int p() const { return intervals * stride() + nx; }           // the parameters
  int n_var() const { return p() + np; }
};

// Every state point of a solution, in time order: the nodes and the inner points.
struct NodePoints {
  std::vector<double> time;   // size N * (n_inner + 1) + 1
  Eigen::MatrixXd x;          // nx x points
  std::vector<int> interval;  // the interval of each point (N for the final node)
  std::vector<bool> node;     // true at mesh nodes
};

// The discretization of every kit transcription: the NLP and how to read it.
class NodeDiscretization final : public ocp::Discretization {
 public:
  NodeDiscretization(std::unique_ptr<nlp::StagedProblem> nlp, NodeLayout layout,
                     std::vector<double> inner_tau, ocp::Horizon horizon, int T_index,
                     std::vector<std::string> state_names, std::vector<std::string> control_names,
                     std::vector<std::string> parameter_names);

  nlp::StagedProblem& nlp() override { return *nlp_; }
  const nlp::StagedProblem& nlp() const { return *nlp_; }
  // The mesh nodes: time N+1, x nx x (N+1), u nu x N, p. Throws std::invalid_argument if z does
  // not have n_var() entries.
  ocp::Trajectories trajectories(std::span<const double> z) const override;
  // The nodes and the inner points (for multiple shooting: the nodes). Throws like
  // trajectories().
  NodePoints points(std::span<const double> z) const;
  const NodeLayout& layout() const { return layout_; }
  // Local times in (0, 1) of the inner points of an interval.
  const std::vector<double>& inner_tau() const { return inner_tau_; }
  // The node times of z (N+1).
  std::vector<double> node_times(std::span<const double> z) const;

 private:
  void check_size(std::span<const double> z) const;

  std::unique_ptr<nlp::StagedProblem> nlp_;
  NodeLayout layout_;
  std::vector<double> inner_tau_;
  ocp::Horizon horizon_;
  int T_index_;  // index of "T" among the parameters when the horizon is free, else -1
  std::vector<std::string> state_names_, control_names_, parameter_names_;
};

// The builder every kit transcription derives from (see the example above). One Kit builds one
// NLP: construct, build(), discard.
class Kit {
 public:
  // name: the transcription's name, the prefix of its errors; inner_tau: the local times in
  // (0, 1) of the inner state points of an interval (empty for none). Validates the problem and
  // throws std::invalid_argument ("NAME: ...") for an invalid one.
  Kit(std::string name, const ocp::Problem& problem, std::vector<double> inner_tau);
  virtual ~Kit() = default;
  Kit(const Kit&) = delete;
  Kit& operator=(const Kit&) = delete;

  // The NLP, in the order of ocp/transcription.hpp.
  std::unique_ptr<NodeDiscretization> build();

  // The symbols of a term's variant: a node's x, u (with dt; empty at node N) and p, the
  // term's stage parameters s, and the ocp::Stage the term is built on.
  struct TermSymbols {
    std::string family;  // the term's family, for its blocks
    sym::VectorX x, u, p, s;
    ocp::Stage stage;
    sym::VectorX z() const;  // [x, u, p]: the variables of node_vars(k)
  };
  // A cost block integrating a running cost over an interval, and what it reads: the interval's
  // variables (interval_vars) or the node's (node_vars).
  struct RunningCost {
    int block = -1;
    bool over_interval = false;
  };

 protected:
  // The method's rows between nodes, interval by interval (add_interval_instances()).
  virtual void add_interval_rows() = 0;
  // The running cost L of a term, traced on `at` (a node with controls), integrated over that
  // node's interval by the method's quadrature, as a cost block with the term's stage parameters
  // as block parameters.
  virtual RunningCost add_running_cost(const ocp::Term& term, const TermSymbols& at,
                                       const sym::Expr& L) = 0;
  // Whether the rows of add_interval_rows() are F_k(x_k, u_k, p) - x_{k+1} (stage_structure.hpp).
  virtual bool explicit_dynamics() const { return false; }
  // Whether the method steps a model with Model::has_discrete_step() itself (else it is refused).
  virtual bool honours_discrete_step() const { return false; }

  // ---- for the methods ----
  [[noreturn]] void fail(const std::string& why) const;  // std::invalid_argument "NAME: why"
  const std::string& name() const { return name_; }
  const ocp::Problem& problem() const { return problem_; }
  const ocp::Model& model() const { return model_; }
  const ocp::Horizon& horizon() const { return horizon_; }
  const NodeLayout& layout() const { return layout_; }
  const std::vector<double>& inner_tau() const { return inner_tau_; }
  nlp::StagedProblem& nlp() { return *nlp_; }
  int T_index() const { return T_index_; }  // of "T" in p when the horizon is free, else -1

  // h_k as an expression of an interval's u (with dt) and p symbols.
  sym::Expr interval_length(const sym::VectorX& u, const sym::VectorX& p) const;
  // f(x, u) of the model for u the model's controls, or u with dt (its head is taken); checked
  // to have nx entries.
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const;

  // An interval's symbols: z = [x_k, u_k, c_k (inner points, in order), x_{k+1}, p].
  struct IntervalSymbols {
    sym::VectorX x, u, xn, p;
    std::vector<sym::VectorX> inner;
    sym::VectorX z() const;
    // The state points in time order: x_k, the inner points, x_{k+1}.
    std::vector<const sym::VectorX*> points() const;
  };
  // Fresh x_{k+1} ("x_next") and inner-point ("xc0", "xc1", ...) symbols around x, u, p.
  IntervalSymbols interval_symbols(sym::VectorX x, sym::VectorX u, sym::VectorX p) const;
  // Global indices of [x_k, u_k, c_k, x_{k+1}, p] and of [x_k, u_k (k < N), p].
  std::vector<int> interval_vars(int k) const;
  std::vector<int> node_vars(int k) const;
  // One instance of `block` (with `rows` equality rows = 0) per interval, over interval_vars(k).
  void add_interval_instances(int block, int rows);

 private:
  void declare_variables();
  void add_dt_per_action();
  void place_term(const ocp::Term& term);
  struct Traced {
    int block = -1;  // cost and/or rows over node_vars, -1 if none
    RunningCost running;
    std::vector<double> lower, upper;
  };
  Traced trace(const ocp::Term& term, bool with_controls, const std::string& what);
  void apply_boxes();
  void declare_stages();

  std::string name_;
  const ocp::Problem& problem_;
  const ocp::Model& model_;
  ocp::Horizon horizon_;
  std::vector<double> inner_tau_;
  NodeLayout layout_;
  int T_index_ = -1;
  std::unique_ptr<nlp::StagedProblem> nlp_;
  std::vector<double> lb_, ub_, guess_;
  std::vector<std::pair<const ocp::Term*, std::vector<int>>> boxes_;  // a term and its nodes
};

}  // namespace belay::transcriptions
