// Internal: compilation of expression DAGs into a register program, and the
// virtual machine that runs it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "node.hpp"

namespace belay::sym::detail {

// One instruction. For operations: w[d] = op(w[a], w[b], w[c]).
// Loads: Op::Symbol  w[d] = in[a][b]  (0 if in[a] is null)
// Store: kStore      out[a][b] = w[c] (skipped if out[a] is null)
// Fused multiply-accumulate (a product read once, by a sum; rounded exactly as
// the two separate operations): kMulAdd w[a]*w[b] + w[c], kMulSub w[a]*w[b] - w[c],
// kSubMul w[c] - w[a]*w[b].
// Constants live in the first consts.size() registers, copied in before a run.
struct Instr {
  std::uint8_t code;
  std::uint32_t d, a, b, c;
};
inline constexpr std::uint8_t kStore = 255;
inline constexpr std::uint8_t kMulAdd = 254;
inline constexpr std::uint8_t kMulSub = 253;
inline constexpr std::uint8_t kSubMul = 252;

struct Program {
  std::vector<Instr> code;
  std::vector<double> consts;
  std::size_t n_work = 0;
  std::size_t n_ops = 0;
};

// inputs[i][j]: the symbol node of nonzero j of input i. outputs[i][k]: node of
// nonzero k of output i. Every symbol reached must be an input (the caller checks).
Program compile(const std::vector<std::vector<Node*>>& inputs,
                const std::vector<std::vector<Node*>>& outputs);

void run(const Program& p, const double* const* in, double* const* out, double* w) noexcept;

}  // namespace belay::sym::detail
