#include "solid_solver/contact/broad_phase.hpp"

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

bool share_node(const std::int32_t* p, const std::int32_t* q) {
  for (int i = 0; i < 3; ++i)
    if (p[i] == q[0] || p[i] == q[1] || p[i] == q[2]) return true;
  return false;
}

}  // namespace

void BroadPhase::build(std::span<const Box> boxes, std::span<const std::int32_t> nodes,
                       double bin_factor) {
  assert(nodes.size() == 3 * boxes.size());
  assert(bin_factor >= 1.0);
  first_.clear();
  second_.clear();
  const std::size_t n = boxes.size();
  if (n < 2) return;
  // 1. Bin side from the largest box, origin at the lower-left of all boxes.
  double side = 0, x0 = boxes[0].xmin, y0 = boxes[0].ymin;
  for (const Box& b : boxes) {
    side = std::max({side, b.xmax - b.xmin, b.ymax - b.ymin});
    x0 = std::min(x0, b.xmin);
    y0 = std::min(y0, b.ymin);
  }
  bin_size_ = bin_factor * side;
  assert(bin_size_ > 0);
  const double inv = 1.0 / bin_size_;
  // 2. Counting sort of the slots by the bucket of their lower-left corner's bin.
  const std::size_t buckets = std::bit_ceil(2 * n);
  const std::uint64_t mask = buckets - 1;
  cell_x_.resize(n);
  cell_y_.resize(n);
  start_.assign(buckets + 1, 0);
  order_.resize(n);
  std::vector<std::uint32_t>& home = scratch_;
  home.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    cell_x_[a] = static_cast<std::int64_t>((boxes[a].xmin - x0) * inv);  // >= 0: floor
    cell_y_[a] = static_cast<std::int64_t>((boxes[a].ymin - y0) * inv);
    home[a] = bucket(cell_x_[a], cell_y_[a], mask);
    ++start_[home[a] + 1];
  }
  for (std::size_t h = 0; h < buckets; ++h) start_[h + 1] += start_[h];
  {
    std::vector<std::int32_t>& fill = fill_;
    fill.assign(start_.begin(), start_.end() - 1);
    for (std::size_t a = 0; a < n; ++a)
      order_[static_cast<std::size_t>(fill[home[a]]++)] = static_cast<std::int32_t>(a);
  }
  // 3. For every slot a, the buckets of the 3 x 3 bins around its own (each bucket once),
  //    every b > a in them whose box overlaps and which shares no node.
  for (std::size_t a = 0; a < n; ++a) {
    std::uint32_t seen[9];
    int ns = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::uint32_t h = bucket(cell_x_[a] + dx, cell_y_[a] + dy, mask);
        if (std::find(seen, seen + ns, h) != seen + ns) continue;
        seen[ns++] = h;
        for (std::int32_t q = start_[h]; q < start_[h + 1]; ++q) {
          const std::int32_t b = order_[static_cast<std::size_t>(q)];
          if (b <= static_cast<std::int32_t>(a)) continue;
          if (!overlap(boxes[a], boxes[static_cast<std::size_t>(b)])) continue;
          if (share_node(&nodes[3 * a], &nodes[3 * static_cast<std::size_t>(b)])) continue;
          first_.push_back(static_cast<std::int32_t>(a));
          second_.push_back(b);
        }
      }
  }
}

}  // namespace blast::solid::contact
