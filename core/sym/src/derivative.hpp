// Internal: symbolic derivatives on the expression DAG.
#pragma once

#include <vector>

#include "belay/sym/expr.hpp"
#include "node.hpp"

namespace belay::sym::detail {

// Partial derivative of node v with respect to its operand i, as an expression.
Expr partial(Node* v, int i);

// Nonzero entries of the Jacobian of f (rows) with respect to the symbols x
// (columns), as (row, col, expression) triplets. Computed by vertex
// elimination on the linearised graph in Markowitz order.
struct Entry {
  int row;
  int col;
  Expr value;
};
std::vector<Entry> jacobian_entries(const std::vector<Expr>& f, const std::vector<Node*>& x);

// Gradient of a scalar by one reverse sweep (adjoints); zeros where f does not depend.
std::vector<Expr> gradient(const Expr& f, const std::vector<Node*>& x);

// Structural dependency of each f entry on each x entry, as (row, col) pairs sorted by column.
void dependency_pattern(const std::vector<Node*>& f, const std::vector<Node*>& x,
                        std::vector<int>& rows, std::vector<int>& cols);

// Checks that x holds distinct symbols; throws std::invalid_argument naming context.
void check_symbols(const std::vector<Node*>& x, const std::string& context);

}  // namespace belay::sym::detail
