// The global hash-consing table. One mutex serialises creation and destruction;
// the lock is never taken to copy an Expr (atomic counts), only when a node is
// born or dies, and compiled Functions never take it.
//
// Resurrection is impossible by construction: a lookup that finds a node whose
// count already fell to zero unlinks it and builds a fresh one, so a count
// reaches zero exactly once and its releaser may free it safely.
#include <mutex>
#include <unordered_set>
#include <vector>

#include "node.hpp"

namespace belay::sym::detail {
namespace {

constinit Node g_zero(0.0, 1);
constinit Node g_one(1.0, 2);
constinit Node g_minus_one(-1.0, 3);
constinit Node g_two(2.0, 4);

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

struct NodeHash {
  std::size_t operator()(const Node* n) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(n->op);
    if (n->op == Op::Const) {
      std::uint64_t bits;
      static_assert(sizeof bits == sizeof n->value);
      __builtin_memcpy(&bits, &n->value, sizeof bits);
      return mix(h, bits);
    }
    for (const Node* d : n->dep) h = mix(h, reinterpret_cast<std::uintptr_t>(d));
    return h;
  }
};
struct NodeEq {
  bool operator()(const Node* a, const Node* b) const noexcept {
    if (a->op != b->op) return false;
    if (a->op == Op::Const) {
      // Bitwise, so that -0.0 and NaN payloads stay distinct.
      return __builtin_memcmp(&a->value, &b->value, sizeof(double)) == 0;
    }
    return a->dep[0] == b->dep[0] && a->dep[1] == b->dep[1] && a->dep[2] == b->dep[2];
  }
};

struct Table {
  std::mutex mutex;
  std::unordered_set<Node*, NodeHash, NodeEq> nodes;
  std::uint64_t next_id = 16;
  std::atomic<std::size_t> live{0};
  Table() { nodes.reserve(1 << 14); }
};

Table& table() {
  // Leaked on purpose: nodes may be released by static destructors of users.
  static Table* t = new Table;
  return *t;
}

void unlink_locked(Table& t, Node* n) {
  if (n->unlinked) return;
  auto it = t.nodes.find(n);
  if (it != t.nodes.end() && *it == n) t.nodes.erase(it);
  n->unlinked = true;
}

}  // namespace

Node* zero_node() noexcept {
  return &g_zero;
}
Node* one_node() noexcept {
  return &g_one;
}
Node* minus_one_node() noexcept {
  return &g_minus_one;
}
Node* two_node() noexcept {
  return &g_two;
}

void destroy(Node* n) noexcept {
  Table& t = table();
  std::lock_guard lock(t.mutex);
  std::vector<Node*> stack{n};  // iterative: long chains must not overflow the stack
  while (!stack.empty()) {
    Node* m = stack.back();
    stack.pop_back();
    if (m->op != Op::Symbol) unlink_locked(t, m);
    for (Node* d : m->dep) {
      if (d && !d->immortal && d->refcount.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        stack.push_back(d);
      }
    }
    delete m->name;
    delete m;
    t.live.fetch_sub(1, std::memory_order_relaxed);
  }
}

namespace {
Node* intern_locked(Table& t, Node& probe) {
  auto it = t.nodes.find(&probe);
  if (it != t.nodes.end()) {
    Node* found = *it;
    if (found->refcount.load(std::memory_order_acquire) > 0) {
      found->refcount.fetch_add(1, std::memory_order_relaxed);
      return found;
    }
    unlink_locked(t, found);  // dying: its releaser will free it
  }
  Node* n = new Node;
  n->op = probe.op;
  n->value = probe.value;
  n->id = t.next_id++;
  for (int i = 0; i < 3; ++i) {
    n->dep[i] = probe.dep[i];
    if (n->dep[i]) retain(n->dep[i]);
  }
  t.nodes.insert(n);
  t.live.fetch_add(1, std::memory_order_relaxed);
  return n;
}
}  // namespace

Node* intern(Op op, Node* a, Node* b, Node* c) {
  Node probe;
  probe.op = op;
  probe.dep[0] = a;
  probe.dep[1] = b;
  probe.dep[2] = c;
  Table& t = table();
  std::lock_guard lock(t.mutex);
  return intern_locked(t, probe);
}

Node* intern_constant(double v) {
  if (v == 0.0 && !std::signbit(v)) return &g_zero;
  if (v == 1.0) return &g_one;
  if (v == -1.0) return &g_minus_one;
  if (v == 2.0) return &g_two;
  Node probe;
  probe.op = Op::Const;
  probe.value = v;
  Table& t = table();
  std::lock_guard lock(t.mutex);
  return intern_locked(t, probe);
}

Node* new_symbol(const std::string& name) {
  Node* n = new Node;
  n->op = Op::Symbol;
  n->name = new std::string(name);
  Table& t = table();
  std::lock_guard lock(t.mutex);
  n->id = t.next_id++;
  t.live.fetch_add(1, std::memory_order_relaxed);
  return n;
}

std::size_t live_count() noexcept {
  return table().live.load(std::memory_order_relaxed);
}

}  // namespace belay::sym::detail
