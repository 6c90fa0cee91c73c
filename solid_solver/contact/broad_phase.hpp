// blast::solid::contact — the broad phase: candidate pairs of triangles by binning, O(N)
// (docs/CONTACT.md §3).
//
// Every triangle's box (its axis-aligned bounding box grown by half the skin on every side)
// goes to the bin of its lower-left corner; bins are squares of side
//   s = 1.1 × bin_factor × (the largest box side but one in kLargeShare),  bin_factor >= 1,
// so a box that overlaps box A has its lower-left corner in A's bin or one of its eight
// neighbours. The few boxes wider than s (stretched or large triangles: on a graded mesh
// sizing the bins by the largest made them hold 16 times the boxes they were sized for)
// stay out of the bins, after the binned positions, and are tested against the binned
// boxes in the bins they cover and against each other. The bins are filled by a counting sort (flat arrays: bin starts and one
// permutation, no per-bin containers). When the grid over all boxes has at most 4 N bins it
// is dense (row-major) and scanned bin by bin with a half stencil (own bin, then (+1,0),
// (-1,+1), (0,+1), (+1,+1)); otherwise (fragments flung far apart) the bins are hashed into
// 2^k >= 2 N buckets and, for every triangle a, the (deduplicated) buckets of its 3 × 3 bins
// are scanned for b > a; hash collisions only add candidates that the box test rejects.
// Memory is O(N) either way and each pair is found once. Pairs that share an edge (two
// nodes) are excluded: they are conforming neighbours of the mesh. Pairs that share one node
// are kept: the faces of a crack meet at its tip node and can interpenetrate about it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blast::solid::restart {
class Writer;
class Reader;
}

namespace blast::solid::contact {

/// An axis-aligned box (m).
struct Box {
  double xmin, ymin, xmax, ymax;
};

/// True when the closed boxes intersect.
inline bool overlap(const Box& p, const Box& q) {
  return p.xmin <= q.xmax && q.xmin <= p.xmax && p.ymin <= q.ymax && q.ymin <= p.ymax;
}

class BroadPhase {
 public:
  /// The bins are sized for all boxes but the largest one in this many.
  static constexpr std::size_t kLargeShare = 100;

  /// Builds the candidate pairs: every pair of slots whose boxes overlap and whose
  /// triangles share no edge (at most one node). `boxes` (already grown by the skin) and `nodes` (3 per box)
  /// are indexed by the same slot; `bin_factor` >= 1 scales the bin side. The pairs are
  /// given in the bins' order of the slots: position q stands for slot permutation()[q].
  /// `vertex_pair_nodes` (one flag per node; empty: every node): pairs with one common node
  /// are kept only when it is flagged.
  void build(std::span<const Box> boxes, std::span<const std::int32_t> nodes, double bin_factor,
             std::span<const std::uint8_t> vertex_pair_nodes = {});

  /// Adds the pairs that a split pass made possible, without rebuilding (docs/CONTACT.md
  /// §3): `appended` holds the boxes of the new positions (the old ones' are unchanged),
  /// `nodes` every position's nodes, the first positions() as before (re-pointed to new
  /// nodes where a split moved them), then the new positions'; `touched` lists the positions
  /// whose pairs may have changed (re-pointed, new, or at a node newly in
  /// `vertex_pair_nodes`), increasing. Pairs only appear: a split takes common nodes away
  /// and flags nodes, never the reverse. The new pairs of a row follow its old ones, which
  /// keep their order: `added` gets the new pairs' indices, increasing (the old pair k is
  /// now k plus the number of them before it: spread.hpp). The new positions are not binned (any size,
  /// anywhere): every touched position tests them. Returns false, changing nothing, when
  /// a new box is not finite or too many positions would be unbinned: then build().
  bool update(std::span<const Box> appended, std::span<const std::int32_t> nodes,
              std::span<const std::int32_t> touched,
              std::span<const std::uint8_t> vertex_pair_nodes, std::vector<std::int32_t>& added);
  /// Positions in the list (binned by the last build, or appended by update()).
  std::size_t positions() const { return boxes_.size(); }
  /// The boxes of the positions (grown by the skin, as given to build() and update()).
  std::span<const Box> boxes() const { return boxes_; }

  std::size_t size() const { return first_.size(); }
  std::span<const std::int32_t> first() const { return first_; }    ///< p of each pair, sorted
  std::span<const std::int32_t> second() const { return second_; }  ///< q > p
  /// Pairs of position p are [offsets()[p], offsets()[p + 1]) (compressed rows).
  std::span<const std::int32_t> offsets() const { return offsets_; }
  /// The slot at each position (slots in bin order: row-major for the dense grid).
  std::span<const std::int32_t> permutation() const { return order_; }
  double bin_size() const { return bin_size_; }  ///< m, of the last build
  bool dense() const { return dense_; }  ///< the last build used the dense grid (else hashed)
  /// The restart state (solid_solver/contact/state.cpp): the pairs and the order of the last build;
  /// load() checks them against `slots` slots.
  void save(restart::Writer& w) const;
  void load(restart::Reader& r, std::size_t slots);

 private:
  void consider(std::int32_t p, std::int32_t q);
  void renumber_slots(std::span<const Box> boxes, std::span<const std::int32_t> nodes);
  void pairs_dense();
  /// The pairs of the bins of rows [row0, row1) of the dense grid, in pairs_dense's order.
  void pairs_of_rows(std::int64_t row0, std::int64_t row1, std::vector<std::int32_t>& first,
                     std::vector<std::int32_t>& second) const;
  void pairs_hashed(std::uint64_t mask);
  /// The bucket of a box's lower-left corner; false when outside the dense grid.
  bool bucket_of(const Box& b, std::int64_t& cx, std::int64_t& cy, std::uint32_t& h) const;
  /// start_ and the sorted cells of the binned positions from their boxes (a restart's
  /// load: they are not state); false when a binned box does not fit the bins, lies outside
  /// the dense grid or is out of bucket order (a damaged file).
  bool rebin();
  /// The positions b != a whose boxes overlap a's and that are not excluded, into found_.
  void neighbours(std::int32_t a);
  /// The bin side (the largest box side but one in kLargeShare, with room), the grid's
  /// origin, and dense or hashed bins, for `boxes`.
  void size_bins(std::span<const Box> boxes, double bin_factor);
  /// The box is no wider than the bins (it is binned).
  bool fits(const Box& b) const;
  /// f(q) for every binned position q whose box may overlap b: those of the bins that b
  /// covers and one more on the left and below; each once.
  template <class F>
  void for_each_binned_in_cover(const Box& b, F&& f);
  /// The pairs of the large positions (not binned), into found_, sorted.
  void pairs_of_large();
  /// (p, q), p < q, into found_ when their boxes overlap and they are not excluded.
  void note_pair(std::int32_t p, std::int32_t q);
  /// The pairs of found_ (sorted by p, none listed) into the rows of `n` positions, each
  /// after its row's pairs; their indices into `added`.
  void insert_found(std::size_t n, std::vector<std::int32_t>& added);

  std::vector<std::int64_t> cell_x_, cell_y_;  ///< bin of each slot's lower-left corner
  std::vector<std::int32_t> start_;            ///< bucket starts into order_ (buckets + 1)
  std::vector<std::int32_t> order_;            ///< slots sorted by bucket
  std::vector<std::uint32_t> scratch_;         ///< bucket of each slot
  std::vector<std::int32_t> fill_;             ///< counting-sort cursors
  std::vector<std::int32_t> first_, second_;
  std::vector<std::int32_t> offsets_;
  std::vector<Box> boxes_;                  ///< boxes by position (bin order, then appended)
  std::vector<std::int32_t> sorted_nodes_;  ///< 3 nodes per position
  std::vector<std::int64_t> sorted_cell_x_, sorted_cell_y_;
  std::span<const std::uint8_t> vertex_;  ///< of the build in progress
  std::vector<std::uint64_t> found_;  ///< scratch of update() and build(): pairs as p << 32 | q
  std::vector<double> sides_;        ///< scratch of build(): the boxes' sides
  std::vector<std::uint32_t> cover_;  ///< scratch of for_each_binned_in_cover (hashed)
  /// Scratch of pairs_dense on the threads: each row range's pairs (first, then second).
  std::vector<std::vector<std::int32_t>> range_first_, range_second_;
  double bin_size_ = 0;
  double x0_ = 0, y0_ = 0;     ///< m, the grid's lower-left corner
  std::size_t buckets_ = 0;    ///< bins (dense) or hash buckets of the last build
  std::size_t binned_ = 0;     ///< positions binned by the last build (then the large, appended)
  bool dense_ = true;
  std::int64_t nx_ = 1;  ///< bins along x (dense grid)
};

}  // namespace blast::solid::contact
