#include "solid_solver/mesh/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace blast::solid::mesh {

std::int32_t Mesh::add_node(double px, double py) {
  x.push_back(px);
  y.push_back(py);
  return static_cast<std::int32_t>(x.size() - 1);
}

std::string_view side_name(Side s) {
  switch (s) {
    case Side::left:
      return "left";
    case Side::right:
      return "right";
    case Side::bottom:
      return "bottom";
    case Side::top:
      return "top";
    case Side::hole:
      return "hole";
    case Side::other:
      return "other";
    case Side::crack:
      return "crack";
  }
  return "?";
}

Box bounding_box(const Mesh& m) {
  assert(m.nodes() > 0);
  const auto [xmin, xmax] = std::minmax_element(m.x.begin(), m.x.end());
  const auto [ymin, ymax] = std::minmax_element(m.y.begin(), m.y.end());
  return {*xmin, *ymin, *xmax, *ymax};
}

void make_counter_clockwise(Mesh& m, std::string_view origin) {
  for (std::size_t e = 0; e < m.triangles(); ++e) {
    const auto [i, j, k] = m.triangle(e);
    const double a2 = (m.x[j] - m.x[i]) * (m.y[k] - m.y[i]) - (m.x[k] - m.x[i]) * (m.y[j] - m.y[i]);
    if (a2 == 0.0 || !std::isfinite(a2))
      throw std::invalid_argument(
          fmt::format("{}: triangle {} (nodes {}, {}, {}) has zero area: the mesh is degenerate",
                      origin, e, i, j, k));
    if (a2 < 0) std::swap(m.tri[3 * e + 1], m.tri[3 * e + 2]);
  }
}

namespace {

struct SideTest {
  Box box;
  double tol;
  bool on(Side s, double px, double py) const {
    switch (s) {
      case Side::left:
        return std::abs(px - box.xmin) <= tol;
      case Side::right:
        return std::abs(px - box.xmax) <= tol;
      case Side::bottom:
        return std::abs(py - box.ymin) <= tol;
      case Side::top:
        return std::abs(py - box.ymax) <= tol;
      default:
        return false;
    }
  }
};

SideTest side_test(const Mesh& m) {
  const Box b = bounding_box(m);
  return {b, 1e-9 * std::max(b.xmax - b.xmin, b.ymax - b.ymin)};
}

}  // namespace

BoundaryEdges boundary_edges(const Mesh& m, const std::function<bool(double, double)>& is_hole) {
  // Every directed edge of every triangle, keyed by its undirected node pair; an edge seen
  // once is on the boundary.
  struct Half {
    std::uint64_t key;
    std::int32_t a, b, tri;
  };
  std::vector<Half> half;
  half.reserve(3 * m.triangles());
  for (std::size_t e = 0; e < m.triangles(); ++e) {
    const auto t = m.triangle(e);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = t[static_cast<std::size_t>(k)],
                         b = t[static_cast<std::size_t>((k + 1) % 3)];
      const auto lo = static_cast<std::uint64_t>(std::min(a, b));
      const auto hi = static_cast<std::uint64_t>(std::max(a, b));
      half.push_back({(lo << 32) | hi, a, b, static_cast<std::int32_t>(e)});
    }
  }
  std::sort(half.begin(), half.end(), [](const Half& p, const Half& q) { return p.key < q.key; });
  const SideTest st = side_test(m);
  BoundaryEdges out;
  for (std::size_t k = 0; k < half.size();) {
    std::size_t l = k + 1;
    while (l < half.size() && half[l].key == half[k].key) ++l;
    if (l - k == 1) {
      const Half& h = half[k];
      out.a.push_back(h.a);
      out.b.push_back(h.b);
      out.triangle.push_back(h.tri);
      Side side = Side::other;
      bool found = false;
      for (Side s : {Side::left, Side::right, Side::bottom, Side::top})
        if (st.on(s, m.x[h.a], m.y[h.a]) && st.on(s, m.x[h.b], m.y[h.b])) {
          side = s;
          found = true;
          break;
        }
      if (!found && is_hole && is_hole(0.5 * (m.x[h.a] + m.x[h.b]), 0.5 * (m.y[h.a] + m.y[h.b])))
        side = Side::hole;
      out.side.push_back(side);
    }
    k = l;
  }
  return out;
}

std::vector<std::uint8_t> nodes_on_side(const Mesh& m, Side s) {
  const SideTest st = side_test(m);
  std::vector<std::uint8_t> on(m.nodes(), 0);
  for (std::size_t n = 0; n < m.nodes(); ++n) on[n] = st.on(s, m.x[n], m.y[n]) ? 1 : 0;
  return on;
}

Mesh structured_rectangle(double x0, double y0, double lx, double ly, int nx, int ny) {
  assert(nx > 0 && ny > 0);
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.add_node(x0 + lx * i / nx, y0 + ly * j / ny);
  auto id = [nx](int i, int j) { return static_cast<std::int32_t>(i + (nx + 1) * j); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::int32_t n00 = id(i, j), n10 = id(i + 1, j), n01 = id(i, j + 1),
                         n11 = id(i + 1, j + 1);
      if ((i + j) % 2 == 0) {
        m.tri.insert(m.tri.end(), {n00, n10, n11, n00, n11, n01});
      } else {
        m.tri.insert(m.tri.end(), {n00, n10, n01, n10, n11, n01});
      }
    }
  return m;
}

namespace {

std::uint32_t spread_bits(std::uint32_t v) {  // 16 bits -> every other bit of 32
  v &= 0xffff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

struct MortonKey {
  Box box;
  double sx, sy;
  explicit MortonKey(const Box& b) : box(b) {
    const double span = std::max(b.xmax - b.xmin, b.ymax - b.ymin);
    sx = sy = span > 0 ? 65535.0 / span : 0.0;
  }
  std::uint32_t operator()(double px, double py) const {
    const auto ix = static_cast<std::uint32_t>(std::clamp((px - box.xmin) * sx, 0.0, 65535.0));
    const auto iy = static_cast<std::uint32_t>(std::clamp((py - box.ymin) * sy, 0.0, 65535.0));
    return spread_bits(ix) | (spread_bits(iy) << 1);
  }
};

}  // namespace

void reorder_morton(Mesh& m) {
  if (m.nodes() == 0) return;
  const MortonKey key(bounding_box(m));
  const std::size_t nn = m.nodes(), nt = m.triangles();
  std::vector<std::uint32_t> nkey(nn);
  for (std::size_t n = 0; n < nn; ++n) nkey[n] = key(m.x[n], m.y[n]);
  std::vector<std::int32_t> order(nn);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t p, std::int32_t q) {
    return nkey[static_cast<std::size_t>(p)] < nkey[static_cast<std::size_t>(q)];
  });
  std::vector<std::int32_t> new_id(nn);
  Mesh r;
  r.x.resize(nn);
  r.y.resize(nn);
  for (std::size_t k = 0; k < nn; ++k) {
    const auto old = static_cast<std::size_t>(order[k]);
    new_id[old] = static_cast<std::int32_t>(k);
    r.x[k] = m.x[old];
    r.y[k] = m.y[old];
  }
  std::vector<std::uint32_t> tkey(nt);
  for (std::size_t e = 0; e < nt; ++e) {
    const auto [i, j, k] = m.triangle(e);
    tkey[e] = key((m.x[i] + m.x[j] + m.x[k]) / 3, (m.y[i] + m.y[j] + m.y[k]) / 3);
  }
  std::vector<std::size_t> torder(nt);
  std::iota(torder.begin(), torder.end(), std::size_t{0});
  std::stable_sort(torder.begin(), torder.end(),
                   [&](std::size_t p, std::size_t q) { return tkey[p] < tkey[q]; });
  r.tri.resize(m.tri.size());
  for (std::size_t k = 0; k < nt; ++k)
    for (std::size_t c = 0; c < 3; ++c)
      r.tri[3 * k + c] = new_id[static_cast<std::size_t>(m.tri[3 * torder[k] + c])];
  m = std::move(r);
}

}  // namespace blast::solid::mesh
