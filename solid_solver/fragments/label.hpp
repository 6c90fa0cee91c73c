// blast::solid::fragments — the fragments are the connected pieces of the mesh (docs/DESIGN.md §6).
//
// Two triangles belong to the same fragment when they share a node, directly or through a
// chain of triangles. Node splitting (fracture) appends nodes and re-points triangles, so the
// pieces it cuts off share no node with the rest and come out as fragments of their own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::fragments {

/// A fragment id per triangle, 0..count-1, numbered in the order in which the triangles
/// (scanned 0, 1, 2, ...) first meet each fragment: the numbering is deterministic and does
/// not depend on the node numbering.
struct Labels {
  std::vector<std::int32_t> id;  ///< fragment of triangle e, id[e] in [0, count)
  std::int32_t count = 0;        ///< number of fragments
};

/// The connected pieces of a triangle mesh. `tri` holds 3 node indices per triangle
/// (precondition: tri.size() % 3 == 0, every index in [0, nodes)). Nodes that no triangle
/// uses are ignored. Union-find over the nodes, union by size with full path compression:
/// O(N alpha(N)) time for N = triangles + nodes, two arrays of `nodes` integers as workspace.
Labels label(std::span<const std::int32_t> tri, std::size_t nodes);

}  // namespace blast::solid::fragments
