// A program outside the belay tree, built against an installed belay.
#include <belay/sym.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace belay::sym;
  VectorX x = symbols("x", 2);
  Function f("f", {{"x", x}}, {{"y", SparseExpr(sin(x[0]) * x[1])}});
  Function g = f.gradient(0, 0);
  auto r = g({{0.5, 2.0}});
  const bool ok = std::fabs(r[0][0] - 2.0 * std::cos(0.5)) < 1e-14 &&
                  std::fabs(r[0][1] - std::sin(0.5)) < 1e-14;
  std::puts(ok ? "consumer ok" : "consumer WRONG");
  return ok ? 0 : 1;
}
