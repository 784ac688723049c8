#include "belay/sym/function.hpp"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "derivative.hpp"
#include "function_impl.hpp"
#include "graph.hpp"

namespace belay::sym {

using detail::Node;

// ---- SparseExpr ----
SparseExpr::SparseExpr(Sparsity sp, std::vector<Expr> nz)
    : sparsity(std::move(sp)), nonzeros(std::move(nz)) {
  if (static_cast<int>(nonzeros.size()) != sparsity.nnz())
    throw std::invalid_argument("sym::SparseExpr: " + std::to_string(nonzeros.size()) +
                                " nonzeros for a pattern with " + std::to_string(sparsity.nnz()));
}
SparseExpr::SparseExpr(const MatrixX& m)
    : sparsity(Sparsity::dense(static_cast<int>(m.rows()), static_cast<int>(m.cols()))),
      nonzeros(m.data(), m.data() + m.size()) {}
SparseExpr::SparseExpr(const Expr& scalar) : sparsity(Sparsity::dense(1, 1)), nonzeros{scalar} {}

MatrixX SparseExpr::dense() const {
  MatrixX m = MatrixX::Constant(rows(), cols(), Expr());
  auto cols_of = sparsity.col_of_nz();
  for (int k = 0; k < nnz(); ++k) m(sparsity.row()[k], cols_of[k]) = nonzeros[k];
  return m;
}

namespace {

void check_port_names(const std::string& where, const char* kind, const std::vector<Port>& ports) {
  for (std::size_t i = 0; i < ports.size(); ++i) {
    if (ports[i].name.empty())
      throw std::invalid_argument(where + ": " + kind + " " + std::to_string(i) + " has no name");
    for (std::size_t j = 0; j < i; ++j)
      if (ports[j].name == ports[i].name)
        throw std::invalid_argument(where + ": two " + kind + "s are named '" + ports[i].name +
                                    "'");
  }
}

std::string known(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

// Linear (column-major) index of each nonzero of a pattern.
std::vector<long> linear_index(const Sparsity& sp) {
  std::vector<long> li(sp.nnz());
  auto c = sp.col_of_nz();
  for (int k = 0; k < sp.nnz(); ++k) li[k] = static_cast<long>(c[k]) * sp.rows() + sp.row()[k];
  return li;
}

int to_int(long v, const std::string& where) {
  if (v > std::numeric_limits<int>::max())
    throw std::length_error(where + ": dimension exceeds int range");
  return static_cast<int>(v);
}

// A sparse matrix of shape rows x cols whose pattern is the given (r, c) set,
// filled from entries (r, c, e) that must lie in the pattern (others are 0).
SparseExpr assemble(int rows, int cols, const std::vector<int>& pr, const std::vector<int>& pc,
                    const std::vector<detail::Entry>& entries) {
  Sparsity sp = Sparsity::from_triplets(rows, cols, pr, pc);
  std::vector<Expr> nz(sp.nnz());
  for (const auto& e : entries) {
    int k = sp.find(e.row, e.col);
    if (k < 0)
      throw std::logic_error(
          "sym: derivative entry outside its structural pattern (internal error)");
    nz[k] = e.value;
  }
  return SparseExpr(std::move(sp), std::move(nz));
}

}  // namespace

Function::Function() : impl_(std::make_shared<Impl>()) {}

Function::Function(std::string name, std::vector<Port> inputs, std::vector<Port> outputs) {
  auto impl = std::make_shared<Impl>();
  impl->name = std::move(name);
  const std::string where = impl->where();
  check_port_names(where, "input", inputs);
  check_port_names(where, "output", outputs);

  // Inputs: distinct pure symbols.
  detail::NodeMap owner(64);  // symbol -> input port
  std::unordered_map<const Node*, int> elem;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!inputs[i].value.sparsity.is_dense())
      throw std::invalid_argument(where + ": input '" + inputs[i].name +
                                  "' is sparse; inputs must be dense");
    const auto& nz = inputs[i].value.nonzeros;
    for (std::size_t j = 0; j < nz.size(); ++j) {
      Node* s = nz[j].node();
      if (s->op != Op::Symbol)
        throw std::invalid_argument(where + ": input '" + inputs[i].name + "' entry " +
                                    std::to_string(j) + " ('" + nz[j].str() +
                                    "') is not a pure symbol");
      int prev = owner.insert(s, static_cast<int>(i));
      if (prev != static_cast<int>(i) || elem.count(s))
        throw std::invalid_argument(where + ": symbol '" + *s->name + "' is duplicated (input '" +
                                    inputs[prev].name + "' and input '" + inputs[i].name + "')");
      elem[s] = static_cast<int>(j);
    }
  }
  // Outputs: no free symbols.
  std::vector<std::vector<Node*>> in_nodes, out_nodes;
  std::vector<Node*> roots;
  for (const auto& o : outputs) {
    out_nodes.emplace_back();
    for (const Expr& e : o.value.nonzeros) {
      out_nodes.back().push_back(e.node());
      roots.push_back(e.node());
    }
  }
  detail::Topo topo = detail::topo_sort(roots);
  for (Node* v : topo.order) {
    if (v->op == Op::Symbol && owner.get(v) < 0) {
      std::string port;
      for (std::size_t i = 0; i < outputs.size() && port.empty(); ++i) {
        detail::Topo t = detail::topo_sort(out_nodes[i]);
        if (t.index.get(v) >= 0) port = outputs[i].name;
      }
      throw std::invalid_argument(where + ": output '" + port + "' depends on the free symbol '" +
                                  *v->name + "', which is not an input");
    }
  }
  for (const auto& p : inputs) {
    in_nodes.emplace_back();
    for (const Expr& e : p.value.nonzeros) in_nodes.back().push_back(e.node());
  }
  impl->prog = detail::compile(in_nodes, out_nodes);
  for (auto& p : inputs) {
    impl->in_names.push_back(p.name);
    impl->in.push_back(std::move(p.value));
  }
  for (auto& p : outputs) {
    impl->out_names.push_back(p.name);
    impl->out.push_back(std::move(p.value));
  }
  impl_ = std::move(impl);
}

Function::Function(std::string name, std::vector<NumericPort> inputs,
                   std::vector<NumericPort> outputs, std::shared_ptr<const NumericFunction> impl) {
  auto f = std::make_shared<Impl>();
  f->name = std::move(name);
  const std::string where = f->where();
  if (!impl) throw std::invalid_argument(where + ": no numeric implementation");
  // The port checks of the symbolic constructor, on placeholder expressions.
  auto ports = [](std::vector<NumericPort>& in) {
    std::vector<Port> p;
    for (auto& n : in)
      p.push_back({n.name, SparseExpr(n.sparsity, std::vector<Expr>(n.sparsity.nnz()))});
    return p;
  };
  std::vector<Port> in = ports(inputs), out = ports(outputs);
  check_port_names(where, "input", in);
  check_port_names(where, "output", out);
  for (auto& p : in) {
    if (!p.value.sparsity.is_dense())
      throw std::invalid_argument(where + ": input '" + p.name +
                                  "' is sparse; inputs must be dense");
    f->in_names.push_back(p.name);
    f->in.push_back(std::move(p.value));
  }
  for (auto& p : out) {
    f->out_names.push_back(p.name);
    f->out.push_back(std::move(p.value));
  }
  f->numeric = std::move(impl);
  impl_ = std::move(f);
}

bool Function::is_numeric() const {
  return impl_->numeric != nullptr;
}
bool Function::has_hessian() const {
  return !impl_->numeric || impl_->numeric->has_hessian();
}

const std::string& Function::name() const {
  return impl_->name;
}
int Function::n_in() const {
  return static_cast<int>(impl_->in.size());
}
int Function::n_out() const {
  return static_cast<int>(impl_->out.size());
}

namespace {
void check_index(const std::string& where, const char* kind, int i, int n) {
  if (i < 0 || i >= n)
    throw std::out_of_range(where + ": " + kind + " index " + std::to_string(i) +
                            " out of range (it has " + std::to_string(n) + ")");
}
}  // namespace

const std::string& Function::name_in(int i) const {
  check_index(impl_->where(), "input", i, n_in());
  return impl_->in_names[i];
}
const std::string& Function::name_out(int i) const {
  check_index(impl_->where(), "output", i, n_out());
  return impl_->out_names[i];
}
int Function::index_in(std::string_view name) const {
  for (int i = 0; i < n_in(); ++i)
    if (impl_->in_names[i] == name) return i;
  throw std::out_of_range(impl_->where() + ": no input named '" + std::string(name) +
                          "'; inputs are: " + known(impl_->in_names));
}
int Function::index_out(std::string_view name) const {
  for (int i = 0; i < n_out(); ++i)
    if (impl_->out_names[i] == name) return i;
  throw std::out_of_range(impl_->where() + ": no output named '" + std::string(name) +
                          "'; outputs are: " + known(impl_->out_names));
}
const Sparsity& Function::sparsity_in(int i) const {
  check_index(impl_->where(), "input", i, n_in());
  return impl_->in[i].sparsity;
}
const Sparsity& Function::sparsity_out(int i) const {
  check_index(impl_->where(), "output", i, n_out());
  return impl_->out[i].sparsity;
}
const SparseExpr& Function::expr_in(int i) const {
  impl_->need_symbolic("expr_in");
  check_index(impl_->where(), "input", i, n_in());
  return impl_->in[i];
}
const SparseExpr& Function::expr_out(int i) const {
  impl_->need_symbolic("expr_out");
  check_index(impl_->where(), "output", i, n_out());
  return impl_->out[i];
}

Sparsity Function::jac_sparsity(int out, int in) const {
  check_index(impl_->where(), "output", out, n_out());
  check_index(impl_->where(), "input", in, n_in());
  if (impl_->numeric) return impl_->numeric->jacobian(out, in).sparsity_out(0);
  std::vector<int> r, c;
  detail::dependency_pattern(impl_->out_nodes(out), impl_->in_nodes(in), r, c);
  return Sparsity::from_triplets(nnz_out(out), nnz_in(in), r, c);
}

// ---- evaluation ----
std::size_t Function::n_work() const {
  return impl_->numeric ? impl_->numeric->n_work() : impl_->prog.n_work;
}
Function::Workspace Function::workspace() const {
  return Workspace{std::vector<double>(n_work(), 0.0)};
}

void Function::eval(const double* const* in, double* const* out, double* work) const noexcept {
  if (impl_->native) {
    impl_->native(in, out, work);
  } else if (impl_->numeric) {
    impl_->numeric->eval(in, out, work);
  } else {
    detail::run(impl_->prog, in, out, work);
  }
}

void Function::eval(std::span<const std::span<const double>> in,
                    std::span<const std::span<double>> out, Workspace& ws) const {
  const std::string& w = impl_->name;
  if (static_cast<int>(in.size()) != n_in())
    throw std::invalid_argument("sym::Function '" + w + "': " + std::to_string(in.size()) +
                                " input buffers given, " + std::to_string(n_in()) + " expected");
  if (static_cast<int>(out.size()) != n_out())
    throw std::invalid_argument("sym::Function '" + w + "': " + std::to_string(out.size()) +
                                " output buffers given, " + std::to_string(n_out()) + " expected");
  constexpr int kMaxPorts = 32;
  const double* in_p[kMaxPorts];
  double* out_p[kMaxPorts];
  std::vector<const double*> in_heap;
  std::vector<double*> out_heap;
  const double** ip = in_p;
  double** op = out_p;
  if (n_in() > kMaxPorts) ip = (in_heap.resize(n_in()), in_heap.data());
  if (n_out() > kMaxPorts) op = (out_heap.resize(n_out()), out_heap.data());
  for (int i = 0; i < n_in(); ++i) {
    if (!in[i].empty() && static_cast<int>(in[i].size()) != nnz_in(i))
      throw std::invalid_argument("sym::Function '" + w + "': input '" + impl_->in_names[i] +
                                  "' has " + std::to_string(in[i].size()) + " entries, expected " +
                                  std::to_string(nnz_in(i)));
    ip[i] = in[i].empty() ? nullptr : in[i].data();
  }
  for (int i = 0; i < n_out(); ++i) {
    if (!out[i].empty() && static_cast<int>(out[i].size()) != nnz_out(i))
      throw std::invalid_argument("sym::Function '" + w + "': output '" + impl_->out_names[i] +
                                  "' has " + std::to_string(out[i].size()) + " entries, expected " +
                                  std::to_string(nnz_out(i)));
    op[i] = out[i].empty() ? nullptr : out[i].data();
  }
  if (ws.work.size() < n_work()) ws.work.resize(n_work());
  eval(ip, op, ws.work.data());
}

std::vector<std::vector<double>> Function::operator()(
    const std::vector<std::vector<double>>& in) const {
  std::vector<std::span<const double>> ins(in.begin(), in.end());
  std::vector<std::vector<double>> res(n_out());
  std::vector<std::span<double>> outs;
  for (int i = 0; i < n_out(); ++i) {
    res[i].assign(nnz_out(i), 0.0);
    outs.emplace_back(res[i]);
  }
  Workspace ws = workspace();
  eval(ins, outs, ws);
  return res;
}

// ---- derivatives ----
namespace {
std::vector<Port> ports_of(const Function::Impl& f) {
  std::vector<Port> p;
  for (std::size_t i = 0; i < f.in.size(); ++i) p.push_back({f.in_names[i], f.in[i]});
  return p;
}
}  // namespace

Function Function::jacobian(int out, int in) const {
  check_index(impl_->where(), "output", out, n_out());
  check_index(impl_->where(), "input", in, n_in());
  if (impl_->numeric) return impl_->numeric->jacobian(out, in);
  SparseExpr j = sym::jacobian(impl_->out[out], impl_->in[in]);
  return Function("jac_" + impl_->name + "_" + impl_->out_names[out] + "_" + impl_->in_names[in],
                  ports_of(*impl_),
                  {{"jac_" + impl_->out_names[out] + "_" + impl_->in_names[in], std::move(j)}});
}

Function Function::jacobian(std::string_view out, std::string_view in) const {
  return jacobian(index_out(out), index_in(in));
}

Function Function::gradient(int out, int in) const {
  impl_->need_symbolic("gradient (use jacobian)");
  check_index(impl_->where(), "output", out, n_out());
  check_index(impl_->where(), "input", in, n_in());
  const SparseExpr& f = impl_->out[out];
  if (f.sparsity.numel() != 1)
    throw std::invalid_argument(impl_->where() + ": gradient of output '" + impl_->out_names[out] +
                                "' needs a scalar, it is " + std::to_string(f.rows()) + "x" +
                                std::to_string(f.cols()));
  Expr fs = f.nnz() ? f.nonzeros[0] : Expr();
  std::vector<Expr> g = detail::gradient(fs, impl_->in_nodes(in));
  const Sparsity& sp = impl_->in[in].sparsity;
  auto li = linear_index(sp);
  VectorX dense = VectorX::Constant(to_int(sp.numel(), impl_->where()), Expr());
  for (std::size_t k = 0; k < g.size(); ++k) dense[li[k]] = g[k];
  return Function(
      "grad_" + impl_->name + "_" + impl_->out_names[out] + "_" + impl_->in_names[in],
      ports_of(*impl_),
      {{"grad_" + impl_->out_names[out] + "_" + impl_->in_names[in], SparseExpr(dense)}});
}

namespace {
// Lower triangle of the Hessian of the scalar L with respect to the symbols x.
SparseExpr lower_hessian(const Expr& L, const std::vector<Node*>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<Expr> g = detail::gradient(L, x);
  std::vector<Node*> gn;
  for (const Expr& e : g) gn.push_back(e.node());
  std::vector<int> r, c;
  detail::dependency_pattern(gn, x, r, c);
  std::vector<int> lr, lc;  // symmetric pattern, lower part
  for (std::size_t k = 0; k < r.size(); ++k) {
    lr.push_back(std::max(r[k], c[k]));
    lc.push_back(std::min(r[k], c[k]));
  }
  // Only the lower entries are compiled later, so upper ones cost nothing at run time.
  std::vector<detail::Entry> all = detail::jacobian_entries(g, x), lower;
  for (auto& e : all)
    if (e.row >= e.col) lower.push_back(std::move(e));
  return assemble(n, n, lr, lc, lower);
}
}  // namespace

Function Function::hessian(int out, int in) const {
  impl_->need_symbolic("hessian (use lagrangian_hessian)");
  check_index(impl_->where(), "output", out, n_out());
  check_index(impl_->where(), "input", in, n_in());
  const SparseExpr& f = impl_->out[out];
  if (f.sparsity.numel() != 1)
    throw std::invalid_argument(impl_->where() + ": hessian of output '" + impl_->out_names[out] +
                                "' needs a scalar, it is " + std::to_string(f.rows()) + "x" +
                                std::to_string(f.cols()));
  Expr fs = f.nnz() ? f.nonzeros[0] : Expr();
  std::string tag = impl_->out_names[out] + "_" + impl_->in_names[in];
  return Function("hess_" + impl_->name + "_" + tag, ports_of(*impl_),
                  {{"hess_" + tag, lower_hessian(fs, impl_->in_nodes(in))}});
}

Function Function::lagrangian_hessian(const std::vector<int>& wrt, int objective,
                                      int constraints) const {
  const std::string where = impl_->where() + " lagrangian_hessian";
  if (wrt.empty())
    throw std::invalid_argument(where + ": no inputs to differentiate with respect to");
  if (impl_->numeric) {
    if (!impl_->numeric->has_hessian())
      throw std::logic_error(where + ": this numeric Function provides first derivatives only");
    for (int i : wrt) check_index(where, "input", i, n_in());
    if (objective >= 0) check_index(where, "output", objective, n_out());
    if (constraints >= 0) check_index(where, "output", constraints, n_out());
    return impl_->numeric->lagrangian_hessian(wrt, objective, constraints);
  }
  std::vector<Node*> x;
  for (int i : wrt) {
    check_index(where, "input", i, n_in());
    auto xi = impl_->in_nodes(i);
    x.insert(x.end(), xi.begin(), xi.end());
  }
  detail::check_symbols(x, where + " (repeated input in wrt?)");
  std::vector<Port> ports = ports_of(*impl_);
  for (const auto& p : ports)
    if (p.name == "sigma" || p.name == "lambda")
      throw std::invalid_argument(where + ": input name '" + p.name +
                                  "' is reserved for the multipliers");
  Expr L;
  if (objective >= 0) {
    check_index(where, "output", objective, n_out());
    const SparseExpr& f = impl_->out[objective];
    if (f.sparsity.numel() != 1)
      throw std::invalid_argument(where + ": objective output '" + impl_->out_names[objective] +
                                  "' is not a scalar");
    Expr sigma = Expr::symbol("sigma");
    if (f.nnz()) L = sigma * f.nonzeros[0];
    ports.push_back({"sigma", SparseExpr(sigma)});
  }
  if (constraints >= 0) {
    check_index(where, "output", constraints, n_out());
    const SparseExpr& g = impl_->out[constraints];
    VectorX lambda = symbols("lambda", g.nnz());
    for (int k = 0; k < g.nnz(); ++k) L = L + lambda[k] * g.nonzeros[k];
    ports.push_back({"lambda", SparseExpr(lambda)});
  }
  return Function(impl_->name + "_hess_lag", std::move(ports), {{"hess_lag", lower_hessian(L, x)}});
}

// ---- introspection ----
std::size_t Function::n_instructions() const {
  return impl_->prog.code.size();
}
std::size_t Function::n_nodes() const {
  return impl_->prog.n_ops;
}

std::string Function::dump(bool instructions) const {
  std::ostringstream os;
  os.precision(17);
  const Impl& f = *impl_;
  os << "Function " << f.name << "\n";
  for (std::size_t i = 0; i < f.in.size(); ++i)
    os << "  input  " << i << " " << f.in_names[i] << ": " << f.in[i].rows() << "x"
       << f.in[i].cols() << ", nnz " << f.in[i].nnz() << "\n";
  for (std::size_t i = 0; i < f.out.size(); ++i)
    os << "  output " << i << " " << f.out_names[i] << ": " << f.out[i].rows() << "x"
       << f.out[i].cols() << ", nnz " << f.out[i].nnz() << "\n";
  if (f.numeric) {
    os << "  numeric (" << (f.numeric->has_hessian() ? "with" : "without")
       << " Lagrangian Hessian), work " << f.numeric->n_work() << " doubles\n";
    return os.str();
  }
  os << "  instructions " << f.prog.code.size() << " (operations " << f.prog.n_ops << "), work "
     << f.prog.n_work << " doubles (" << f.prog.consts.size() << " constants)\n";
  if (!instructions) return os.str();
  for (const auto& I : f.prog.code) {
    os << "    ";
    if (I.code == detail::kStore) {
      os << f.out_names[I.a] << "[" << I.b << "] = w" << I.c << "\n";
      continue;
    }
    if (I.code == detail::kMulAdd || I.code == detail::kMulSub || I.code == detail::kSubMul) {
      const char* form = I.code == detail::kMulAdd   ? "w%u = w%u*w%u + w%u"
                         : I.code == detail::kMulSub ? "w%u = w%u*w%u - w%u"
                                                     : "w%u = w%u - w%u*w%u";
      char buf[96];
      if (I.code == detail::kSubMul)
        std::snprintf(buf, sizeof buf, form, I.d, I.c, I.a, I.b);
      else
        std::snprintf(buf, sizeof buf, form, I.d, I.a, I.b, I.c);
      os << buf << "\n";
      continue;
    }
    Op op = static_cast<Op>(I.code);
    os << "w" << I.d << " = ";
    if (op == Op::Symbol) {
      os << f.in_names[I.a] << "[" << I.b << "]";
    } else if (op == Op::Const) {
      os << f.prog.consts[I.a];
    } else {
      os << op_name(op) << "(";
      const std::uint32_t r[3] = {I.a, I.b, I.c};
      for (int i = 0; i < arity(op); ++i) os << (i ? ", w" : "w") << r[i];
      os << ")";
    }
    os << "\n";
  }
  return os.str();
}

std::vector<SparseExpr> Function::call(const std::vector<SparseExpr>& args) const {
  impl_->need_symbolic("call");
  if (static_cast<int>(args.size()) != n_in())
    throw std::invalid_argument(impl_->where() + ": call with " + std::to_string(args.size()) +
                                " arguments, " + std::to_string(n_in()) + " expected");
  std::vector<Expr> from, to;
  for (int i = 0; i < n_in(); ++i) {
    const SparseExpr& a = args[i];
    if (a.rows() != impl_->in[i].rows() || a.cols() != impl_->in[i].cols())
      throw std::invalid_argument(
          impl_->where() + ": argument for input '" + impl_->in_names[i] + "' is " +
          std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + ", expected " +
          std::to_string(impl_->in[i].rows()) + "x" + std::to_string(impl_->in[i].cols()));
    MatrixX ad = a.dense();
    const Sparsity& sp = impl_->in[i].sparsity;
    auto cols = sp.col_of_nz();
    for (int k = 0; k < sp.nnz(); ++k) {
      from.push_back(impl_->in[i].nonzeros[k]);
      to.push_back(ad(sp.row()[k], cols[k]));
    }
  }
  std::vector<SparseExpr> res;
  for (const auto& o : impl_->out) res.emplace_back(o.sparsity, substitute(o.nonzeros, from, to));
  return res;
}

// ---- free functions ----
SparseExpr jacobian(const SparseExpr& f, const SparseExpr& x) {
  std::vector<Node*> xn;
  for (const Expr& e : x.nonzeros) xn.push_back(e.node());
  detail::check_symbols(xn, "sym::jacobian");
  std::vector<Node*> fn;
  for (const Expr& e : f.nonzeros) fn.push_back(e.node());
  std::vector<int> r, c;
  detail::dependency_pattern(fn, xn, r, c);
  auto lf = linear_index(f.sparsity), lx = linear_index(x.sparsity);
  for (auto& v : r) v = static_cast<int>(lf[v]);
  for (auto& v : c) v = static_cast<int>(lx[v]);
  std::vector<detail::Entry> e = detail::jacobian_entries(f.nonzeros, xn);
  for (auto& en : e) {
    en.row = static_cast<int>(lf[en.row]);
    en.col = static_cast<int>(lx[en.col]);
  }
  return assemble(to_int(f.sparsity.numel(), "sym::jacobian"),
                  to_int(x.sparsity.numel(), "sym::jacobian"), r, c, e);
}

VectorX gradient(const Expr& f, const SparseExpr& x) {
  std::vector<Node*> xn;
  for (const Expr& e : x.nonzeros) xn.push_back(e.node());
  detail::check_symbols(xn, "sym::gradient");
  std::vector<Expr> g = detail::gradient(f, xn);
  VectorX v(static_cast<Eigen::Index>(g.size()));
  for (std::size_t k = 0; k < g.size(); ++k) v[static_cast<Eigen::Index>(k)] = g[k];
  return v;
}

std::vector<Expr> substitute(const std::vector<Expr>& ex, const std::vector<Expr>& from,
                             const std::vector<Expr>& to) {
  if (from.size() != to.size())
    throw std::invalid_argument("sym::substitute: from and to differ in length");
  std::vector<Node*> fn;
  for (const Expr& e : from) fn.push_back(e.node());
  detail::check_symbols(fn, "sym::substitute");
  std::vector<Node*> roots;
  for (const Expr& e : ex) roots.push_back(e.node());
  detail::Topo topo = detail::topo_sort(roots);
  detail::NodeMap repl(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) repl.insert(fn[k], static_cast<int>(k));
  std::vector<Expr> val(topo.order.size());
  for (std::size_t t = 0; t < topo.order.size(); ++t) {
    Node* v = topo.order[t];
    const int ar = arity(v->op);
    if (ar == 0) {
      int k = repl.get(v);
      val[t] = k >= 0 ? to[k] : Expr(v);
      continue;
    }
    const Expr& a = val[topo.index.get(v->dep[0])];
    if (ar == 1) {
      val[t] = make(v->op, a);
    } else if (ar == 2) {
      val[t] = make(v->op, a, val[topo.index.get(v->dep[1])]);
    } else {
      val[t] = make(v->op, a, val[topo.index.get(v->dep[1])], val[topo.index.get(v->dep[2])]);
    }
  }
  std::vector<Expr> res;
  for (Node* r : roots) res.push_back(val[topo.index.get(r)]);
  return res;
}

}  // namespace belay::sym
