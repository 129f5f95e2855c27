#include "renderer/oq/pairing/query_pair_hierarchy.hpp"

#include <stdexcept>

namespace oqbench::oq {

QueryPairHierarchy::QueryPairHierarchy(std::int32_t bvh_root, std::int32_t sph_root) { reset(bvh_root, sph_root); }

void QueryPairHierarchy::reset(std::int32_t bvh_root, std::int32_t sph_root) {
  pool_.clear();
  free_.clear();
  QueryPair r;
  r.node = bvh_root;
  r.patch = sph_root;
  pool_.push_back(r);
  live_ = 1;
}

std::int32_t QueryPairHierarchy::allocate() {
  ++live_;
  if (!free_.empty()) {
    const std::int32_t i = free_.back();
    free_.pop_back();
    return i;
  }
  pool_.emplace_back();
  return std::int32_t(pool_.size() - 1);
}

std::int32_t QueryPairHierarchy::add_child(std::int32_t parent, std::int32_t node, std::int32_t patch) {
  if (pool_[std::size_t(parent)].child_count >= 4)
    throw std::logic_error("query pair hierarchy: a pair has at most 4 children");
  const std::int32_t c = allocate();  // may reallocate the pool: index, do not hold references
  QueryPair& q = pool_[std::size_t(c)];
  q = QueryPair{};
  q.node = node;
  q.patch = patch;
  q.parent = parent;
  QueryPair& p = pool_[std::size_t(parent)];
  q.depth = p.depth + 1;
  p.children[std::size_t(p.child_count++)] = c;
  return c;
}

void QueryPairHierarchy::remove_children(std::int32_t parent) {
  std::vector<std::int32_t> stack;
  QueryPair& p = pool_[std::size_t(parent)];
  for (int k = 0; k < p.child_count; ++k) stack.push_back(p.children[std::size_t(k)]);
  p.children = {-1, -1, -1, -1};
  p.child_count = 0;
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    QueryPair& q = pool_[std::size_t(i)];
    for (int k = 0; k < q.child_count; ++k) stack.push_back(q.children[std::size_t(k)]);
    q = QueryPair{};
    free_.push_back(i);
    --live_;
  }
}

std::size_t QueryPairHierarchy::leaf_count() const { return leaves().size(); }

std::vector<std::int32_t> QueryPairHierarchy::leaves() const {
  std::vector<std::int32_t> out, stack{root()};
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    const QueryPair& q = pool_[std::size_t(i)];
    if (q.leaf()) {
      out.push_back(i);
      continue;
    }
    for (int k = q.child_count - 1; k >= 0; --k) stack.push_back(q.children[std::size_t(k)]);
  }
  return out;
}

}  // namespace oqbench::oq
