// sym::parse limits: too long or too deeply nested formulas are ParseErrors, not stack overflows.
#include <catch2/catch.hpp>

#include <string>

#include "belay/sym/parse.hpp"

using belay::sym::Expr;
using belay::sym::ParseError;

namespace {
belay::sym::NameLookup one_name() {
  return [](std::string_view name) -> std::optional<Expr> {
    if (name == "x") return belay::sym::symbols("x", 1)[0];
    return std::nullopt;
  };
}

std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '(') + "x" +
         std::string(static_cast<std::size_t>(depth), ')');
}
}  // namespace

TEST_CASE("parse: nesting up to the limit parses, beyond it is refused", "[sym][parse][limits]") {
  // "(x)" takes two levels: the formula's own and the one inside the parentheses.
  const int inside = belay::sym::max_formula_depth - 1;
  CHECK_NOTHROW(belay::sym::parse(nested(inside), one_name()));
  try {
    (void)belay::sym::parse(nested(inside + 1), one_name());
    FAIL("no ParseError");
  } catch (const ParseError& e) {
    CHECK_THAT(e.reason(), Catch::Matchers::Contains("nested deeper than 200"));
    CHECK(e.column() == belay::sym::max_formula_depth + 1);
  }
}

TEST_CASE("parse: a million opening parentheses or minus signs are refused quickly",
          "[sym][parse][limits]") {
  // Each would recurse once per character: far past the stack without the limit. They are also
  // longer than max_formula_length, so that limit answers first.
  for (char c : {'(', '-', '!'}) {
    const std::string f = std::string(1000000, c) + "x";
    CHECK_THROWS_WITH(belay::sym::parse(f, one_name()),
                      Catch::Matchers::Contains("more than the limit (10000)"));
  }
  // Within the length limit, the depth limit.
  for (const std::string unit : {"-", "+", "!", "x^", "sin("}) {
    std::string f;
    while (f.size() + unit.size() < belay::sym::max_formula_length - 1) f += unit;
    f += "x";
    CHECK_THROWS_WITH(belay::sym::parse(f, one_name()),
                      Catch::Matchers::Contains("nested deeper than"));
  }
}

TEST_CASE("parse: long flat formulas within the length limit parse", "[sym][parse][limits]") {
  std::string f = "x";
  while (f.size() + 2 < belay::sym::max_formula_length) f += "+x";
  CHECK_NOTHROW(belay::sym::parse(f, one_name()));
}
