// The stageqp tests' QP solved by hand:
//   min 1/2 (x0^2 + u0^2 + x1^2)  s.t.  x1 = x0 + u0,  x1 - 1 = 0,
// with solution x0 = u0 = 1/2, x1 = 1, lambda0 = -1/2, nu1 = -3/2.
#pragma once

#include "belay/stageqp/stage_qp.hpp"

namespace stageqp_test {

inline belay::stageqp::StageQp hand_qp() {
  belay::stageqp::StageQp qp({{1, 1, 0}, {1, 0, 1}}, 0);
  qp[0].H.setIdentity();
  qp[0].A(0, 0) = 1;
  qp[0].B(0, 0) = 1;
  qp[1].H(0, 0) = 1;
  qp[1].G(0, 0) = 1;
  qp[1].g(0) = -1;
  return qp;
}

inline belay::stageqp::QpSolution hand_solution() {
  belay::stageqp::QpSolution s = belay::stageqp::make_solution(hand_qp());
  s.x[0](0) = 0.5;
  s.u[0](0) = 0.5;
  s.x[1](0) = 1.0;
  s.lambda[0](0) = -0.5;
  s.nu[1](0) = -1.5;
  return s;
}

}  // namespace stageqp_test
