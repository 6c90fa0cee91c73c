#include "solid_solver/contact/contact.hpp"

#include "solid_solver/contact/friction.hpp"
#include "solid_solver/contact/pair_kernel.hpp"
#include "solid_solver/contact/parallel.hpp"
#include "solid_solver/contact/spread.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace blast::solid::contact {

namespace {

/// Hits evaluated per parallel block before the serial gather: bounds the per-hit slots'
/// memory (kHitBlock x sizeof(HitResult), about 1.6 MB) at any mesh size.
constexpr std::size_t kHitBlock = 8192;

/// The skin without Parameters::skin: this fraction of the largest box side at the first
/// build. A larger skin rebuilds less often and lists more candidates: in the default scene
/// (debris flung by the gas) 0.3 took the builds of the 1 ms run from 324 to 216 and its
/// contact phase 6.29 -> 6.11 s at two threads (0.2 before; docs/CONTACT.md §3).
constexpr double kSkinFraction = 0.3;

/// Rejections a pair without a lasting witness waits before looking for one again (any value
/// gives the same forces: a witness only skips pairs the narrow phase rejects).
constexpr std::uint8_t kWitnessRetry = 8;
/// A pair's retry_ byte with this bit set holds the evaluation (modulo 128, the low bits) at
/// which its witness was found; without it, the rejections still to wait (Contact::witness).
constexpr std::uint8_t kWitnessStamp = 0x80;
/// A witness that lasted this many evaluations or fewer did not pay for its search: the pair
/// then waits kWitnessRetry rejections before the next. bench_fdem's fragmented phase, one
/// thread, 2026-12-18 13:25 UTC: 6.02 and 6.09 M triangle-steps per CPU second with every
/// witness searched, 6.57 and 6.49 with 2 here, 6.51 and 6.43 with 4, 6.24 and 6.44 with 8.
constexpr std::uint8_t kWitnessShort = 2;

/// Indices a task takes when the contact runs on one thread of a team (parallel.hpp).
constexpr std::size_t kTaskGrain = 256;

}  // namespace

double stable_time_step(double cfl_step, double young, double penalty, double kappa) {
  assert(young > 0 && penalty >= 0 && kappa >= 0);
  // docs/PHYSICS.md §3 with the pair's stiffness 6 p th l / h in place of p (docs/CONTACT.md §5).
  return cfl_step * std::sqrt(young / (young + kappa * penalty));
}

Contact::Contact(Parameters params, std::vector<Wall> walls)
    : params_(params), walls_(std::move(walls)), wall_force_(walls_.size(), {0.0, 0.0}) {
  if (!(params_.penalty > 0) || !std::isfinite(params_.penalty))
    throw std::invalid_argument(fmt::format(
        "contact penalty must be a finite value > 0 Pa, got {} (solid.contact.penalty_factor "
        "times the Young modulus; use e.g. penalty_factor 10)",
        params_.penalty));
  if (!(params_.friction >= 0))
    throw std::invalid_argument(fmt::format(
        "solid.contact.friction must be >= 0, got {} (0: frictionless)", params_.friction));
  if (!(params_.slip_velocity > 0))
    throw std::invalid_argument(fmt::format(
        "contact slip_velocity must be > 0 m/s, got {} (the friction's regularisation speed)",
        params_.slip_velocity));
  if (!(params_.bin_factor >= 1))
    throw std::invalid_argument(
        fmt::format("contact bin_factor must be >= 1, got {}", params_.bin_factor));
  for (std::size_t i = 0; i < walls_.size(); ++i) {
    Wall& w = walls_[i];
    const double n = std::hypot(w.nx, w.ny);
    if (!(n > 0) || !std::isfinite(n))
      throw std::invalid_argument(fmt::format(
          "solid.contact.walls[{}].normal must be a non-zero vector, got [{}, {}] (it points "
          "from the wall into the free space)",
          i, w.nx, w.ny));
    w.nx /= n;
    w.ny /= n;
  }
}

std::vector<std::array<std::int32_t, 2>> Contact::candidate_pairs() const {
  std::vector<std::array<std::int32_t, 2>> out(broad_.size());
  for (std::size_t k = 0; k < broad_.size(); ++k) {
    const std::int32_t a = slot_triangle_[static_cast<std::size_t>(broad_.first()[k])];
    const std::int32_t b = slot_triangle_[static_cast<std::size_t>(broad_.second()[k])];
    out[k] = {std::min(a, b), std::max(a, b)};
  }
  return out;
}

void Contact::update_boxes(std::span<const double> x, std::span<const double> y, bool moved,
                           std::size_t from) {
  const std::size_t n = slot_triangle_.size();
  const std::size_t before = moved ? std::min(n, slot_xy_.size() / 6) : 0;
  boxes_.resize(n);
  slot_xy_.resize(6 * n);
  slot_travel_.resize(n, 0.0);  // appended slots start at 0: their pairs are all new
  anchor_.resize(n);
  for_each_index(n - std::min(from, n), kTaskGrain, n - std::min(from, n), [&](std::size_t q) {
    const std::size_t s = from + q;
    const auto i = static_cast<std::size_t>(slot_nodes_[3 * s]);
    const auto j = static_cast<std::size_t>(slot_nodes_[3 * s + 1]);
    const auto k = static_cast<std::size_t>(slot_nodes_[3 * s + 2]);
    boxes_[s] = {std::min({x[i], x[j], x[k]}), std::min({y[i], y[j], y[k]}),
                 std::max({x[i], x[j], x[k]}), std::max({y[i], y[j], y[k]})};
    double* c = &slot_xy_[6 * s];
    const double now[6] = {x[i], x[j], x[k], y[i], y[j], y[k]};
    if (s < before) {
      // The largest squared displacement of the slot's vertices relative to its vertex 0's
      // (a rigid translation travels nothing: docs/CONTACT.md §3).
      const double d0x = now[0] - c[0], d0y = now[3] - c[3];
      double worst = 0;
      for (int v = 1; v < 3; ++v) {
        const double dx = now[v] - c[v] - d0x, dy = now[3 + v] - c[3 + v] - d0y;
        worst = std::max(worst, dx * dx + dy * dy);
      }
      // 1 + 1e-12 and 1e-15 |d0|: the round-off of the differences, the squares and the
      // root, so the travel is a bound.
      slot_travel_[s] += std::sqrt(worst) * (1 + 1e-12) + 1e-15 * (std::abs(d0x) + std::abs(d0y));
    }
    for (int v = 0; v < 6; ++v) c[v] = now[v];
    anchor_[s] = {now[0], now[3], slot_travel_[s]};
  });
}

void Contact::take_last_list(LastList& last) {
  last.slot_triangle.swap(slot_triangle_);
  last.slot_nodes.swap(slot_nodes_);
  last.xy.swap(slot_xy_);
  last.travel.swap(slot_travel_);
  // The pairs' records only when they are the list's (not before the first evaluation).
  const bool pairs = pair_e0_.size() == broad_.size() && broad_.positions() == last.slot_triangle.size();
  last.offsets.assign(pairs ? broad_.offsets().begin() : broad_.offsets().end(), broad_.offsets().end());
  last.second.assign(pairs ? broad_.second().begin() : broad_.second().end(), broad_.second().end());
  last.e0.swap(pair_e0_);
  last.wake.swap(wake_);
  last.wake_dx.swap(wake_dx_);
  last.wake_dy.swap(wake_dy_);
  last.retry.swap(retry_);
}

void Contact::carry_last_list(const LastList& last, std::size_t triangles,
                              std::span<const double> x, std::span<const double> y) {
  // Each new slot's old one (by its triangle); it keeps its travel and the coordinates the
  // travel is measured from when its nodes are the same (a witness's common nodes too).
  const std::size_t n = slot_triangle_.size(), n_old = last.slot_triangle.size();
  old_slot_.assign(triangles, -1);
  for (std::size_t s = 0; s < n_old; ++s)
    if (const auto e = static_cast<std::size_t>(last.slot_triangle[s]); e < triangles)
      old_slot_[e] = static_cast<std::int32_t>(s);
  same_slot_.assign(n, -1);
  slot_travel_.assign(n, 0.0);
  for (std::size_t q = 0; q < n; ++q) {
    const std::int32_t o = old_slot_[static_cast<std::size_t>(slot_triangle_[q])];
    const auto uo = static_cast<std::size_t>(o);
    if (o < 0 || 6 * uo + 6 > last.xy.size() || uo >= last.travel.size() ||
        !std::equal(&slot_nodes_[3 * q], &slot_nodes_[3 * q] + 3, &last.slot_nodes[3 * uo]))
      continue;
    same_slot_[q] = o;
    slot_travel_[q] = last.travel[uo];
    std::copy(&last.xy[6 * uo], &last.xy[6 * uo] + 6, &slot_xy_[6 * q]);
  }
  update_boxes(x, y, true);  // this call's motion, from the last call's coordinates
  // Each new pair's old one (by its two triangles, in the old row of the first): its
  // first-seen energy (-1: new to the list), and its witness if both slots kept theirs.
  const std::size_t np = broad_.size();
  pair_e0_.assign(np, -1.0);
  wake_.assign(np, 0.0);  // awake: no witness yet
  wake_dx_.assign(np, 0.0);
  wake_dy_.assign(np, 0.0);
  retry_.assign(np, 0);
  if (last.offsets.empty()) return;
  const auto first = broad_.first(), second = broad_.second();
  for (std::size_t k = 0; k < np; ++k) {
    const std::int32_t op = old_slot_[static_cast<std::size_t>(slot_triangle_[static_cast<std::size_t>(first[k])])];
    const std::int32_t oq = old_slot_[static_cast<std::size_t>(slot_triangle_[static_cast<std::size_t>(second[k])])];
    if (op < 0 || oq < 0) continue;
    const auto lo = static_cast<std::size_t>(std::min(op, oq));
    const std::int32_t hi = std::max(op, oq);
    const auto end = last.second.begin() + last.offsets[lo + 1];
    const auto it = std::find(last.second.begin() + last.offsets[lo], end, hi);
    if (it == end) continue;
    const auto ko = static_cast<std::size_t>(it - last.second.begin());
    pair_e0_[k] = last.e0[ko];
    if (same_slot_[static_cast<std::size_t>(first[k])] < 0 ||
        same_slot_[static_cast<std::size_t>(second[k])] < 0)
      continue;
    wake_[k] = last.wake[ko];
    wake_dx_[k] = last.wake_dx[ko];
    wake_dy_[k] = last.wake_dy[ko];
    retry_[k] = last.retry[ko];
  }
}

void Contact::rebuild(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
                      std::span<const double> x, std::span<const double> y) {
  // 0. The last list's slots and pairs, to carry their records by triangle (5.).
  take_last_list(last_);
  // 1. Slots: the active triangles, their nodes; the nodes of active triangles, once each.
  slot_triangle_.clear();
  slot_nodes_.clear();
  nodes_.clear();
  node_mark_.assign(x.size(), 0);
  for (std::size_t e = 0; e < active.size(); ++e) {
    if (!active[e]) continue;
    slot_triangle_.push_back(static_cast<std::int32_t>(e));
    for (int k = 0; k < 3; ++k) {
      const std::int32_t n = tri[3 * e + static_cast<std::size_t>(k)];
      assert(n >= 0 && static_cast<std::size_t>(n) < x.size());
      slot_nodes_.push_back(n);
      node_mark_[static_cast<std::size_t>(n)] = 1;
    }
  }
  for (std::size_t n = 0; n < x.size(); ++n)  // in memory order for the per-step passes
    if (node_mark_[n]) nodes_.push_back(static_cast<std::int32_t>(n));
  x_ref_.assign(x.begin(), x.end());
  y_ref_.assign(y.begin(), y.end());
  // 2. Current boxes; the skin (resolved once), boxes grown by skin/2 on every side.
  update_boxes(x, y, false);
  if (skin_ <= 0) {
    double side = 0;
    for (const Box& b : boxes_) side = std::max({side, b.xmax - b.xmin, b.ymax - b.ymin});
    skin_ = params_.skin > 0 ? params_.skin : kSkinFraction * side;
  }
  grown_.resize(boxes_.size());
  const double h = 0.5 * skin_;
  for (std::size_t s = 0; s < boxes_.size(); ++s) {
    const Box& b = boxes_[s];
    grown_[s] = {b.xmin - h, b.ymin - h, b.xmax + h, b.ymax + h};
  }
  // 3. Candidates: boxes within a skin of each other now. Skin rule: until some node has
  //    moved by more than skin/2, every box stays inside its grown box of this build, so
  //    two triangles whose grown boxes are disjoint cannot overlap: the list is complete.
  broad_.build(grown_, slot_nodes_, params_.bin_factor, vertex_nodes_);
  // 4. Slots renumbered in the broad phase's bin order (its pairs refer to that order).
  const auto perm = broad_.permutation();
  permuted_.resize(perm.size());
  for (std::size_t q = 0; q < perm.size(); ++q)
    permuted_[q] = slot_triangle_[static_cast<std::size_t>(perm[q])];
  slot_triangle_.swap(permuted_);
  permuted_.resize(3 * perm.size());
  for (std::size_t q = 0; q < perm.size(); ++q)
    for (std::size_t k = 0; k < 3; ++k)
      permuted_[3 * q + k] = slot_nodes_[3 * static_cast<std::size_t>(perm[q]) + k];
  slot_nodes_.swap(permuted_);
  update_boxes(x, y, false);
  // 5. The pairs' first-seen energies, and the witnesses and travels of the pairs and slots
  //    whose nodes are the same (a rebuild by the skin rule: all of them).
  carry_last_list(last_, active.size(), x, y);
  built_triangles_ = tri.size() / 3;
  built_nodes_ = x.size();
  vertex_built_ = vertex_nodes_;
  valid_ = true;
  last_hits_ = kNoHits;
  ++stats_.rebuilds;
}

namespace {

/// A pair with one common node n is a candidate when n is flagged (BroadPhase::build).
bool flagged(const std::vector<std::uint8_t>& flags, std::size_t n) {
  return flags.empty() || n >= flags.size() || flags[n] != 0;
}

}  // namespace

bool Contact::split_changes(std::span<const std::int32_t> tri, std::size_t nodes,
                            std::vector<std::int32_t>& slot_nodes,
                            std::vector<std::int32_t>& origin, std::vector<std::uint8_t>& touched) {
  // Old slots: still active, their nodes the same or re-pointed to a new node (one origin
  // each: a split copies one node).
  const std::size_t n_old = slot_triangle_.size();
  slot_nodes = slot_nodes_;
  origin.assign(nodes - built_nodes_, -1);
  touched.assign(n_old, 0);
  for (std::size_t s = 0; s < n_old; ++s) {
    const auto e = static_cast<std::size_t>(slot_triangle_[s]);
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t n = tri[3 * e + k], o = slot_nodes_[3 * s + k];
      if (n == o) continue;
      if (static_cast<std::size_t>(n) < built_nodes_) return false;
      std::int32_t& og = origin[static_cast<std::size_t>(n) - built_nodes_];
      if (og >= 0 && og != o) return false;
      og = o;
      slot_nodes[3 * s + k] = n;
      touched[s] = 1;
    }
  }
  // Vertex-pair flags only turn on; the old slots at a node newly flagged are touched.
  std::vector<std::uint8_t>& newly = scratch_.newly;
  newly.assign(built_nodes_, 0);
  bool any = false;
  for (std::size_t n = 0; n < built_nodes_; ++n) {
    const bool now = flagged(vertex_nodes_, n), before = flagged(vertex_built_, n);
    if (before && !now) return false;
    newly[n] = static_cast<std::uint8_t>(now && !before);
    any = any || newly[n];
  }
  if (any)
    for (std::size_t s = 0; s < n_old; ++s)
      for (std::size_t k = 0; k < 3; ++k) {
        const auto o = static_cast<std::size_t>(slot_nodes_[3 * s + k]);
        if (o < built_nodes_ && newly[o]) touched[s] = 1;
      }
  return true;
}

bool Contact::update_list(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
                          std::span<const double> x, std::span<const double> y) {
  // A split pass (docs/CONTACT.md §3): the same triangles, nodes appended and
  // triangles re-pointed to them at their origin's position, more triangles active, more
  // nodes flagged. Anything else (a triangle no longer active, a list never built) rebuilds.
  if (!(skin_ > 0) || built_triangles_ != active.size() || x.size() < built_nodes_ ||
      broad_.positions() != slot_triangle_.size() || x_ref_.size() != built_nodes_ ||
      slot_triangle_.empty())
    return false;
  const std::size_t n_old = slot_triangle_.size();
  std::vector<std::int32_t>& slot_of = scratch_.slot_of;  // scratch kept: no allocation a pass
  slot_of.assign(active.size(), -1);
  for (std::size_t s = 0; s < n_old; ++s) {
    const auto e = static_cast<std::size_t>(slot_triangle_[s]);
    if (!active[e]) return false;
    slot_of[e] = static_cast<std::int32_t>(s);
  }
  std::vector<std::int32_t>& slot_nodes = scratch_.slot_nodes;
  std::vector<std::int32_t>& origin = scratch_.origin;
  std::vector<std::uint8_t>& touched = scratch_.touched;
  if (!split_changes(tri, x.size(), slot_nodes, origin, touched)) return false;
  // References: a node of an old slot keeps its own (the boxes in the list were grown about
  // it; node_mark_ flags them); a new node re-pointed from one takes its origin's; every other
  // node is in no box of the list, and takes its current position.
  const auto reference = [&](std::size_t n, std::span<const double> now,
                             const std::vector<double>& ref) {
    if (n < built_nodes_) return node_mark_[n] ? ref[n] : now[n];
    const std::int32_t o = origin[n - built_nodes_];
    return o >= 0 ? ref[static_cast<std::size_t>(o)] : now[n];
  };
  // New slots: the triangles active now, boxes about their nodes' references grown by skin/2.
  std::vector<Box>& boxes = scratch_.boxes;  // the new slots' only: the old keep theirs
  boxes.clear();
  std::vector<std::int32_t>& slots = scratch_.slots;
  slots.assign(slot_triangle_.begin(), slot_triangle_.end());
  const double h = 0.5 * skin_;
  for (std::size_t e = 0; e < active.size(); ++e) {
    if (!active[e] || slot_of[e] >= 0) continue;
    slots.push_back(static_cast<std::int32_t>(e));
    Box b{1e300, 1e300, -1e300, -1e300};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t n = tri[3 * e + k];
      slot_nodes.push_back(n);
      const auto un = static_cast<std::size_t>(n);
      const double rx = reference(un, x, x_ref_), ry = reference(un, y, y_ref_);
      b = {std::min(b.xmin, rx), std::min(b.ymin, ry), std::max(b.xmax, rx), std::max(b.ymax, ry)};
    }
    boxes.push_back({b.xmin - h, b.ymin - h, b.xmax + h, b.ymax + h});
    touched.push_back(1);
  }
  std::vector<std::int32_t>& list = scratch_.list;
  list.clear();
  for (std::size_t s = 0; s < touched.size(); ++s)
    if (touched[s]) list.push_back(static_cast<std::int32_t>(s));
  std::vector<std::int32_t>& added = scratch_.added;
  if (!broad_.update(boxes, slot_nodes, list, vertex_nodes_, added)) return false;
  // Commit: the pairs' first-seen and last energies follow them; the new ones are unseen.
  carry_pairs(added, touched);
  slot_triangle_.swap(slots);
  slot_nodes_.swap(slot_nodes);
  // The references in place: the new nodes' first (they read old ones, which keep theirs).
  x_ref_.resize(x.size());
  y_ref_.resize(y.size());
  for (std::size_t n = built_nodes_; n < x.size(); ++n)
    x_ref_[n] = reference(n, x, x_ref_), y_ref_[n] = reference(n, y, y_ref_);
  for (std::size_t n = 0; n < built_nodes_; ++n)
    if (!node_mark_[n]) x_ref_[n] = x[n], y_ref_[n] = y[n];
  node_mark_.assign(x.size(), 0);
  for (const std::int32_t n : slot_nodes_) node_mark_[static_cast<std::size_t>(n)] = 1;
  nodes_.clear();
  for (std::size_t n = 0; n < x.size(); ++n)
    if (node_mark_[n]) nodes_.push_back(static_cast<std::int32_t>(n));
  built_nodes_ = x.size();
  vertex_built_ = vertex_nodes_;
  valid_ = true;
  last_hits_ = kNoHits;
  ++stats_.updates;
  return true;
}

void Contact::carry_pairs(std::span<const std::int32_t> added,
                          const std::vector<std::uint8_t>& touched) {
  // The old pairs keep their records, moved up past the new ones (spread), which are unseen
  // (first-seen -1), with no energy and awake.
  const std::size_t np = broad_.size();
  [[maybe_unused]] const std::size_t old = np - added.size();
  assert(pair_e0_.size() == old && wake_.size() == old && wake_dx_.size() == old &&
         wake_dy_.size() == old && retry_.size() == old);
  assert(pair_energy_.empty() || pair_energy_.size() == old);
  spread(pair_e0_, added, -1.0);
  if (!pair_energy_.empty()) spread(pair_energy_, added, 0.0);
  spread(wake_, added, 0.0);
  spread(wake_dx_, added, 0.0);
  spread(wake_dy_, added, 0.0);
  spread(retry_, added, std::uint8_t{0});
  // Witnesses too (update_boxes measures the vertices' motion from the last call), except
  // those of a re-pointed slot: a node the witness saw common to both triangles may now be
  // two, which move apart.
  const auto first = broad_.first(), second = broad_.second();
  for (std::size_t k = 0; k < np; ++k) {
    if (!touched[static_cast<std::size_t>(first[k])] && !touched[static_cast<std::size_t>(second[k])])
      continue;
    wake_[k] = wake_dx_[k] = wake_dy_[k] = 0.0;
    retry_[k] = 0;
  }
}

bool Contact::moved_beyond_skin(std::span<const double> x, std::span<const double> y) const {
  const double limit = 0.25 * skin_ * skin_;  // (skin/2)²
  double worst = 0;  // a maximum: the same at every thread count
#pragma omp parallel for schedule(static) reduction(max : worst) if (threaded(nodes_.size()))
  for (std::size_t q = 0; q < nodes_.size(); ++q) {
    const auto n = static_cast<std::size_t>(nodes_[q]);
    const double dx = x[n] - x_ref_[n], dy = y[n] - y_ref_[n];
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return worst > limit;
}

std::size_t Contact::overlapping_boxes() {
  const auto offsets = broad_.offsets();
  const auto second = broad_.second();
  // 1. The candidates whose current boxes overlap, compacted without branches (the test is
  //    unpredictable: most candidates are within the skin but not touching). On threads: the
  //    rows in fixed ranges, each range compacted in place from its first candidate's index,
  //    then the ranges moved together in order: the same list as the serial loop.
  hit_p_.resize(second.size());
  hit_q_.resize(second.size());
  hit_k_.resize(second.size());
  // The last evaluation's energies are those of its hits: zeroed there (not O(candidates))
  // while the list is the one they were numbered in.
  if (last_hits_ <= hit_k_.size() && pair_energy_.size() == second.size())
    for (std::size_t h = 0; h < last_hits_; ++h) pair_energy_[static_cast<std::size_t>(hit_k_[h])] = 0.0;
  else
    pair_energy_.assign(second.size(), 0.0);
  assert(pair_e0_.size() == second.size() && wake_.size() == second.size());
  // In fixed ranges of rows when the work is shared (parallel.hpp), else one.
  const bool share = shared(second.size());
  const std::size_t ranges =
      share ? std::max<std::size_t>(8, static_cast<std::size_t>(omp_get_max_threads())) : 1;
  range_hits_.assign(ranges, 0);
  for_each_index(ranges, 1, share ? second.size() : 0,
                 [&](std::size_t r) { range_hits_[r] = filter_range(r, ranges); });
  return join_ranges(ranges);
}

std::size_t Contact::filter_range(std::size_t r, std::size_t ranges) {
  const auto offsets = broad_.offsets();
  const auto second = broad_.second();
  const Anchor* anchor = anchor_.data();
  const std::size_t rows = offsets.empty() ? 0 : offsets.size() - 1;
  const std::size_t p0 = rows * r / ranges, p1 = rows * (r + 1) / ranges;
  const std::size_t begin = p0 < p1 ? static_cast<std::size_t>(offsets[p0]) : 0;
  // a. The pairs awake (not proven apart by a margin their nodes have not yet travelled:
  //    docs/CONTACT.md §3), compacted without branches: the two slots' anchors and the
  //    pair's witness per candidate.
  std::size_t na = begin;
  for (std::size_t p = p0; p < p1; ++p) {
    const Anchor a = anchor[p];
    for (auto k = static_cast<std::size_t>(offsets[p]);
         k < static_cast<std::size_t>(offsets[p + 1]); ++k) {
      const Anchor& b = anchor[static_cast<std::size_t>(second[k])];
      hit_p_[na] = static_cast<std::int32_t>(p);
      hit_k_[na] = static_cast<std::int32_t>(k);
      const double moved = std::abs(a.x - b.x - wake_dx_[k]) + std::abs(a.y - b.y - wake_dy_[k]) +
                           a.travel + b.travel;
      na += static_cast<std::size_t>(moved >= wake_[k]);
    }
  }
  // b. Of those, the ones whose current boxes overlap, compacted in place (the write index
  //    never passes the read index).
  std::size_t nh = begin;
  for (std::size_t i = begin; i < na; ++i) {
    const std::int32_t p = hit_p_[i], kk = hit_k_[i];
    const auto k = static_cast<std::size_t>(kk);
    const std::int32_t q = second[k];
    const Box& b = boxes_[static_cast<std::size_t>(p)];
    const Box& c = boxes_[static_cast<std::size_t>(q)];
    hit_p_[nh] = p;
    hit_q_[nh] = q;
    hit_k_[nh] = kk;
    const bool hit =
        (b.xmin <= c.xmax) & (c.xmin <= b.xmax) & (b.ymin <= c.ymax) & (c.ymin <= b.ymax);
    pair_e0_[k] = hit ? pair_e0_[k] : 0.0;  // apart: a later overlap is a new contact
    // Apart by a gap g along an axis: they stay apart until what the slots moved apart from
    // a common translation (witness_moved) has grown by g (0.9 g less the anchors'
    // round-off: the gap's and the offsets').
    const double gap = std::max(std::max(c.xmin - b.xmax, b.xmin - c.xmax),
                                std::max(c.ymin - b.ymax, b.ymin - c.ymax));
    const Anchor& ap = anchor[static_cast<std::size_t>(p)];
    const Anchor& aq = anchor[static_cast<std::size_t>(q)];
    const double slack = 1e-14 * (std::abs(ap.x) + std::abs(ap.y) + std::abs(aq.x) + std::abs(aq.y));
    wake_[k] = hit ? wake_[k] : ap.travel + aq.travel + 0.9 * gap - slack;
    wake_dx_[k] = hit ? wake_dx_[k] : ap.x - aq.x;
    wake_dy_[k] = hit ? wake_dy_[k] : ap.y - aq.y;
    nh += static_cast<std::size_t>(hit);
  }
  return nh - begin;
}

std::size_t Contact::join_ranges(std::size_t ranges) {
  const auto offsets = broad_.offsets();
  const std::size_t rows = offsets.empty() ? 0 : offsets.size() - 1;
  std::size_t nh = range_hits_[0];
  for (std::size_t r = 1; r < ranges; ++r) {
    const std::size_t p0 = rows * r / ranges;
    if (range_hits_[r] == 0 || p0 >= rows) continue;
    const auto from = static_cast<std::ptrdiff_t>(offsets[p0]);
    const auto n = static_cast<std::ptrdiff_t>(range_hits_[r]);
    const auto to = static_cast<std::ptrdiff_t>(nh);
    std::copy(hit_p_.begin() + from, hit_p_.begin() + from + n, hit_p_.begin() + to);
    std::copy(hit_q_.begin() + from, hit_q_.begin() + from + n, hit_q_.begin() + to);
    std::copy(hit_k_.begin() + from, hit_k_.begin() + from + n, hit_k_.begin() + to);
    nh += range_hits_[r];
  }
  return nh;
}

namespace {

/// A pair's six vertices relative to the target's first node: the round-off of the
/// barycentrics then scales with the triangles' size, not with their distance from the
/// origin. Read from the slots' copies (update_boxes): two short records, not six nodes of x
/// and y.
void relative_coordinates(const double* ca, const double* cb, double px[6], double py[6]) {
  const double ox = cb[0], oy = cb[3];
  for (int i = 0; i < 3; ++i) {
    px[i] = ca[i] - ox, py[i] = ca[3 + i] - oy;
    px[3 + i] = cb[i] - ox, py[3 + i] = cb[3 + i] - oy;
  }
}

}  // namespace

bool Contact::evaluate_hit(std::size_t h, std::span<const double> vx, std::span<const double> vy, double pt,
                           HitResult& out) {
  const auto sa = static_cast<std::size_t>(hit_p_[h]);
  const auto sb = static_cast<std::size_t>(hit_q_[h]);
  double px[6], py[6];
  relative_coordinates(&slot_xy_[6 * sa], &slot_xy_[6 * sb], px, py);
  const TriangleGeometry gc = triangle_geometry(px, py);
  const TriangleGeometry gt = triangle_geometry(px + 3, py + 3);
  PairForces& p = out.p;
  const auto k = static_cast<std::size_t>(hit_k_[h]);
  out.searched = false;
  if (!contact::pair_forces(gc, gt, pt, p)) {
    pair_e0_[k] = 0.0;  // apart: a later overlap is a new contact
    out.searched = witness(k, sa, sb, px, py);
    return false;
  }
  if (!params_.count_first_overlap && !beyond_first_overlap(k, p)) return false;
  pair_energy_[k] = p.energy;
  add_friction(sa, sb, gc, gt, vx, vy, out);
  return true;
}

bool Contact::witness(std::size_t k, std::size_t sa, std::size_t sb, const double px[6],
                      const double py[6]) {
  // Skipped until its nodes may have moved far enough to touch (0.9 of it, and less an
  // allowance for the coordinates' round-off). A pair without a witness (touching: the two
  // sides of a closed crack) tries again only after kWitnessRetry more rejections, as
  // looking costs about what the rejection does. So does a pair whose last witness lasted
  // kWitnessShort evaluations or fewer (awake and rejected again soon after): in fragmented
  // rock 84 % of the witnesses timed lasted one (docs/CONTACT.md §3), pairs a hair apart whose
  // nodes move farther than that in a step, for which looking saved no rejection.
  const std::uint8_t r = retry_[k];
  if (r != 0 && r < kWitnessStamp) {
    --retry_[k];
    return false;
  }
  const auto now = static_cast<std::uint8_t>(evaluations_ & 0x7f);
  if (r >= kWitnessStamp && static_cast<std::uint8_t>((now - r) & 0x7f) <= kWitnessShort) {
    retry_[k] = kWitnessRetry;
    return false;
  }
  const double* ca = &slot_xy_[6 * sa];
  const double ox = slot_xy_[6 * sb], oy = slot_xy_[6 * sb + 3];
  std::int32_t node[6];
  for (std::size_t i = 0; i < 3; ++i) {
    node[i] = slot_nodes_[3 * sa + i];
    node[3 + i] = slot_nodes_[3 * sb + i];
  }
  {
    // Apart: they stay so until what the slots moved apart from a common translation has
    // grown by their distance (0.9 of it); with a common node by apart_travel, which bounds
    // every vertex's move in that frame. Less the round-off of the relative coordinates and
    // the anchors' offsets.
    double d = apart_distance(px, py);
    if (!(d > 0)) d = apart_travel(px, py, node);
    d = 0.9 * d - 1e-14 * (std::abs(ca[0]) + std::abs(ca[3]) + std::abs(ox) + std::abs(oy));
    if (d > 0) {
      wake_[k] = anchor_[sa].travel + anchor_[sb].travel + d;
      wake_dx_[k] = ca[0] - ox;
      wake_dy_[k] = ca[3] - oy;
      retry_[k] = kWitnessStamp | now;
    } else {
      retry_[k] = kWitnessRetry;
    }
  }
  return true;
}

void Contact::add_friction(std::size_t sa, std::size_t sb, const TriangleGeometry& gc,
                           const TriangleGeometry& gt, std::span<const double> vx,
                           std::span<const double> vy, HitResult& out) const {
  PairForces& p = out.p;
  out.friction = false;
  if (!(params_.friction > 0)) return;
  // Normal force on the contactor, friction at the overlap's centroid X on both triangles
  // (same point: momentum and angular momentum conserved).
  const double nx = p.fx[0] + p.fx[1] + p.fx[2], ny = p.fy[0] + p.fy[1] + p.fy[2];
  const double normal = std::sqrt(nx * nx + ny * ny);
  if (!(normal > 0)) return;
  std::size_t node[6];
  for (int i = 0; i < 3; ++i) {
    node[i] = static_cast<std::size_t>(slot_nodes_[3 * sa + static_cast<std::size_t>(i)]);
    node[3 + i] = static_cast<std::size_t>(slot_nodes_[3 * sb + static_cast<std::size_t>(i)]);
  }
  const double cx = gt.gx + p.mx / p.area, cy = gt.gy + p.my / p.area;
  double vrx = 0, vry = 0;
  for (int i = 0; i < 3; ++i) {
    out.lc[i] = gc.lambda(i, cx, cy);
    out.lt[i] = gt.lambda(i, cx, cy);
    vrx += out.lc[i] * vx[node[i]] - out.lt[i] * vx[node[3 + i]];
    vry += out.lc[i] * vy[node[i]] - out.lt[i] * vy[node[3 + i]];
  }
  friction_force(params_.friction, normal, nx / normal, ny / normal, vrx, vry,
                 params_.slip_velocity, out.ffx, out.ffy);
  out.power = out.ffx * vrx + out.ffy * vry;
  out.friction = true;
  for (int i = 0; i < 3; ++i) {
    p.fx[i] += out.lc[i] * out.ffx;
    p.fy[i] += out.lc[i] * out.ffy;
    p.fx[3 + i] -= out.lt[i] * out.ffx;
    p.fy[3 + i] -= out.lt[i] * out.ffy;
  }
}

void Contact::gather_hit(std::size_t h, const HitResult& r, std::span<double> fx,
                         std::span<double> fy) {
  const auto sa = static_cast<std::size_t>(hit_p_[h]);
  const auto sb = static_cast<std::size_t>(hit_q_[h]);
  std::size_t node[6];
  for (int i = 0; i < 3; ++i) {
    node[i] = static_cast<std::size_t>(slot_nodes_[3 * sa + static_cast<std::size_t>(i)]);
    node[3 + i] = static_cast<std::size_t>(slot_nodes_[3 * sb + static_cast<std::size_t>(i)]);
  }
  ++stats_.in_contact;
  stats_.energy += r.p.energy;
  const std::size_t corner[6] = {3 * sa, 3 * sa + 1, 3 * sa + 2, 3 * sb, 3 * sb + 1, 3 * sb + 2};
  corner_slots_.push_back(hit_p_[h]);
  corner_slots_.push_back(hit_q_[h]);
  if (r.friction) {
    stats_.friction_power_now += r.power;
    for (int i = 0; i < 3; ++i) {
      friction_fx_[node[i]] += r.lc[i] * r.ffx;
      friction_fy_[node[i]] += r.lc[i] * r.ffy;
      friction_fx_[node[3 + i]] -= r.lt[i] * r.ffx;
      friction_fy_[node[3 + i]] -= r.lt[i] * r.ffy;
      corner_ffx_[corner[i]] += r.lc[i] * r.ffx;
      corner_ffy_[corner[i]] += r.lc[i] * r.ffy;
      corner_ffx_[corner[3 + i]] -= r.lt[i] * r.ffx;
      corner_ffy_[corner[3 + i]] -= r.lt[i] * r.ffy;
    }
  }
  for (int i = 0; i < 6; ++i) {
    fx[node[i]] += r.p.fx[i];
    fy[node[i]] += r.p.fy[i];
    corner_fx_[corner[i]] += r.p.fx[i];
    corner_fy_[corner[i]] += r.p.fy[i];
  }
}

void Contact::clear_corner_forces() {
  const std::size_t n = 3 * slot_triangle_.size();
  if (last_hits_ == kNoHits || corner_fx_.size() != n) {
    for (auto* c : {&corner_fx_, &corner_fy_, &corner_ffx_, &corner_ffy_}) c->assign(n, 0.0);
  } else {
    for (const std::int32_t s : corner_slots_)
      for (std::size_t c = 3 * static_cast<std::size_t>(s), e = c + 3; c < e; ++c)
        corner_fx_[c] = corner_fy_[c] = corner_ffx_[c] = corner_ffy_[c] = 0.0;
  }
  corner_slots_.clear();
}

void Contact::pair_forces(std::span<const double> vx, std::span<const double> vy,
                          double thickness, std::span<double> fx, std::span<double> fy) {
  const double pt = params_.penalty * thickness;
  ++evaluations_;  // the witnesses' clock (witness)
  clear_corner_forces();  // before overlapping_boxes renumbers the hits
  const std::size_t nh = overlapping_boxes();
  stats_.tested = nh;
  last_hits_ = nh;
  // 2. The narrow phase on those, in blocks: each hit's forces into its own slot (threads
  //    write no common place: a pair's first-seen and last energy are its own), then the
  //    slots gathered to the nodes in hit order, the sums in that order too: the same bits at
  //    every thread count as the serial loop (docs/CONTACT.md §12).
  for (std::size_t h0 = 0; h0 < nh; h0 += kHitBlock) {
    const std::size_t n = std::min(kHitBlock, nh - h0);
    results_.resize(n);
    touching_.resize(n);
    for_each_index(n, kTaskGrain, n, [&](std::size_t i) {
      touching_[i] = evaluate_hit(h0 + i, vx, vy, pt, results_[i]) ? 1 : 0;
    });
    for (std::size_t i = 0; i < n; ++i) {
      if (touching_[i]) gather_hit(h0 + i, results_[i], fx, fy);
      stats_.witness_searches += results_[i].searched ? 1 : 0;
    }
  }
}

bool Contact::beyond_first_overlap(std::size_t k, PairForces& p) {
  // E_eff = (sqrt(E) - sqrt(E0))² for E > E0, else 0 (docs/CONTACT.md §11): the energy of the
  // penetration beyond the first-seen one (E grows as the square of a penetration depth), whose
  // gradient is (1 - sqrt(E0 / E)) grad E, continuous at E = E0. E0 follows E down (the least
  // overlap since the pair was first seen), which changes nothing where E_eff is 0.
  double& e0 = pair_e0_[k];
  if (e0 < 0) e0 = p.energy;  // first seen: its overlap is not energy
  if (p.energy <= e0) {
    e0 = p.energy;
    return false;
  }
  if (e0 == 0) return true;
  const double s = 1.0 - std::sqrt(e0 / p.energy);
  for (int i = 0; i < 6; ++i) p.fx[i] *= s, p.fy[i] *= s;
  p.energy *= s * s;
  return true;
}

double Contact::take_pair_energy(std::int32_t e) {
  double taken = 0;
  if (pair_energy_.size() != broad_.size()) return taken;
  for (std::size_t k = 0; k < pair_energy_.size(); ++k) {
    if (pair_energy_[k] == 0) continue;
    const std::int32_t a = slot_triangle_[static_cast<std::size_t>(broad_.first()[k])];
    const std::int32_t b = slot_triangle_[static_cast<std::size_t>(broad_.second()[k])];
    if (a != e && b != e) continue;
    taken += pair_energy_[k];
    pair_energy_[k] = 0;
  }
  stats_.energy -= taken;
  return taken;
}

double Contact::previous_friction_power(std::span<const double> vx,
                                        std::span<const double> vy) const {
  assert(vx.size() >= friction_fx_.size() && vy.size() >= friction_fy_.size());
  double power = 0;
  for (std::size_t n = 0; n < friction_fx_.size(); ++n)
    power += friction_fx_[n] * vx[n] + friction_fy_[n] * vy[n];
  return power;
}

void Contact::wall_forces(std::span<const double> x, std::span<const double> y,
                          std::span<const double> vx, std::span<const double> vy, double thickness,
                          std::span<double> fx, std::span<double> fy) {
  const double k = params_.penalty * thickness;  // N/m: the node's spring behind the wall
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Wall& wall = walls_[w];
    double sx = 0, sy = 0;
    for (const std::int32_t node : nodes_) {
      const auto n = static_cast<std::size_t>(node);
      const double d = (x[n] - wall.px) * wall.nx + (y[n] - wall.py) * wall.ny;  // gap
      if (d >= 0) continue;
      ++stats_.wall_nodes;
      const double normal = -k * d;  // > 0, along +n
      double gx = normal * wall.nx, gy = normal * wall.ny;
      stats_.wall_energy += 0.5 * k * d * d;
      if (params_.friction > 0) {
        double ffx, ffy;
        friction_force(params_.friction, normal, wall.nx, wall.ny, vx[n], vy[n],
                       params_.slip_velocity, ffx, ffy);
        stats_.friction_power_now += ffx * vx[n] + ffy * vy[n];
        friction_fx_[n] += ffx;
        friction_fy_[n] += ffy;
        gx += ffx;
        gy += ffy;
      }
      fx[n] += gx;
      fy[n] += gy;
      sx += gx;
      sy += gy;
    }
    wall_force_[w] = {sx, sy};
  }
}

void Contact::add_forces(std::span<const std::int32_t> tri, std::span<const std::uint8_t> active,
                         std::span<const double> x, std::span<const double> y,
                         std::span<const double> vx, std::span<const double> vy, double thickness,
                         std::span<double> fx, std::span<double> fy) {
  assert(tri.size() == 3 * active.size());
  assert(y.size() == x.size() && vx.size() == x.size() && vy.size() == x.size());
  assert(fx.size() == x.size() && fy.size() == x.size());
  assert(thickness > 0);
  const std::size_t rebuilds = stats_.rebuilds, updates = stats_.updates;
  stats_ = Statistics{};
  stats_.rebuilds = rebuilds;
  stats_.updates = updates;
  // Rebuild rule: first call, invalidate(), a changed mesh, or a node moved > skin/2; after
  // a split pass (nodes appended) the list is updated in place instead when it can be
  // (update_list), then the skin rule applies to it as to a build.
  const bool changed = !valid_ || built_triangles_ != active.size() || built_nodes_ != x.size();
  const bool updated = changed && x.size() > built_nodes_ && update_list(tri, active, x, y);
  if ((changed && !updated) || moved_beyond_skin(x, y))
    rebuild(tri, active, x, y);
  else
    update_boxes(x, y, true);
  stats_.triangles = slot_triangle_.size();
  stats_.candidates = broad_.size();
  // The last forces' friction at these velocities: the half kick after their evaluation.
  const double power_before = previous_friction_power(vx, vy);
  if (params_.friction > 0) {
    friction_fx_.assign(x.size(), 0.0);
    friction_fy_.assign(x.size(), 0.0);
  }
  pair_forces(vx, vy, thickness, fx, fy);
  wall_forces(x, y, vx, vy, thickness, fx, fy);
  stats_.friction_power = 0.5 * (power_before + stats_.friction_power_now);
  corners_kept_ = true;
}

void Contact::first_seen_of_new_pairs(std::span<const std::int32_t> added, double pt) {
  const auto first = broad_.first(), second = broad_.second();
  for (const std::int32_t pair : added) {
    const auto k = static_cast<std::size_t>(pair);
    assert(pair_e0_[k] < 0);
    const auto p = static_cast<std::size_t>(first[k]), q = static_cast<std::size_t>(second[k]);
    if (!overlap(boxes_[p], boxes_[q])) {
      pair_e0_[k] = 0.0;  // as overlapping_boxes (its branch-free form of the test): apart
      continue;
    }
    double px[6], py[6];
    relative_coordinates(&slot_xy_[6 * p], &slot_xy_[6 * q], px, py);
    PairForces f;
    // as evaluate_hit and beyond_first_overlap: 0 apart, else the overlap's energy
    pair_e0_[k] = contact::pair_forces(triangle_geometry(px, py), triangle_geometry(px + 3, py + 3),
                                       pt, f)
                      ? f.energy
                      : 0.0;
  }
}

bool Contact::repoint_after_split(std::span<const std::int32_t> tri,
                                  std::span<const std::uint8_t> active, std::span<const double> x,
                                  std::span<const double> y, std::span<const double> vx,
                                  std::span<const double> vy, double thickness,
                                  std::span<double> fx, std::span<double> fy) {
  assert(fx.size() == x.size() && fy.size() == x.size() && vx.size() == x.size());
  // Walls act on nodes (a copy behind one is pushed on its own): evaluated again.
  if (!corners_kept_ || !walls_.empty() || params_.count_first_overlap || x.size() <= built_nodes_ ||
      corner_fx_.size() != 3 * slot_triangle_.size())
    return false;
  if (slot_xy_.size() != 2 * slot_nodes_.size()) return false;
  bool still = true;  // the slots where the last call saw them
  for (std::size_t s = 0; s < slot_triangle_.size(); ++s)
    for (std::size_t v = 0; v < 3; ++v) {
      const auto n = static_cast<std::size_t>(slot_nodes_[3 * s + v]);
      still &= slot_xy_[6 * s + v] == x[n] && slot_xy_[6 * s + 3 + v] == y[n];
    }
  if (!still) return false;
  const std::size_t n_old = slot_triangle_.size();
  const double power_before = previous_friction_power(vx, vy);  // as add_forces
  if (!update_list(tri, active, x, y)) return false;
  // The old slots' nodes: update_list swapped them into its scratch.
  const std::vector<std::int32_t>& before = scratch_.slot_nodes;
  assert(before.size() == 3 * n_old);
  // The appended slots' boxes and coordinates; the old ones did not move (update_boxes
  // would add a travel of exactly 0 and write the same boxes).
  update_boxes(x, y, true, n_old);
  if (params_.friction > 0) {
    friction_fx_.resize(x.size(), 0.0);
    friction_fy_.resize(x.size(), 0.0);
  }
  for (std::size_t c = 0; c < before.size(); ++c) {
    const auto o = static_cast<std::size_t>(before[c]);
    const auto n = static_cast<std::size_t>(slot_nodes_[c]);
    if (o == n) continue;
    fx[o] -= corner_fx_[c], fy[o] -= corner_fy_[c];
    fx[n] += corner_fx_[c], fy[n] += corner_fy_[c];
    if (params_.friction > 0) {
      friction_fx_[o] -= corner_ffx_[c], friction_fy_[o] -= corner_ffy_[c];
      friction_fx_[n] += corner_ffx_[c], friction_fy_[n] += corner_ffy_[c];
    }
  }
  for (auto* c : {&corner_fx_, &corner_fy_, &corner_ffx_, &corner_ffy_})
    c->resize(3 * slot_triangle_.size(), 0.0);  // the new slots: no pair with a force yet
  first_seen_of_new_pairs(scratch_.added, params_.penalty * thickness);
  stats_.triangles = slot_triangle_.size();
  stats_.candidates = broad_.size();
  stats_.friction_power = 0.5 * (power_before + stats_.friction_power_now);
  return true;
}

}  // namespace blast::solid::contact
