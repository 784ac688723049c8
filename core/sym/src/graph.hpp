// Internal: walking the expression DAG — topological order and a fast node map.
#pragma once

#include <cstdint>
#include <vector>

#include "node.hpp"

namespace belay::sym::detail {

// Open-addressing map from node pointers to small integers (-1 = absent).
class NodeMap {
 public:
  explicit NodeMap(std::size_t expected = 64);
  int get(const Node* n) const noexcept;
  // Inserts if absent; returns the stored value.
  int insert(const Node* n, int value);
  std::size_t size() const noexcept { return size_; }

 private:
  void grow();
  std::size_t slot(const Node* n) const noexcept;
  std::vector<const Node*> keys_;
  std::vector<int> values_;
  std::size_t size_ = 0;
  std::size_t mask_;
};

// Nodes reachable from roots, every node after its operands; index maps each
// node to its position in order.
struct Topo {
  std::vector<Node*> order;
  NodeMap index;
  Topo() : index(64) {}
};
Topo topo_sort(const std::vector<Node*>& roots);

}  // namespace belay::sym::detail
