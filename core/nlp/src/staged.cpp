#include "belay/nlp/staged.hpp"

#include "staged_view.hpp"
#include "workers.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unordered_map>

namespace belay::nlp {

namespace {
bool all_finite(std::span<const double> v) {
  for (double d : v)
    if (!std::isfinite(d)) return false;
  return true;
}
std::uint64_t key(int r, int c) {
  return (static_cast<std::uint64_t>(r) << 32) | static_cast<std::uint32_t>(c);
}
}  // namespace

StagedProblem::StagedProblem(int n_var)
    : n_var_(n_var),
      x_lb_(n_var, -std::numeric_limits<double>::infinity()),
      x_ub_(n_var, std::numeric_limits<double>::infinity()),
      x0_(n_var, 0.0) {
  if (n_var < 0) throw std::invalid_argument("nlp::StagedProblem: negative number of variables");
}

StagedProblem::~StagedProblem() = default;

// The stage view refers to its problem: it follows a move.
StagedProblem::StagedProblem(StagedProblem&& other) noexcept
    : Problem(std::move(other)),
      n_var_(other.n_var_),
      n_con_(other.n_con_),
      finalized_(other.finalized_),
      has_hessian_(other.has_hessian_),
      x_lb_(std::move(other.x_lb_)),
      x_ub_(std::move(other.x_ub_)),
      x0_(std::move(other.x0_)),
      g_lb_(std::move(other.g_lb_)),
      g_ub_(std::move(other.g_ub_)),
      var_blocks_(std::move(other.var_blocks_)),
      blocks_(std::move(other.blocks_)),
      instances_(std::move(other.instances_)),
      jac_(std::move(other.jac_)),
      hess_(std::move(other.hess_)),
      scratch_(std::move(other.scratch_)),
      workers_(std::move(other.workers_)),
      costs_(std::move(other.costs_)),
      stage_decl_(std::move(other.stage_decl_)),
      stage_params_(other.stage_params_),
      explicit_dynamics_(other.explicit_dynamics_),
      view_(std::move(other.view_)),
      view_error_(std::move(other.view_error_)) {
  if (view_) view_->rebind(*this);
}

void StagedProblem::declare_stages(std::vector<StageDeclaration> stages, Range parameters,
                                   bool explicit_dynamics) {
  if (finalized_) throw std::logic_error("nlp::StagedProblem: declare_stages after finalize");
  if (stages.empty()) throw std::invalid_argument("nlp::StagedProblem: no stages declared");
  stage_decl_ = std::move(stages);
  stage_params_ = parameters;
  explicit_dynamics_ = explicit_dynamics;
}

StageStructure* StagedProblem::stage_structure() {
  return view_.get();
}

std::string StagedProblem::stage_structure_error() const {
  return view_ ? std::string() : view_error_;
}

void StagedProblem::set_bounds(int i, double lower, double upper) {
  if (i < 0 || i >= n_var_)
    throw std::out_of_range("nlp::StagedProblem::set_bounds: variable index out of range");
  x_lb_[i] = lower;
  x_ub_[i] = upper;
}
void StagedProblem::set_guess(int i, double value) {
  if (i < 0 || i >= n_var_)
    throw std::out_of_range("nlp::StagedProblem::set_guess: variable index out of range");
  x0_[i] = value;
}
void StagedProblem::add_variable_block(Block block) {
  var_blocks_.push_back(std::move(block));
}

int StagedProblem::add_block(std::string family, const sym::VectorX& z, const sym::VectorX& p,
                             const sym::Expr* cost, const sym::VectorX& g) {
  if (finalized_) throw std::logic_error("nlp::StagedProblem: add_block after finalize");
  Stage s;
  s.family = std::move(family);
  s.nz = static_cast<int>(z.size());
  s.np = static_cast<int>(p.size());
  s.ng = static_cast<int>(g.size());
  s.has_cost = cost != nullptr;
  s.z = sym::SparseExpr(z);
  s.p = sym::SparseExpr(p);
  if (cost) s.cost_expr = sym::SparseExpr(*cost);
  s.g_expr = sym::SparseExpr(g);
  if (!s.has_cost && s.ng == 0)
    throw std::invalid_argument("nlp::StagedProblem: block '" + s.family +
                                "' has neither cost nor rows");
  blocks_.push_back(std::move(s));
  return static_cast<int>(blocks_.size()) - 1;
}

int StagedProblem::add_block(std::string family, const sym::Function& f) {
  if (finalized_) throw std::logic_error("nlp::StagedProblem: add_block after finalize");
  const std::string where =
      "nlp::StagedProblem: block '" + family + "' (Function '" + f.name() + "'): ";
  if (f.n_in() != 2) throw std::invalid_argument(where + "needs two inputs, z and p");
  Stage s;
  s.family = std::move(family);
  s.from_function = true;
  s.fun = f;
  s.nz = f.nnz_in(0);
  s.np = f.nnz_in(1);
  for (int o = 0; o < f.n_out(); ++o) {
    const sym::Sparsity& sp = f.sparsity_out(o);
    if (f.name_out(o) == "cost") {
      if (sp.rows() != 1 || sp.cols() != 1 || !sp.is_dense())
        throw std::invalid_argument(where + "output 'cost' must be a dense 1x1");
      s.has_cost = true;
      s.cost_slot = o;
    } else if (f.name_out(o) == "g") {
      if (sp.cols() != 1 || !sp.is_dense())
        throw std::invalid_argument(where + "output 'g' must be a dense column");
      s.ng = sp.rows();
      s.g_slot = o;
    } else {
      throw std::invalid_argument(where + "unexpected output '" + f.name_out(o) +
                                  "' (only 'cost' and 'g')");
    }
  }
  if (!s.has_cost && s.ng == 0) throw std::invalid_argument(where + "has neither cost nor rows");
  blocks_.push_back(std::move(s));
  return static_cast<int>(blocks_.size()) - 1;
}

int StagedProblem::add_instance(int block, std::vector<int> vars, std::vector<double> params,
                                std::vector<double> g_lb, std::vector<double> g_ub) {
  if (finalized_) throw std::logic_error("nlp::StagedProblem: add_instance after finalize");
  if (block < 0 || block >= n_blocks())
    throw std::out_of_range("nlp::StagedProblem::add_instance: no such block");
  const Stage& s = blocks_[block];
  const std::string where = "nlp::StagedProblem: instance of '" + s.family + "': ";
  if (static_cast<int>(vars.size()) != s.nz)
    throw std::invalid_argument(where + std::to_string(vars.size()) + " variables for " +
                                std::to_string(s.nz));
  if (static_cast<int>(params.size()) != s.np)
    throw std::invalid_argument(where + std::to_string(params.size()) + " parameters for " +
                                std::to_string(s.np));
  if (static_cast<int>(g_lb.size()) != s.ng || static_cast<int>(g_ub.size()) != s.ng)
    throw std::invalid_argument(where + "bounds for " + std::to_string(g_lb.size()) + "/" +
                                std::to_string(g_ub.size()) + " rows, the block has " +
                                std::to_string(s.ng));
  for (int v : vars)
    if (v < 0 || v >= n_var_)
      throw std::out_of_range(where + "variable index " + std::to_string(v) + " out of range");
  for (int r = 0; r < s.ng; ++r)
    if (g_lb[r] > g_ub[r])
      throw std::invalid_argument(where + "row " + std::to_string(r) +
                                  " has lower bound > upper bound");
  Instance in;
  in.block = block;
  in.vars = std::move(vars);
  in.params = std::move(params);
  if (s.ng > 0) {
    in.row0 = n_con_;
    n_con_ += s.ng;
    g_lb_.insert(g_lb_.end(), g_lb.begin(), g_lb.end());
    g_ub_.insert(g_ub_.end(), g_ub.begin(), g_ub.end());
  }
  instances_.push_back(std::move(in));
  return instances_.back().row0;
}

int StagedProblem::append(const StagedProblem& other, int var_offset, const std::string& prefix) {
  if (finalized_) throw std::logic_error("nlp::StagedProblem: append after finalize");
  if (var_offset < 0 || var_offset + other.n_var_ > n_var_)
    throw std::out_of_range("nlp::StagedProblem::append: " + std::to_string(other.n_var_) +
                            " variables at offset " + std::to_string(var_offset) + " of " +
                            std::to_string(n_var_));
  for (int i = 0; i < other.n_var_; ++i) {
    x_lb_[var_offset + i] = other.x_lb_[i];
    x_ub_[var_offset + i] = other.x_ub_[i];
    x0_[var_offset + i] = other.x0_[i];
  }
  for (const Block& b : other.var_blocks_)
    var_blocks_.push_back(Block{prefix + b.name, b.offset + var_offset, b.size});
  const int block0 = n_blocks(), row0 = n_con_;
  for (const Stage& s : other.blocks_) {
    blocks_.push_back(s);
    blocks_.back().family = prefix + s.family;
  }
  for (const Instance& in : other.instances_) {
    Instance copy;
    copy.block = block0 + in.block;
    copy.vars = in.vars;
    for (int& v : copy.vars) v += var_offset;
    copy.params = in.params;
    copy.row0 = in.row0 < 0 ? -1 : row0 + in.row0;
    instances_.push_back(std::move(copy));
  }
  g_lb_.insert(g_lb_.end(), other.g_lb_.begin(), other.g_lb_.end());
  g_ub_.insert(g_ub_.end(), other.g_ub_.begin(), other.g_ub_.end());
  n_con_ += other.n_con_;
  return row0;
}

void StagedProblem::finalize() {
  if (finalized_) throw std::logic_error("nlp::StagedProblem: finalize called twice");
  std::size_t max_out = 1, max_work = 0;
  int max_z = 0;
  for (Stage& s : blocks_) {
    if (s.from_function) {
      finalize_function_block(s);
      for (const sym::Function* f : {&s.grad, &s.jac, &s.hess}) {
        if (f->n_out() == 0) continue;
        max_out = std::max<std::size_t>(max_out, f->nnz_out(0));
        max_work = std::max(max_work, f->n_work());
      }
      max_work = std::max(max_work, s.fun.n_work());
      max_z = std::max(max_z, s.nz);
      continue;
    }
    std::vector<sym::Port> in{{"z", s.z}, {"p", s.p}};
    std::vector<sym::Port> out;
    int cost_out = -1, g_out = -1;
    if (s.has_cost) {
      s.cost = sym::Function(s.family + "_cost", in, {{"cost", s.cost_expr}});
      s.grad = s.cost.gradient(0, 0);
      s.grad_col.resize(s.nz);
      for (int i = 0; i < s.nz; ++i) s.grad_col[i] = i;
      cost_out = static_cast<int>(out.size());
      out.push_back({"cost", s.cost_expr});
    }
    if (s.ng > 0) {
      s.g = sym::Function(s.family + "_g", in, {{"g", s.g_expr}});
      s.jac = s.g.jacobian(0, 0);
      s.jac_row = s.jac.sparsity_out(0).row_of_nz();
      s.jac_col = s.jac.sparsity_out(0).col_of_nz();
      g_out = static_cast<int>(out.size());
      out.push_back({"g", s.g_expr});
    }
    sym::Function both(s.family, in, out);
    s.hess = both.lagrangian_hessian({0}, cost_out, g_out);
    s.hess_row = s.hess.sparsity_out(0).row_of_nz();
    s.hess_col = s.hess.sparsity_out(0).col_of_nz();
    for (const sym::Function* f : {&s.cost, &s.grad, &s.g, &s.jac, &s.hess}) {
      if (f->n_out() == 0) continue;
      max_out = std::max<std::size_t>(max_out, f->nnz_out(0));
      max_work = std::max(max_work, f->n_work());
    }
    max_z = std::max(max_z, s.nz);
  }
  // Global patterns; an entry reached by several instances is one nonzero, summed.
  std::unordered_map<std::uint64_t, int> jac_index, hess_index;
  jac_ = Pattern{n_con_, n_var_, {}, {}};
  hess_ = Pattern{n_var_, n_var_, {}, {}};
  for (const Stage& s : blocks_)
    if (s.from_function && !s.fun.has_hessian()) has_hessian_ = false;
  for (Instance& in : instances_) {
    const Stage& s = blocks_[in.block];
    for (std::size_t k = 0; k < s.jac_row.size(); ++k) {
      const int r = in.row0 + s.jac_row[k], c = in.vars[s.jac_col[k]];
      auto [it, fresh] = jac_index.emplace(key(r, c), jac_.nnz());
      if (fresh) {
        jac_.row.push_back(r);
        jac_.col.push_back(c);
      }
      in.jac_nz.push_back(it->second);
    }
    for (std::size_t k = 0; has_hessian_ && k < s.hess_row.size(); ++k) {
      int r = in.vars[s.hess_row[k]], c = in.vars[s.hess_col[k]];
      if (r == c && s.hess_row[k] != s.hess_col[k]) in.hess_twice.push_back(static_cast<int>(k));
      if (r < c) std::swap(r, c);
      auto [it, fresh] = hess_index.emplace(key(r, c), hess_.nnz());
      if (fresh) {
        hess_.row.push_back(r);
        hess_.col.push_back(c);
      }
      in.hess_nz.push_back(it->second);
    }
  }
  scratch_.assign(1, Scratch{std::vector<double>(max_z, 0.0), std::vector<double>(max_out, 0.0),
                             std::vector<double>(std::max<std::size_t>(max_work, 1), 0.0)});
  costs_.assign(instances_.size(), 0.0);
  finalized_ = true;
  if (!stage_decl_.empty()) {
    std::string why;
    view_ = StagedView::place(*this, why);
    if (!view_) view_error_ = std::move(why);
  }
}

void StagedProblem::finalize_function_block(Stage& s) {
  const int cost_out = s.has_cost ? s.cost_slot : -1, g_out = s.ng > 0 ? s.g_slot : -1;
  auto check = [&](const sym::Function& d, int rows, int cols, const char* what) {
    const sym::Sparsity& sp = d.sparsity_out(0);
    if (d.n_out() < 1 || sp.rows() != rows || sp.cols() != cols)
      throw std::invalid_argument("nlp::StagedProblem: block '" + s.family + "': the " + what +
                                  " of Function '" + s.fun.name() + "' has the wrong shape");
  };
  if (s.has_cost) {
    s.cost = s.fun;
    s.grad = s.fun.jacobian(cost_out, 0);
    check(s.grad, 1, s.nz, "cost gradient");
    s.grad_col = s.grad.sparsity_out(0).col_of_nz();
  }
  if (s.ng > 0) {
    s.g = s.fun;
    s.jac = s.fun.jacobian(g_out, 0);
    check(s.jac, s.ng, s.nz, "Jacobian");
    s.jac_row = s.jac.sparsity_out(0).row_of_nz();
    s.jac_col = s.jac.sparsity_out(0).col_of_nz();
  }
  if (s.fun.has_hessian()) {
    s.hess = s.fun.lagrangian_hessian({0}, cost_out, g_out);
    check(s.hess, s.nz, s.nz, "Lagrangian Hessian");
    s.hess_row = s.hess.sparsity_out(0).row_of_nz();
    s.hess_col = s.hess.sparsity_out(0).col_of_nz();
  }
}

void StagedProblem::check_finalized(const char* what) const {
  if (!finalized_)
    throw std::logic_error(std::string("nlp::StagedProblem::") + what + " before finalize()");
}

std::vector<StagedProblem::Family> StagedProblem::families() const {
  std::vector<Family> fams;
  auto find = [&](const std::string& name) -> Family& {
    for (auto& f : fams)
      if (f.name == name) return f;
    fams.push_back(Family{name, 0, 0});
    return fams.back();
  };
  for (const Instance& in : instances_) {
    const Stage& s = blocks_[in.block];
    Family& f = find(s.family);
    f.rows += s.ng;
    f.cost_instances += s.has_cost ? 1 : 0;
  }
  return fams;
}

std::vector<Block> StagedProblem::constraint_blocks() const {
  std::vector<Block> out;
  for (const Instance& in : instances_) {
    const Stage& s = blocks_[in.block];
    if (s.ng == 0) continue;
    if (!out.empty() && out.back().name == s.family &&
        out.back().offset + out.back().size == in.row0)
      out.back().size += s.ng;
    else
      out.push_back(Block{s.family, in.row0, s.ng});
  }
  return out;
}

void StagedProblem::bounds(std::span<double> x_lb, std::span<double> x_ub, std::span<double> g_lb,
                           std::span<double> g_ub) const {
  std::copy(x_lb_.begin(), x_lb_.end(), x_lb.begin());
  std::copy(x_ub_.begin(), x_ub_.end(), x_ub.begin());
  std::copy(g_lb_.begin(), g_lb_.end(), g_lb.begin());
  std::copy(g_ub_.begin(), g_ub_.end(), g_ub.begin());
}

void StagedProblem::initial_guess(std::span<double> x0) const {
  std::copy(x0_.begin(), x0_.end(), x0.begin());
}

StagedProblem::NativeReport StagedProblem::compile_native(const sym::Function::JitOptions& options,
                                                          int jobs) {
  check_finalized("compile_native");
  const auto start = std::chrono::steady_clock::now();
  // What to compile: a Function block's cost and rows are its one Function (compiled once).
  struct Task {
    Stage* block;
    sym::Function* target;
    sym::Function native;
  };
  std::vector<Task> todo;
  for (Stage& s : blocks_) {
    std::vector<sym::Function*> fs{&s.grad, &s.jac, &s.hess};
    if (s.from_function)
      fs.push_back(&s.fun);
    else
      fs.insert(fs.end(), {&s.cost, &s.g});
    for (sym::Function* f : fs)
      if (f->n_out() > 0 && !f->is_numeric() && !f->is_native()) todo.push_back({&s, f, {}});
  }
  std::atomic<std::size_t> next{0};
  std::mutex failed_mutex;
  std::string failed;
  auto work = [&] {
    for (std::size_t i = next++; i < todo.size(); i = next++) {
      try {
        todo[i].native = todo[i].target->jit(options);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(failed_mutex);
        if (failed.empty())
          failed = "nlp::StagedProblem: native code for block '" + todo[i].block->family +
                   "': " + e.what();
        next = todo.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::clamp(jobs, 1, 64); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (!failed.empty()) throw std::runtime_error(failed);
  NativeReport report;
  for (Task& j : todo) {
    report.instructions += j.target->n_instructions();
    *j.target = std::move(j.native);
    ++report.functions;
  }
  for (Stage& s : blocks_)
    if (s.from_function) {
      if (s.has_cost) s.cost = s.fun;
      if (s.ng > 0) s.g = s.fun;
    }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

bool StagedProblem::is_native() const {
  for (const Stage& s : blocks_)
    for (const sym::Function* f : {&s.cost, &s.grad, &s.g, &s.jac, &s.hess, &s.fun})
      if (f->n_out() > 0 && f->is_native()) return true;
  return false;
}

int StagedProblem::set_threads(int n) {
  check_finalized("set_threads");
  n = std::clamp(n, 1, 64);
  if (n == n_threads()) return n;
  workers_.reset();
  scratch_.resize(static_cast<std::size_t>(n), scratch_.front());
  if (n > 1) workers_ = std::make_unique<detail::Workers>(n);
  return n;
}

namespace {
std::atomic<double> parallel_threshold_seconds{2e-4};
}

void StagedProblem::set_parallel_threshold(double seconds) {
  if (!(seconds >= 0))
    throw std::invalid_argument("StagedProblem::set_parallel_threshold: " +
                                std::to_string(seconds) + " s is not a duration (>= 0)");
  parallel_threshold_seconds = seconds;
}

double StagedProblem::parallel_threshold() {
  return parallel_threshold_seconds;
}

namespace {
constexpr int chunks_per_thread = 4;
}  // namespace

void StagedProblem::parallel(Job job, int n, detail::FnRef<int, int, int> f) {
  static_assert(static_cast<int>(Job::count) <= detail::Workers::max_jobs);
  const int t_n = n_threads();
  if (t_n == 1 || n < 2 * t_n) {
    f(0, 0, n);
    return;
  }
  const int j = static_cast<int>(job);
  const double threshold = parallel_threshold();
  if (threshold > 0 && !workers_->pays(j)) {
    const auto t0 = std::chrono::steady_clock::now();
    f(0, 0, n);
    workers_->ran_serially(
        j, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), threshold);
    return;
  }
  // Chunks taken in turn: the instances (and stages) differ in cost, and a split by count left
  // the jump's worker a third of the work where it should have half. Each instance's arithmetic
  // is the same on any thread, and each caller keeps its sums in instance order.
  const int chunks = chunks_per_thread * t_n;
  std::atomic<int> next{0};
  workers_->run([&](int t) {
    for (int c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
      f(t, static_cast<int>(static_cast<long>(n) * c / chunks),
        static_cast<int>(static_cast<long>(n) * (c + 1) / chunks));
  });
}

const double* StagedProblem::eval_instance(const Instance& in, Part part, std::span<const double> x,
                                           Scratch& sc, double* dst, double sigma,
                                           const double* lambda) const {
  const Stage& s = blocks_[in.block];
  if (dst == nullptr) dst = sc.out.data();
  for (std::size_t i = 0; i < in.vars.size(); ++i) sc.z[i] = x[in.vars[i]];
  const double* args[4] = {sc.z.data(), in.params.data(), nullptr, nullptr};
  double* res[2] = {nullptr, nullptr};
  switch (part) {
    case Part::cost:
      res[s.cost_slot] = dst;
      s.cost.eval(args, res, sc.work.data());
      break;
    case Part::rows:
      res[s.g_slot] = dst;
      s.g.eval(args, res, sc.work.data());
      break;
    case Part::gradient:
    case Part::jacobian:
      res[0] = dst;
      (part == Part::gradient ? s.grad : s.jac).eval(args, res, sc.work.data());
      break;
    case Part::hessian: {
      int k = 2;
      if (s.has_cost) args[k++] = &sigma;
      if (s.ng > 0) args[k++] = lambda;
      res[0] = dst;
      s.hess.eval(args, res, sc.work.data());
      break;
    }
  }
  return dst;
}

bool StagedProblem::eval_f(std::span<const double> x, double& f) {
  check_finalized("eval_f");
  parallel(Job::f, n_instances(), [&](int t, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Instance& in = instances_[static_cast<std::size_t>(i)];
      if (blocks_[in.block].has_cost)
        costs_[static_cast<std::size_t>(i)] = *eval_instance(in, Part::cost, x, scratch_[t]);
    }
  });
  f = 0;  // summed in instance order whatever the threads
  for (std::size_t i = 0; i < instances_.size(); ++i)
    if (blocks_[instances_[i].block].has_cost) f += costs_[i];
  return std::isfinite(f);
}

bool StagedProblem::eval_grad_f(std::span<const double> x, std::span<double> grad) {
  check_finalized("eval_grad_f");
  std::fill(grad.begin(), grad.end(), 0.0);
  for (const Instance& in : instances_) {
    const Stage& s = blocks_[in.block];
    if (!s.has_cost) continue;
    const double* v = eval_instance(in, Part::gradient, x, scratch_[0]);
    for (std::size_t i = 0; i < s.grad_col.size(); ++i) grad[in.vars[s.grad_col[i]]] += v[i];
  }
  return all_finite(grad);
}

bool StagedProblem::eval_g(std::span<const double> x, std::span<double> g) {
  check_finalized("eval_g");
  parallel(Job::g, n_instances(), [&](int t, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Instance& in = instances_[static_cast<std::size_t>(i)];
      if (blocks_[in.block].ng > 0)
        eval_instance(in, Part::rows, x, scratch_[t], g.data() + in.row0);
    }
  });
  return all_finite(g);
}

bool StagedProblem::eval_jac_g(std::span<const double> x, std::span<double> values) {
  check_finalized("eval_jac_g");
  std::fill(values.begin(), values.end(), 0.0);
  // Each Jacobian nonzero belongs to one instance (its row's), so the ranges write apart.
  parallel(Job::jac_g, n_instances(), [&](int t, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Instance& in = instances_[static_cast<std::size_t>(i)];
      if (blocks_[in.block].ng == 0) continue;
      const double* v = eval_instance(in, Part::jacobian, x, scratch_[t]);
      for (std::size_t k = 0; k < in.jac_nz.size(); ++k) values[in.jac_nz[k]] += v[k];
    }
  });
  return all_finite(values);
}

bool StagedProblem::eval_hessian(std::span<const double> x, double sigma,
                                 std::span<const double> lambda, std::span<double> values) {
  check_finalized("eval_hessian");
  if (!has_hessian_) return false;
  std::fill(values.begin(), values.end(), 0.0);
  for (const Instance& in : instances_) {
    if (in.hess_nz.empty()) continue;
    const double* v = eval_instance(in, Part::hessian, x, scratch_[0], nullptr, sigma,
                                    in.row0 >= 0 ? lambda.data() + in.row0 : nullptr);
    for (std::size_t j = 0; j < in.hess_nz.size(); ++j) values[in.hess_nz[j]] += v[j];
    for (int j : in.hess_twice) values[in.hess_nz[j]] += v[j];
  }
  return all_finite(values);
}

}  // namespace belay::nlp
