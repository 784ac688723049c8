// Compilation: one instruction per distinct node reachable from the outputs, in
// topological order, with registers recycled as soon as a value's last reader
// has run (so the work vector is as small as the widest live set, not the DAG).
// Constants get fixed registers filled by one copy per run, and a product read
// only by one sum is fused into it: derivative code is mostly e += p*q, so this
// nearly halves the instructions the interpreter dispatches.
#include "compiler.hpp"

#include <cmath>
#include <cstring>

#include "graph.hpp"

namespace belay::sym::detail {

Program compile(const std::vector<std::vector<Node*>>& inputs,
                const std::vector<std::vector<Node*>>& outputs) {
  Program prog;
  std::vector<Node*> roots;
  for (const auto& o : outputs) roots.insert(roots.end(), o.begin(), o.end());
  Topo topo = topo_sort(roots);
  const std::size_t nn = topo.order.size();
  auto at = [&](const Node* n) { return topo.index.get(n); };

  // Where each input symbol comes from.
  NodeMap in_port(64), in_elem(64);
  for (std::size_t i = 0; i < inputs.size(); ++i)
    for (std::size_t j = 0; j < inputs[i].size(); ++j) {
      in_port.insert(inputs[i][j], static_cast<int>(i));
      in_elem.insert(inputs[i][j], static_cast<int>(j));
    }

  // Stores per node, and the number of reads each value will see.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> stores(nn);
  std::vector<int> uses(nn, 0);
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t k = 0; k < outputs[i].size(); ++k) {
      int t = at(outputs[i][k]);
      stores[t].emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k));
      ++uses[t];
    }
  for (Node* v : topo.order)
    for (int i = 0; i < arity(v->op); ++i) ++uses[at(v->dep[i])];

  // Products to fuse into their only reader, a sum or difference.
  std::vector<char> fused(nn, 0);
  for (std::size_t t = 0; t < nn; ++t) {
    Node* v = topo.order[t];
    if (v->op != Op::Add && v->op != Op::Sub) continue;
    for (int i = 0; i < 2; ++i) {
      int d = at(v->dep[i]);
      if (v->dep[0] != v->dep[1] && topo.order[d]->op == Op::Mul && uses[d] == 1 && !fused[d]) {
        fused[d] = 1;
        break;
      }
    }
  }

  std::vector<std::uint32_t> reg(nn);
  std::uint32_t n_regs = 0;
  for (std::size_t t = 0; t < nn; ++t)
    if (topo.order[t]->op == Op::Const) {
      reg[t] = n_regs++;
      prog.consts.push_back(topo.order[t]->value);
    }
  std::vector<std::uint32_t> free_regs;
  auto release_use = [&](int t) {
    if (--uses[t] == 0 && topo.order[t]->op != Op::Const) free_regs.push_back(reg[t]);
  };
  prog.code.reserve(nn + roots.size());
  for (std::size_t t = 0; t < nn; ++t) {
    Node* v = topo.order[t];
    if (fused[t]) continue;  // emitted inside its reader
    Instr ins{static_cast<std::uint8_t>(v->op), 0, 0, 0, 0};
    if (v->op == Op::Const) {
      // fixed register; only stores
    } else if (v->op == Op::Symbol) {
      ins.a = static_cast<std::uint32_t>(in_port.get(v));
      ins.b = static_cast<std::uint32_t>(in_elem.get(v));
    } else {
      int ops[3] = {-1, -1, -1};
      int n_ops = arity(v->op);
      for (int i = 0; i < n_ops; ++i) ops[i] = at(v->dep[i]);
      if (v->op == Op::Add || v->op == Op::Sub) {
        int fi = fused[ops[0]] ? 0 : (fused[ops[1]] ? 1 : -1);
        if (fi >= 0) {
          Node* m = topo.order[ops[fi]];
          int other = ops[1 - fi];
          ins.code = v->op == Op::Add ? kMulAdd : (fi == 0 ? kMulSub : kSubMul);
          ops[0] = at(m->dep[0]);
          ops[1] = at(m->dep[1]);
          ops[2] = other;
          n_ops = 3;
        }
      }
      std::uint32_t* operand[3] = {&ins.a, &ins.b, &ins.c};
      for (int i = 0; i < n_ops; ++i) *operand[i] = reg[ops[i]];
      // Operands are read before the result is written, so the result may reuse their registers.
      for (int i = 0; i < n_ops; ++i) release_use(ops[i]);
      ++prog.n_ops;
    }
    if (v->op != Op::Const) {
      if (!free_regs.empty()) {
        reg[t] = free_regs.back();
        free_regs.pop_back();
      } else {
        reg[t] = n_regs++;
      }
      ins.d = reg[t];
      prog.code.push_back(ins);
    }
    for (auto [port, elem] : stores[t]) {
      prog.code.push_back(Instr{kStore, 0, port, elem, reg[t]});
      release_use(static_cast<int>(t));
    }
  }
  prog.n_work = n_regs;
  return prog;
}

void run(const Program& p, const double* const* in, double* const* out, double* w) noexcept {
  if (!p.consts.empty()) std::memcpy(w, p.consts.data(), p.consts.size() * sizeof(double));
  // A plain switch: measured faster here than threaded dispatch, because the
  // operands are read into locals once and the compiler then knows that stores
  // to w cannot change them.
  for (const Instr& I : p.code) {
    const std::uint32_t d = I.d, a = I.a, b = I.b, c = I.c;
    switch (I.code) {
      case static_cast<std::uint8_t>(Op::Symbol):
        w[d] = in[a] ? in[a][b] : 0.0;
        break;
      case static_cast<std::uint8_t>(Op::Add):
        w[d] = w[a] + w[b];
        break;
      case static_cast<std::uint8_t>(Op::Sub):
        w[d] = w[a] - w[b];
        break;
      case static_cast<std::uint8_t>(Op::Mul):
        w[d] = w[a] * w[b];
        break;
      case static_cast<std::uint8_t>(Op::Div):
        w[d] = w[a] / w[b];
        break;
      case static_cast<std::uint8_t>(Op::Neg):
        w[d] = -w[a];
        break;
      case static_cast<std::uint8_t>(Op::Sq):
        w[d] = w[a] * w[a];
        break;
      case static_cast<std::uint8_t>(Op::Sqrt):
        w[d] = std::sqrt(w[a]);
        break;
      case static_cast<std::uint8_t>(Op::Sin):
        w[d] = std::sin(w[a]);
        break;
      case static_cast<std::uint8_t>(Op::Cos):
        w[d] = std::cos(w[a]);
        break;
      case static_cast<std::uint8_t>(Op::IfElse):
        w[d] = w[a] != 0 ? w[b] : w[c];
        break;
      case kMulAdd: {
        const double m = w[a] * w[b];
        w[d] = m + w[c];
        break;
      }
      case kMulSub: {
        const double m = w[a] * w[b];
        w[d] = m - w[c];
        break;
      }
      case kSubMul: {
        const double m = w[a] * w[b];
        w[d] = w[c] - m;
        break;
      }
      case kStore:
        if (double* o = out[a]) o[b] = w[c];
        break;
      default:
        w[d] = apply(static_cast<Op>(I.code), w[a], w[b], w[c]);
        break;
    }
  }
}

}  // namespace belay::sym::detail
