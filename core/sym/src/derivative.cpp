// Symbolic differentiation.
//
// Jacobians use vertex elimination (Griewank & Naumann): the graph's edges carry
// the local partials, and intermediate vertices are eliminated cheapest first
// (Markowitz: in-degree times out-degree), each elimination adding
// e(p,s) += e(p,v) e(v,s) for all predecessor/successor pairs. Forward and
// reverse mode are the two special orders of the same process; the greedy order
// is usually cheaper than either, and it needs no seed colouring because it
// never propagates a zero. Hash-consing and folding keep the resulting
// expressions shared and free of multiplications by 0 and 1.
#include "derivative.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>

#include "graph.hpp"

namespace belay::sym::detail {

Expr partial(Node* v, int i) {
  const Expr a(v->dep[0]);
  const Expr b = arity(v->op) > 1 ? Expr(v->dep[1]) : Expr();
  const Expr self(v);
  switch (v->op) {
    case Op::Add:
      return 1.0;
    case Op::Sub:
      return i == 0 ? Expr(1.0) : Expr(-1.0);
    case Op::Mul:
      return i == 0 ? b : a;
    case Op::Div:
      return i == 0 ? 1.0 / b : -self / b;
    case Op::Pow:
      if (i == 0) return b * pow(a, b - 1.0);
      return self * log(a);
    case Op::Atan2: {  // atan2(y, x)
      Expr r2 = sq(a) + sq(b);
      return i == 0 ? b / r2 : -a / r2;
    }
    case Op::Fmin:
      return i == 0 ? (a <= b) : (b < a);
    case Op::Fmax:
      return i == 0 ? (b <= a) : (a < b);
    case Op::Neg:
      return -1.0;
    case Op::Sq:
      return 2.0 * a;
    case Op::Sqrt:
      return 0.5 / self;
    case Op::Sin:
      return cos(a);
    case Op::Cos:
      return -sin(a);
    case Op::Tan:
      return 1.0 + sq(self);
    case Op::Asin:
      return 1.0 / sqrt(1.0 - sq(a));
    case Op::Acos:
      return -1.0 / sqrt(1.0 - sq(a));
    case Op::Atan:
      return 1.0 / (1.0 + sq(a));
    case Op::Exp:
      return self;
    case Op::Log:
      return 1.0 / a;
    case Op::Abs:
      return sign(a);
    case Op::Tanh:
      return 1.0 - sq(self);
    case Op::IfElse:
      if (i == 0) return 0.0;
      return i == 1 ? (a != 0.0) : (a == 0.0);
    default:
      return 0.0;  // comparisons, logic, sign: piecewise constant
  }
}

void check_symbols(const std::vector<Node*>& x, const std::string& context) {
  NodeMap seen(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (x[j]->op != Op::Symbol) {
      throw std::invalid_argument(
          context + ": entry " + std::to_string(j) + " ('" + Expr(x[j]).str() +
          "') is not a pure symbol; can only differentiate with respect to symbols");
    }
    if (seen.insert(x[j], static_cast<int>(j)) != static_cast<int>(j)) {
      throw std::invalid_argument(context + ": symbol '" + *x[j]->name +
                                  "' appears twice (entries " + std::to_string(seen.get(x[j])) +
                                  " and " + std::to_string(j) + ")");
    }
  }
}

namespace {

struct Vertex {
  std::vector<std::pair<int, Expr>> in;  // predecessor, partial
  std::vector<int> out;                  // successors
  bool eliminated = false;
};

Expr* find_in(Vertex& s, int p) {
  for (auto& [q, e] : s.in)
    if (q == p) return &e;
  return nullptr;
}
void erase_in(Vertex& s, int p) {
  for (std::size_t k = 0; k < s.in.size(); ++k)
    if (s.in[k].first == p) {
      s.in[k] = std::move(s.in.back());
      s.in.pop_back();
      return;
    }
}
void erase_out(Vertex& p, int s) {
  for (std::size_t k = 0; k < p.out.size(); ++k)
    if (p.out[k] == s) {
      p.out[k] = p.out.back();
      p.out.pop_back();
      return;
    }
}

}  // namespace

namespace {
// One elimination run; ties in Markowitz cost go to the earlier vertex
// (forward-leaning) or to the later one (reverse-leaning).
std::vector<Entry> eliminate(const std::vector<Expr>& f, const std::vector<Node*>& x,
                             bool ties_to_later) {
  const int n = static_cast<int>(x.size());
  const int m = static_cast<int>(f.size());
  std::vector<Node*> roots;
  roots.reserve(f.size());
  for (const Expr& e : f) roots.push_back(e.node());
  Topo topo = topo_sort(roots);

  // Vertex numbering: inputs 0..n-1, then active intermediates in topological order, then sinks.
  NodeMap xindex(x.size());
  for (int j = 0; j < n; ++j) xindex.insert(x[j], j);
  std::vector<int> vid(topo.order.size(), -1);
  int nv = n;
  for (std::size_t k = 0; k < topo.order.size(); ++k) {
    Node* v = topo.order[k];
    if (v->op == Op::Symbol) {
      vid[k] = xindex.get(v);
      continue;
    }
    for (int i = 0; i < arity(v->op); ++i)
      if (vid[topo.index.get(v->dep[i])] >= 0) {
        vid[k] = nv++;
        break;
      }
  }
  const int first_sink = nv;
  std::vector<Vertex> g(nv + m);

  for (std::size_t k = 0; k < topo.order.size(); ++k) {
    Node* v = topo.order[k];
    if (v->op == Op::Symbol || vid[k] < 0) continue;
    Vertex& vv = g[vid[k]];
    for (int i = 0; i < arity(v->op); ++i) {
      int p = vid[topo.index.get(v->dep[i])];
      if (p < 0) continue;
      Expr d = partial(v, i);
      if (d.is_zero()) continue;
      if (Expr* e = find_in(vv, p)) {
        *e = *e + d;  // the same operand twice (e.g. fmin(x, x) folded away, x/x is not)
      } else {
        vv.in.emplace_back(p, std::move(d));
        g[p].out.push_back(vid[k]);
      }
    }
  }
  for (int r = 0; r < m; ++r) {
    int p = vid[topo.index.get(f[r].node())];
    if (p < 0) continue;
    g[first_sink + r].in.emplace_back(p, Expr(1.0));
    g[p].out.push_back(first_sink + r);
  }

  // Markowitz elimination with a lazy heap (stale entries are skipped when popped).
  using Item = std::tuple<std::int64_t, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  const std::int64_t tie = ties_to_later ? -1 : 1;
  auto cost = [&](int v) -> std::int64_t {
    const auto markowitz =
        static_cast<std::int64_t>(g[v].in.size()) * static_cast<std::int64_t>(g[v].out.size());
    return markowitz * (std::int64_t{1} << 32) + tie * v;
  };
  for (int v = n; v < first_sink; ++v) heap.emplace(cost(v), v);
  while (!heap.empty()) {
    auto [c, v] = heap.top();
    heap.pop();
    Vertex& vv = g[v];
    if (vv.eliminated || c != cost(v)) continue;
    vv.eliminated = true;
    std::vector<std::pair<int, Expr>> in = std::move(vv.in);
    std::vector<int> out = std::move(vv.out);
    for (auto& [p, epv] : in) erase_out(g[p], v);
    for (int s : out) {
      Vertex& sv = g[s];
      Expr evs = *find_in(sv, v);
      erase_in(sv, v);
      for (auto& [p, epv] : in) {
        Expr contrib = epv * evs;
        if (Expr* e = find_in(sv, p)) {
          *e = *e + contrib;
        } else {
          sv.in.emplace_back(p, std::move(contrib));
          g[p].out.push_back(s);
        }
      }
      if (s < first_sink) heap.emplace(cost(s), s);
    }
    for (auto& [p, epv] : in)
      if (p >= n) heap.emplace(cost(p), p);
  }

  std::vector<Entry> entries;
  for (int r = 0; r < m; ++r)
    for (auto& [p, e] : g[first_sink + r].in)
      if (!e.is_zero()) entries.push_back({r, p, e});
  return entries;
}

// Operations needed to evaluate the entries (shared nodes counted once).
std::size_t cost_of(const std::vector<Entry>& entries) {
  std::vector<Node*> roots;
  for (const auto& e : entries) roots.push_back(e.value.node());
  std::size_t ops = 0;
  for (Node* v : topo_sort(roots).order) ops += arity(v->op) > 0;
  return ops;
}
}  // namespace

std::vector<Entry> jacobian_entries(const std::vector<Expr>& f, const std::vector<Node*>& x) {
  // The greedy order is a heuristic: run it with both tie-breaking rules and keep the cheaper code.
  std::vector<Entry> a = eliminate(f, x, false);
  if (x.size() < 2 || f.size() < 2) return a;
  std::vector<Entry> b = eliminate(f, x, true);
  return cost_of(b) < cost_of(a) ? b : a;
}

std::vector<Expr> gradient(const Expr& f, const std::vector<Node*>& x) {
  Topo topo = topo_sort({f.node()});
  std::vector<Expr> adj(topo.order.size());
  std::vector<bool> has(topo.order.size(), false);
  const int root = topo.index.get(f.node());
  adj[root] = 1.0;
  has[root] = true;
  for (int k = static_cast<int>(topo.order.size()) - 1; k >= 0; --k) {
    if (!has[k] || adj[k].is_zero()) continue;
    Node* v = topo.order[k];
    for (int i = 0; i < arity(v->op); ++i) {
      Node* d = v->dep[i];
      if (d->op == Op::Const) continue;
      Expr p = partial(v, i);
      if (p.is_zero()) continue;
      int kd = topo.index.get(d);
      adj[kd] = has[kd] ? adj[kd] + adj[k] * p : adj[k] * p;
      has[kd] = true;
    }
  }
  std::vector<Expr> g(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) {
    int k = topo.index.get(x[j]);
    if (k >= 0) g[j] = adj[k];
  }
  return g;
}

void dependency_pattern(const std::vector<Node*>& f, const std::vector<Node*>& x,
                        std::vector<int>& rows, std::vector<int>& cols) {
  rows.clear();
  cols.clear();
  Topo topo = topo_sort(f);
  std::vector<std::uint64_t> bits(topo.order.size());
  for (std::size_t c0 = 0; c0 < x.size(); c0 += 64) {  // 64 input columns per sweep
    std::fill(bits.begin(), bits.end(), 0);
    const std::size_t c1 = std::min(x.size(), c0 + 64);
    for (std::size_t j = c0; j < c1; ++j) {
      int k = topo.index.get(x[j]);
      if (k >= 0) bits[k] |= std::uint64_t{1} << (j - c0);
    }
    for (std::size_t k = 0; k < topo.order.size(); ++k) {
      Node* v = topo.order[k];
      for (int i = 0; i < arity(v->op); ++i) bits[k] |= bits[topo.index.get(v->dep[i])];
    }
    for (std::size_t r = 0; r < f.size(); ++r) {
      std::uint64_t b = bits[topo.index.get(f[r])];
      while (b) {
        int j = std::countr_zero(b);
        b &= b - 1;
        rows.push_back(static_cast<int>(r));
        cols.push_back(static_cast<int>(c0) + j);
      }
    }
  }
}

}  // namespace belay::sym::detail
