#include "solid_solver/contact/broad_phase.hpp"

#include "solid_solver/contact/parallel.hpp"
#include "solid_solver/contact/spread.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>

namespace blast::solid::contact {

namespace {

/// Bucket of bin (ix, iy) in a table of `mask + 1` buckets (a power of two).
std::uint32_t bucket(std::int64_t ix, std::int64_t iy, std::uint64_t mask) {
  std::uint64_t k = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull +
                    static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full;
  k ^= k >> 31;
  k *= 0xD6E8FEB86659FD93ull;
  k ^= k >> 32;
  return static_cast<std::uint32_t>(k & mask);
}

/// Two triangles joined along an edge (two common nodes) are conforming neighbours of the
/// mesh: they cannot overlap unless one inverts, so they are never candidates. Triangles with
/// one common node are candidates: the two faces of a crack still meet at its tip node, and
/// they can close and interpenetrate about it (a fan that folds); excluding them let such an
/// overlap build up unseen and count all at once when the tip split (Example 2).
/// With `vertex` non-empty, a pair with one common node is kept only when that node is
/// flagged (a node on a crack face, where a fan can fold): around any other node the
/// triangles are conforming neighbours too, whose boxes always touch, so they would reach the
/// narrow phase every step to find nothing (docs/CONTACT.md §3).
bool excluded(const std::int32_t* p, const std::int32_t* q, std::span<const std::uint8_t> vertex) {
  int common = 0;
  std::int32_t shared = -1;
  for (int i = 0; i < 3; ++i)
    if (p[i] == q[0] || p[i] == q[1] || p[i] == q[2]) ++common, shared = p[i];
  if (common >= 2) return true;
  if (common == 0 || vertex.empty()) return false;
  const auto n = static_cast<std::size_t>(shared);
  return n < vertex.size() && !vertex[n];  // a node beyond the flags: kept
}

}  // namespace

void BroadPhase::build(std::span<const Box> boxes, std::span<const std::int32_t> nodes,
                       double bin_factor, std::span<const std::uint8_t> vertex_pair_nodes) {
  assert(nodes.size() == 3 * boxes.size());
  vertex_ = vertex_pair_nodes;
  assert(bin_factor >= 1.0);
  first_.clear();
  second_.clear();
  const std::size_t n = boxes.size();
  if (n < 2) {
    order_.assign(n, 0);
    offsets_.assign(n + 1, 0);
    boxes_.assign(boxes.begin(), boxes.end());
    sorted_nodes_.assign(nodes.begin(), nodes.end());
    buckets_ = binned_ = 0;  // nothing to update: the next change rebuilds
    return;
  }
  size_bins(boxes, bin_factor);  // 1., 2.
  const double inv = 1.0 / bin_size_, x0 = x0_, y0 = y0_;
  const std::size_t buckets = buckets_;
  const std::uint64_t mask = buckets - 1;
  // The boxes wider than the bins stay out of them: positions after the binned ones.
  cell_x_.resize(n);
  cell_y_.resize(n);
  scratch_.resize(n);
  start_.assign(buckets + 1, 0);
  order_.resize(n);
  binned_ = 0;
  for (std::size_t a = 0; a < n; ++a) {
    cell_x_[a] = static_cast<std::int64_t>((boxes[a].xmin - x0) * inv);  // >= 0: floor
    cell_y_[a] = static_cast<std::int64_t>((boxes[a].ymin - y0) * inv);
    scratch_[a] = dense_ ? static_cast<std::uint32_t>(cell_x_[a] + nx_ * cell_y_[a])
                         : bucket(cell_x_[a], cell_y_[a], mask);
    if (fits(boxes[a])) ++start_[scratch_[a] + 1], ++binned_;
  }
  for (std::size_t h = 0; h < buckets; ++h) start_[h + 1] += start_[h];
  fill_.assign(start_.begin(), start_.end() - 1);
  std::size_t large = binned_;
  for (std::size_t a = 0; a < n; ++a) {
    const auto at = fits(boxes[a]) ? static_cast<std::size_t>(fill_[scratch_[a]]++) : large++;
    order_[at] = static_cast<std::int32_t>(a);
  }
  renumber_slots(boxes, nodes);  // 3.
  if (dense_)
    pairs_dense();
  else
    pairs_hashed(mask);
  // 4. Compressed rows: both scans emit the pairs sorted by p.
  offsets_.assign(n + 1, 0);
  for (std::size_t k = 0; k < first_.size(); ++k) {
    assert(k == 0 || first_[k - 1] <= first_[k]);
    ++offsets_[static_cast<std::size_t>(first_[k]) + 1];
  }
  for (std::size_t p = 0; p < n; ++p) offsets_[p + 1] += offsets_[p];
  // 5. The pairs of the large boxes, each row's after the binned ones.
  pairs_of_large();
  std::vector<std::int32_t>& added = fill_;  // scratch: the counting sort is done
  insert_found(n, added);
}

void BroadPhase::size_bins(std::span<const Box> boxes, double bin_factor) {
  const std::size_t n = boxes.size();
  // 1. Bin side from the boxes but the largest one in kLargeShare, origin at the lower-left
  //    of all boxes.
  double x0 = boxes[0].xmin, y0 = boxes[0].ymin, x1 = boxes[0].xmax, y1 = boxes[0].ymax;
  sides_.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const Box& b = boxes[a];
    sides_[a] = std::max(b.xmax - b.xmin, b.ymax - b.ymin);
    x0 = std::min(x0, b.xmin);
    y0 = std::min(y0, b.ymin);
    x1 = std::max(x1, b.xmax);
    y1 = std::max(y1, b.ymax);
  }
  const std::size_t kth = n - 1 - (n - 1) / kLargeShare;
  std::nth_element(sides_.begin(), sides_.begin() + static_cast<std::ptrdiff_t>(kth), sides_.end());
  // 10 % of room beyond that box: the boxes that update() appends (triangles a split pass
  // makes active, grown about nodes that have moved since) mostly fit the bins too.
  constexpr double kBinRoom = 1.1;
  bin_size_ = kBinRoom * bin_factor * sides_[kth];
  assert(bin_size_ > 0);
  x0_ = x0;
  y0_ = y0;
  const double inv = 1.0 / bin_size_;
  // 2. A dense row-major grid when it has at most 4 N bins (fragments in a region), else
  //    hashed bins (fragments flung far apart): O(N) memory either way.
  const double nx = std::floor((x1 - x0) * inv) + 1, ny = std::floor((y1 - y0) * inv) + 1;
  dense_ = nx * ny <= 4.0 * static_cast<double>(n);
  nx_ = static_cast<std::int64_t>(nx);
  buckets_ = dense_ ? static_cast<std::size_t>(nx * ny) : std::bit_ceil(2 * n);
}

bool BroadPhase::fits(const Box& b) const {
  return b.xmax - b.xmin <= bin_size_ && b.ymax - b.ymin <= bin_size_;
}

void BroadPhase::pairs_of_large() {
  // The large positions (after the binned) against the binned in the bins their boxes cover
  // and against each other: found_ sorted as (p, q), p < q (a binned position comes first).
  found_.clear();
  const std::size_t n = boxes_.size();
  for (std::size_t a = binned_; a < n; ++a) {
    const auto ua = static_cast<std::int32_t>(a);
    for_each_binned_in_cover(boxes_[a], [&](std::int32_t q) { note_pair(q, ua); });
    for (std::size_t b = a + 1; b < n; ++b) note_pair(ua, static_cast<std::int32_t>(b));
  }
  std::sort(found_.begin(), found_.end());
}

void BroadPhase::note_pair(std::int32_t p, std::int32_t q) {
  const auto up = static_cast<std::size_t>(p), uq = static_cast<std::size_t>(q);
  if (!overlap(boxes_[up], boxes_[uq])) return;
  if (excluded(&sorted_nodes_[3 * up], &sorted_nodes_[3 * uq], vertex_)) return;
  found_.push_back(static_cast<std::uint64_t>(p) << 32 | static_cast<std::uint64_t>(q));
}

template <class F>
void BroadPhase::for_each_binned_in_cover(const Box& b, F&& f) {
  // A binned box overlapping b has its lower-left corner at most one bin left of or below
  // b's, and not right of or above b's upper-right corner: the bins [c0 - 1, c1] on both axes.
  const double inv = 1.0 / bin_size_;
  const double fx0 = std::floor((b.xmin - x0_) * inv) - 1, fy0 = std::floor((b.ymin - y0_) * inv) - 1;
  const double fx1 = std::floor((b.xmax - x0_) * inv), fy1 = std::floor((b.ymax - y0_) * inv);
  const double bins = (fx1 - fx0 + 1) * (fy1 - fy0 + 1);
  if (!(bins <= static_cast<double>(buckets_))) {  // more bins than buckets (or not finite)
    for (std::size_t q = 0; q < binned_; ++q) f(static_cast<std::int32_t>(q));
    return;
  }
  auto visit = [&](std::size_t h) {
    for (std::int32_t q = start_[h]; q < start_[h + 1]; ++q) f(q);
  };
  const auto ix0 = static_cast<std::int64_t>(fx0), iy0 = static_cast<std::int64_t>(fy0);
  const auto ix1 = static_cast<std::int64_t>(fx1), iy1 = static_cast<std::int64_t>(fy1);
  if (dense_) {
    const auto ny = static_cast<std::int64_t>(buckets_) / nx_;
    for (std::int64_t iy = std::max<std::int64_t>(iy0, 0); iy <= std::min(iy1, ny - 1); ++iy)
      for (std::int64_t ix = std::max<std::int64_t>(ix0, 0); ix <= std::min(ix1, nx_ - 1); ++ix)
        visit(static_cast<std::size_t>(ix + nx_ * iy));
    return;
  }
  cover_.clear();  // hashed: each bucket once (bins may share one)
  for (std::int64_t iy = iy0; iy <= iy1; ++iy)
    for (std::int64_t ix = ix0; ix <= ix1; ++ix) cover_.push_back(bucket(ix, iy, buckets_ - 1));
  std::sort(cover_.begin(), cover_.end());
  cover_.erase(std::unique(cover_.begin(), cover_.end()), cover_.end());
  for (const std::uint32_t h : cover_) visit(h);
}

void BroadPhase::insert_found(std::size_t n, std::vector<std::int32_t>& added) {
  // found_ (sorted by p) into the rows: pair j goes to the end of its row's pairs plus the
  // j before it; the others move up in place (spread). Rows of positions beyond the last
  // row had no pairs (they end where the list did).
  const std::size_t np_old = second_.size(), rows_old = offsets_.size() - 1;
  const std::size_t kept = found_.size();
  added.resize(kept);
  for (std::size_t j = 0; j < kept; ++j) {
    const auto p = static_cast<std::size_t>(found_[j] >> 32);
    added[j] = static_cast<std::int32_t>((p < rows_old ? static_cast<std::size_t>(offsets_[p + 1]) : np_old) + j);
  }
  spread(first_, added, std::int32_t{0});
  spread(second_, added, std::int32_t{0});
  for (std::size_t j = 0; j < kept; ++j) {
    const auto k = static_cast<std::size_t>(added[j]);
    first_[k] = static_cast<std::int32_t>(found_[j] >> 32);
    second_[k] = static_cast<std::int32_t>(found_[j] & 0xffffffffu);
  }
  offsets_.resize(n + 1, static_cast<std::int32_t>(np_old));
  std::size_t f = 0;
  for (std::size_t p = 0; p < n; ++p) {
    while (f < kept && (found_[f] >> 32) <= p) ++f;
    offsets_[p + 1] += static_cast<std::int32_t>(f);
  }
}

// 3. Slots renumbered in bin order (row-major for the dense grid): the pairs are found and
//    later tested on arrays in that order, neighbours a row or two apart.
void BroadPhase::renumber_slots(std::span<const Box> boxes,
                                std::span<const std::int32_t> nodes) {
  const std::size_t n = boxes.size();
  boxes_.resize(n);
  sorted_nodes_.resize(3 * n);
  sorted_cell_x_.resize(n);
  sorted_cell_y_.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const auto a = static_cast<std::size_t>(order_[q]);
    boxes_[q] = boxes[a];
    for (std::size_t k = 0; k < 3; ++k) sorted_nodes_[3 * q + k] = nodes[3 * a + k];
    sorted_cell_x_[q] = cell_x_[a];
    sorted_cell_y_[q] = cell_y_[a];
  }
}

bool BroadPhase::bucket_of(const Box& b, std::int64_t& cx, std::int64_t& cy,
                           std::uint32_t& h) const {
  const double inv = 1.0 / bin_size_;
  const double fx = std::floor((b.xmin - x0_) * inv), fy = std::floor((b.ymin - y0_) * inv);
  if (!(std::abs(fx) < 1e15 && std::abs(fy) < 1e15)) return false;
  cx = static_cast<std::int64_t>(fx);
  cy = static_cast<std::int64_t>(fy);
  if (dense_) {
    const auto ny = static_cast<std::int64_t>(buckets_) / nx_;
    if (cx < 0 || cx >= nx_ || cy < 0 || cy >= ny) return false;
    h = static_cast<std::uint32_t>(cx + nx_ * cy);
  } else {
    h = bucket(cx, cy, buckets_ - 1);
  }
  return true;
}

bool BroadPhase::rebin() {
  // The binned positions are in bucket order (build's counting sort): one pass gives the
  // starts, with the cells exactly as build computed them (same arithmetic on the same boxes).
  if (binned_ > 0 && buckets_ == 0) return false;
  start_.assign(buckets_ + 1, 0);
  sorted_cell_x_.resize(binned_);
  sorted_cell_y_.resize(binned_);
  std::uint32_t last = 0;
  for (std::size_t q = 0; q < binned_; ++q) {
    std::uint32_t h = 0;
    if (!fits(boxes_[q]) || !bucket_of(boxes_[q], sorted_cell_x_[q], sorted_cell_y_[q], h) ||
        h < last)
      return false;
    last = h;
    ++start_[h + 1];
  }
  for (std::size_t h = 0; h < buckets_; ++h) start_[h + 1] += start_[h];
  return true;
}

void BroadPhase::neighbours(std::int32_t a) {
  const auto ua = static_cast<std::size_t>(a);
  auto look = [&](std::int32_t b) {
    if (b == a) return;
    const auto ub = static_cast<std::size_t>(b);
    if (!overlap(boxes_[ua], boxes_[ub])) return;
    if (excluded(&sorted_nodes_[3 * ua], &sorted_nodes_[3 * ub], vertex_)) return;
    const auto p = static_cast<std::uint64_t>(std::min(a, b)), q = static_cast<std::uint64_t>(std::max(a, b));
    found_.push_back(p << 32 | q);
  };
  for_each_binned_in_cover(boxes_[ua], look);
  for (auto b = static_cast<std::int32_t>(binned_); b < static_cast<std::int32_t>(boxes_.size()); ++b)
    look(b);
}

bool BroadPhase::update(std::span<const Box> appended, std::span<const std::int32_t> nodes,
                        std::span<const std::int32_t> touched,
                        std::span<const std::uint8_t> vertex_pair_nodes,
                        std::vector<std::int32_t>& added) {
  const std::size_t n_old = boxes_.size(), n = n_old + appended.size();
  assert(nodes.size() == 3 * n);
  if (buckets_ == 0 || binned_ == 0) return false;
  // Appended positions are scanned by every touched one: at most an eighth of the binned.
  if (n - binned_ > std::max<std::size_t>(256, binned_ / 8)) return false;
  for (const Box& b : appended)  // any size and place: not binned, tested by every touched
    if (!(std::isfinite(b.xmin) && std::isfinite(b.ymin) && std::isfinite(b.xmax) &&
          std::isfinite(b.ymax)))
      return false;
  boxes_.insert(boxes_.end(), appended.begin(), appended.end());
  sorted_nodes_.assign(nodes.begin(), nodes.end());
  vertex_ = vertex_pair_nodes;
  // 1. The pairs of the touched positions, once each, without those already listed.
  found_.clear();
  for (const std::int32_t a : touched) neighbours(a);
  std::sort(found_.begin(), found_.end());
  found_.erase(std::unique(found_.begin(), found_.end()), found_.end());
  std::size_t kept = 0;
  for (const std::uint64_t key : found_) {
    const auto p = static_cast<std::size_t>(key >> 32);
    const auto q = static_cast<std::int32_t>(key & 0xffffffffu);
    bool listed = false;
    if (p < n_old)
      for (auto k = static_cast<std::size_t>(offsets_[p]); k < static_cast<std::size_t>(offsets_[p + 1]); ++k)
        listed = listed || second_[k] == q;
    if (!listed) found_[kept++] = key;
  }
  found_.resize(kept);
  // 2. Each row's new pairs after its old ones, which keep their order.
  insert_found(n, added);
  for (std::size_t a = order_.size(); a < n; ++a) order_.push_back(static_cast<std::int32_t>(a));
  return true;
}

void BroadPhase::consider(std::int32_t p, std::int32_t q) {
  const auto up = static_cast<std::size_t>(p), uq = static_cast<std::size_t>(q);
  if (!overlap(boxes_[up], boxes_[uq])) return;
  if (excluded(&sorted_nodes_[3 * up], &sorted_nodes_[3 * uq], vertex_)) return;
  first_.push_back(p);
  second_.push_back(q);
}

void BroadPhase::pairs_dense() {
  // The rows of bins in fixed ranges, each range's pairs found on its own, then the ranges
  // put together in order: the slots are in row-major bin order, so that is the pairs of one
  // scan of every row, sorted by p, at any thread count.
  constexpr std::size_t kRowRanges = 16;
  const std::int64_t ny = (static_cast<std::int64_t>(start_.size()) - 1) / nx_;
  const std::size_t slots = boxes_.size();
  const std::size_t ranges =
      shared(slots) ? std::min<std::size_t>(kRowRanges, static_cast<std::size_t>(ny)) : 1;
  if (ranges <= 1) {
    pairs_of_rows(0, ny, first_, second_);
    return;
  }
  range_first_.resize(ranges);
  range_second_.resize(ranges);
  const auto rows = static_cast<std::size_t>(ny);
  for_each_index(ranges, 1, slots, [&](std::size_t r) {
    range_first_[r].clear();
    range_second_[r].clear();
    pairs_of_rows(static_cast<std::int64_t>(rows * r / ranges),
                  static_cast<std::int64_t>(rows * (r + 1) / ranges), range_first_[r],
                  range_second_[r]);
  });
  std::size_t total = 0;
  for (const auto& f : range_first_) total += f.size();
  first_.reserve(total);
  second_.reserve(total);
  for (std::size_t r = 0; r < ranges; ++r) {
    first_.insert(first_.end(), range_first_[r].begin(), range_first_[r].end());
    second_.insert(second_.end(), range_second_[r].begin(), range_second_[r].end());
  }
}

void BroadPhase::pairs_of_rows(std::int64_t row0, std::int64_t row1,
                               std::vector<std::int32_t>& first,
                               std::vector<std::int32_t>& second) const {
  // Half stencil, bin by bin: the later slots of the own bin, all slots of the bins
  // (+1, 0), (-1, +1), (0, +1), (+1, +1). Every pair of bins at most one apart is visited
  // once, and the pairs come out as (p, q), p < q, sorted by p.
  const std::int64_t cells = static_cast<std::int64_t>(start_.size()) - 1;
  const std::int64_t ny = cells / nx_;
  constexpr int ox[4] = {1, -1, 0, 1}, oy[4] = {0, 1, 1, 1};
  const Box* boxes = boxes_.data();
  // p's box held, q's tested without a branch; only the overlapping reach `excluded`.
  auto scan = [&](std::int32_t p, const Box& b, std::int32_t q0, std::int32_t q1) {
    for (std::int32_t q = q0; q < q1; ++q) {
      const Box& c = boxes[q];
      if ((b.xmin <= c.xmax) & (c.xmin <= b.xmax) & (b.ymin <= c.ymax) & (c.ymin <= b.ymax) &&
          !excluded(&sorted_nodes_[3 * static_cast<std::size_t>(p)],
                    &sorted_nodes_[3 * static_cast<std::size_t>(q)], vertex_)) {
        first.push_back(p);
        second.push_back(q);
      }
    }
  };
  for (std::int64_t cy = row0; cy < row1; ++cy)
    for (std::int64_t cx = 0; cx < nx_; ++cx) {
      const auto c = static_cast<std::size_t>(cx + nx_ * cy);
      std::int32_t q0[4], q1[4];  // the neighbour bins' slots (empty outside the grid)
      for (int k = 0; k < 4; ++k) {
        const std::int64_t nxc = cx + ox[k], nyc = cy + oy[k];
        const bool in = nxc >= 0 && nxc < nx_ && nyc < ny;
        const auto d = static_cast<std::size_t>(in ? nxc + nx_ * nyc : 0);
        q0[k] = in ? start_[d] : 0;
        q1[k] = in ? start_[d + 1] : 0;
      }
      for (std::int32_t p = start_[c]; p < start_[c + 1]; ++p) {
        const Box b = boxes[p];
        scan(p, b, p + 1, start_[c + 1]);
        for (int k = 0; k < 4; ++k) scan(p, b, q0[k], q1[k]);
      }
    }
}

void BroadPhase::pairs_hashed(std::uint64_t mask) {
  // For every slot p, the buckets of the 3 x 3 bins around its own (each bucket once), every
  // q > p in them: each pair is found once, collisions only add candidates.
  for (std::size_t p = 0; p < binned_; ++p) {
    std::uint32_t seen[9];
    int ns = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::uint32_t h = bucket(sorted_cell_x_[p] + dx, sorted_cell_y_[p] + dy, mask);
        if (std::find(seen, seen + ns, h) != seen + ns) continue;
        seen[ns++] = h;
        for (std::int32_t q = std::max(start_[h], static_cast<std::int32_t>(p) + 1);
             q < start_[h + 1]; ++q)
          consider(static_cast<std::int32_t>(p), q);
      }
  }
}

}  // namespace blast::solid::contact
