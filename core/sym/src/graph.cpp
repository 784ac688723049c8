#include "graph.hpp"

#include <bit>
#include <utility>

namespace belay::sym::detail {

NodeMap::NodeMap(std::size_t expected) {
  std::size_t cap = std::bit_ceil(expected * 2 + 16);
  keys_.assign(cap, nullptr);
  values_.assign(cap, -1);
  mask_ = cap - 1;
}

std::size_t NodeMap::slot(const Node* n) const noexcept {
  auto h = reinterpret_cast<std::uintptr_t>(n);
  h ^= h >> 17;
  h *= 0x9e3779b97f4a7c15ULL;
  h ^= h >> 29;
  std::size_t s = h & mask_;
  while (keys_[s] && keys_[s] != n) s = (s + 1) & mask_;
  return s;
}

int NodeMap::get(const Node* n) const noexcept {
  std::size_t s = slot(n);
  return keys_[s] ? values_[s] : -1;
}

int NodeMap::insert(const Node* n, int value) {
  if ((size_ + 1) * 2 > keys_.size()) grow();
  std::size_t s = slot(n);
  if (!keys_[s]) {
    keys_[s] = n;
    values_[s] = value;
    ++size_;
  }
  return values_[s];
}

void NodeMap::grow() {
  std::vector<const Node*> keys = std::move(keys_);
  std::vector<int> values = std::move(values_);
  keys_.assign(keys.size() * 2, nullptr);
  values_.assign(keys.size() * 2, -1);
  mask_ = keys_.size() - 1;
  size_ = 0;
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i]) insert(keys[i], values[i]);
}

Topo topo_sort(const std::vector<Node*>& roots) {
  Topo t;
  std::vector<std::pair<Node*, int>> stack;  // node, next operand to visit
  for (Node* r : roots) {
    if (t.index.get(r) >= 0) continue;
    stack.emplace_back(r, 0);
    while (!stack.empty()) {
      auto& [n, next] = stack.back();
      const int ar = arity(n->op);
      bool descended = false;
      while (next < ar) {
        Node* d = n->dep[next++];
        if (t.index.get(d) < 0) {
          stack.emplace_back(d, 0);  // invalidates n/next: re-read on the next pass
          descended = true;
          break;
        }
      }
      if (descended) continue;
      Node* done = stack.back().first;
      stack.pop_back();
      if (t.index.get(done) < 0) {
        t.index.insert(done, static_cast<int>(t.order.size()));
        t.order.push_back(done);
      }
    }
  }
  return t;
}

}  // namespace belay::sym::detail
