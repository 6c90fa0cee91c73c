// Connected pieces of the mesh by union-find over the nodes (see label.hpp).
#include "solid_solver/fragments/label.hpp"

#include <cassert>
#include <utility>

namespace blast::solid::fragments {
namespace {

/// Disjoint sets over the nodes: parent links, union by size, full path compression.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::int32_t>(i);
  }

  /// The representative of i's set; every node met on the way is re-linked to it.
  std::int32_t find(std::int32_t i) {
    std::int32_t root = i;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[i] != root) i = std::exchange(parent_[i], root);
    return root;
  }

  /// Merges the sets of a and b, the smaller under the larger.
  void unite(std::int32_t a, std::int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

  /// Reuses the size array as root -> fragment id (-1: not yet numbered) once uniting is done.
  std::vector<std::int32_t>& release_sizes() { return size_; }

 private:
  std::vector<std::int32_t> parent_, size_;
};

}  // namespace

Labels label(std::span<const std::int32_t> tri, std::size_t nodes) {
  assert(tri.size() % 3 == 0 && "3 node indices per triangle");
  const std::size_t n_tri = tri.size() / 3;
  DisjointSets sets(nodes);
  for (std::size_t e = 0; e < n_tri; ++e) {
    const std::int32_t i = tri[3 * e], j = tri[3 * e + 1], k = tri[3 * e + 2];
    assert(i >= 0 && j >= 0 && k >= 0 && "node index out of range");
    assert(static_cast<std::size_t>(i) < nodes && static_cast<std::size_t>(j) < nodes &&
           static_cast<std::size_t>(k) < nodes && "node index out of range");
    sets.unite(i, j);  // a triangle joins its three nodes
    sets.unite(i, k);
  }

  Labels out;
  out.id.resize(n_tri);
  std::vector<std::int32_t>& fragment_of_root = sets.release_sizes();
  for (auto& f : fragment_of_root) f = -1;
  for (std::size_t e = 0; e < n_tri; ++e) {
    const std::int32_t root = sets.find(tri[3 * e]);
    if (fragment_of_root[root] < 0) fragment_of_root[root] = out.count++;  // first appearance
    out.id[e] = fragment_of_root[root];
  }
  return out;
}

}  // namespace blast::solid::fragments
