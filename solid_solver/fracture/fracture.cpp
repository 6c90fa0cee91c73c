#include "solid_solver/fracture/fracture.hpp"

#include "solid_solver/contact/contact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace blast::solid::fracture {

namespace {

std::uint64_t key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b)));
  const auto hi = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::max(a, b)));
  return (lo << 32) | hi;
}

std::int32_t node_of(const mesh::Mesh& m, std::size_t t, std::size_t l) {
  return m.tri[3 * t + l % 3];
}

/// Local index of the edge {u, v} in triangle t (edge l runs from local l to l+1), or 3.
std::size_t local_edge(const mesh::Mesh& m, std::size_t t, std::int32_t u, std::int32_t v) {
  for (std::size_t l = 0; l < 3; ++l) {
    const std::int32_t a = node_of(m, t, l), b = node_of(m, t, l + 1);
    if ((a == u && b == v) || (a == v && b == u)) return l;
  }
  return 3;
}

double twice_area(const fem::Solid& s, std::size_t t) {
  const auto [i, j, k] = s.mesh().triangle(t);
  return (s.x[j] - s.x[i]) * (s.y[k] - s.y[i]) - (s.x[k] - s.x[i]) * (s.y[j] - s.y[i]);
}

struct UnionFind {
  std::vector<std::int32_t> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  std::int32_t find(std::int32_t a) {
    while (p[static_cast<std::size_t>(a)] != a)
      a = p[static_cast<std::size_t>(a)] =
          p[static_cast<std::size_t>(p[static_cast<std::size_t>(a)])];
    return a;
  }
  void unite(std::int32_t a, std::int32_t b) { p[static_cast<std::size_t>(find(a))] = find(b); }
};

constexpr double kAlignTolerance = 0.2;  // |cos| within which edges count as equally aligned
constexpr double kCoverAlignment = 0.5;  // an existing crack within 60° carries the opening

}  // namespace

Fracture::Fracture(fem::Solid& s, const Params& p, mesh::BoundaryEdges boundary,
                   const std::array<bool, mesh::kSides>& wet)
    : solid_(s), params_(p), boundary_(std::move(boundary)), wet_sides_(wet) {
  const std::size_t nt = s.triangles();
  cracks_.resize(nt, p.tensile_strength);
  cracks_.fracture_energy = p.fracture_energy;
  cracks_.split_at = p.split_at;
  cracks_.ready.reserve(256);
  s.set_fracture(&cracks_);
  const mesh::Mesh& m = s.mesh();
  node_tris_.resize(s.nodes());
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t l = 0; l < 3; ++l)
      node_tris_[static_cast<std::size_t>(node_of(m, t, l))].push_back(
          static_cast<std::int32_t>(t));
  edge_mask_.assign(nt, 0);
  face_mask_.assign(nt, 0);
  for (std::size_t k = 0; k < boundary_.size(); ++k) {
    const auto t = static_cast<std::size_t>(boundary_.triangle[k]);
    const std::size_t l = local_edge(m, t, boundary_.a[k], boundary_.b[k]);
    assert(l < 3 && node_of(m, t, l) == boundary_.a[k]);
    boundary_local_.push_back(static_cast<std::uint8_t>(l));
    boundary_wet_.push_back(wet[static_cast<std::size_t>(boundary_.side[k])] ? 1 : 0);
    edge_mask_[t] |= static_cast<std::uint8_t>(1u << l);
    if (boundary_.side[k] == mesh::Side::crack) face_mask_[t] |= static_cast<std::uint8_t>(1u << l);
  }
  refresh_wetted();
  // docs/PHYSICS.md §1.2: the crack band needs h < 2 E G_f / f_t² (else the local law snaps back).
  const double young = p.young > 0 ? p.young : s.lame().lambda + 2 * s.lame().mu;
  size_limit_ = 2 * young * p.fracture_energy / (p.tensile_strength * p.tensile_strength);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t l = 0; l < 3; ++l) {
      const auto a = static_cast<std::size_t>(node_of(m, t, l));
      const auto b = static_cast<std::size_t>(node_of(m, t, l + 1));
      largest_ = std::max(largest_, std::hypot(m.x[b] - m.x[a], m.y[b] - m.y[a]));
    }
  if (largest_ > size_limit_)
    warning_ = fmt::format(
        "solid.fracture: elements up to {:.4g} m exceed the crack-band bound 2 E G_f / f_t^2 = "
        "{:.4g} m (E = {:.4g} Pa, G_f = {:.4g} N/m, f_t = {:.4g} Pa): the softening of the "
        "largest elements snaps back and they dissipate more than G_f; refine the mesh "
        "(solid.mesh.element_size) or lower tensile_strength",
        largest_, size_limit_, young, p.fracture_energy, p.tensile_strength);
}

Fracture::~Fracture() {
  solid_.set_fracture(nullptr);
}

std::size_t Fracture::triangles_with_edge(std::int32_t a, std::int32_t b) const {
  std::size_t n = 0;
  for (const std::int32_t t : node_tris_[static_cast<std::size_t>(a)])
    if (local_edge(solid_.mesh(), static_cast<std::size_t>(t), a, b) < 3) ++n;
  return n;
}

bool Fracture::on_crack_or_boundary(std::int32_t n) const {
  return touches(n, edge_mask_);
}

bool Fracture::on_crack(std::int32_t n) const {
  return touches(n, face_mask_);
}

bool Fracture::touches(std::int32_t n, const std::vector<std::uint8_t>& mask) const {
  const mesh::Mesh& m = solid_.mesh();
  for (const std::int32_t t : node_tris_[static_cast<std::size_t>(n)])
    for (std::size_t l = 0; l < 3; ++l) {
      const std::int32_t a = node_of(m, static_cast<std::size_t>(t), l);
      const std::int32_t b = node_of(m, static_cast<std::size_t>(t), l + 1);
      if (a != n && b != n) continue;
      if ((mask[static_cast<std::size_t>(t)] >> l & 1u) || pending_.count(key(a, b))) return true;
    }
  return false;
}

bool Fracture::covered(std::size_t e, double ncx, double ncy) const {
  // The triangle lies beside an aligned crack ending at one of its nodes that does not run
  // into it: that crack takes the opening, a second parallel crack would cut a sliver off.
  const mesh::Mesh& m = solid_.mesh();
  const auto& x = solid_.x;
  const auto& y = solid_.y;
  for (std::size_t l = 0; l < 3; ++l) {
    const std::int32_t v = node_of(m, e, l), p = node_of(m, e, l + 1), q = node_of(m, e, l + 2);
    const auto vi = static_cast<std::size_t>(v);
    const double ux = x[static_cast<std::size_t>(p)] - x[vi],
                 uy = y[static_cast<std::size_t>(p)] - y[vi];
    const double wx = x[static_cast<std::size_t>(q)] - x[vi],
                 wy = y[static_cast<std::size_t>(q)] - y[vi];
    for (const std::int32_t t : node_tris_[vi])
      for (std::size_t c = 0; c < 3; ++c) {
        const std::int32_t o = node_of(m, static_cast<std::size_t>(t), c);
        if (o == v) continue;
        const std::size_t le = local_edge(m, static_cast<std::size_t>(t), v, o);
        const bool crack =
            pending_.count(key(v, o)) || (face_mask_[static_cast<std::size_t>(t)] >> le & 1u);
        if (!crack) continue;
        const double dx = x[vi] - x[static_cast<std::size_t>(o)],
                     dy = y[vi] - y[static_cast<std::size_t>(o)];
        const double len = std::hypot(dx, dy);
        if (std::abs(dx * ncx + dy * ncy) > kCoverAlignment * len) continue;
        // inside the wedge at v, or along one of its edges within ~3° (deformation)
        const double eps = 0.05 * len;
        const bool enters = ux * dy - uy * dx >= -eps * std::hypot(ux, uy) &&
                            dx * wy - dy * wx >= -eps * std::hypot(wx, wy);
        if (!enters) return true;
      }
  }
  return false;
}

void Fracture::choose_edge(std::size_t e) {
  const mesh::Mesh& m = solid_.mesh();
  const fem::ElementData el = solid_.elements();
  double F[4];
  fem::deformation_gradient(el, e, solid_.x.data(), solid_.y.data(), F);
  // The crack normal in the current configuration: n = cof(F) N (normals map with F⁻ᵀ).
  double ncx = F[3] * cracks_.nx[e] - F[2] * cracks_.ny[e];
  double ncy = -F[1] * cracks_.nx[e] + F[0] * cracks_.ny[e];
  const double nl = std::hypot(ncx, ncy);
  ncx /= nl;
  ncy /= nl;
  double score[3], best_all = 2;
  for (std::size_t l = 0; l < 3; ++l) {
    const auto a = static_cast<std::size_t>(node_of(m, e, l)),
               b = static_cast<std::size_t>(node_of(m, e, l + 1));
    const double dx = solid_.x[b] - solid_.x[a], dy = solid_.y[b] - solid_.y[a];
    score[l] = std::abs(dx * ncx + dy * ncy) / std::hypot(dx, dy);  // 0: along the crack
    best_all = std::min(best_all, score[l]);
  }
  int best = -1;
  bool best_continues = false;
  for (std::size_t l = 0; l < 3; ++l) {
    const std::int32_t a = node_of(m, e, l), b = node_of(m, e, l + 1);
    const bool face = face_mask_[e] >> l & 1u, pend = pending_.count(key(a, b)) > 0;
    if ((face || pend) && score[l] <= best_all + kAlignTolerance) return;  // already cracked
  }
  if (covered(e, ncx, ncy)) {
    // Beside a crack; but when one of its edges joins two crack tips (cracks grown towards
    // each other on neighbouring lines of the band), it cuts that edge to link them.
    int join = -1;
    for (std::size_t l = 0; l < 3; ++l) {
      const std::int32_t a = node_of(m, e, l), b = node_of(m, e, l + 1);
      if (edge_mask_[e] >> l & 1u || pending_.count(key(a, b)) || !on_crack(a) || !on_crack(b))
        continue;
      if (join < 0 || score[l] < score[static_cast<std::size_t>(join)]) join = static_cast<int>(l);
    }
    if (join >= 0)
      mark_edge(node_of(m, e, static_cast<std::size_t>(join)),
                node_of(m, e, static_cast<std::size_t>(join) + 1));
    return;
  }
  double best_score = 2;
  for (std::size_t l = 0; l < 3; ++l) {
    if (edge_mask_[e] >> l & 1u) continue;  // a free edge already
    if (score[l] < best_score) best_score = score[l];
  }
  for (std::size_t l = 0; l < 3; ++l) {
    if (edge_mask_[e] >> l & 1u || score[l] > best_score + kAlignTolerance) continue;
    const std::int32_t a = node_of(m, e, l), b = node_of(m, e, l + 1);
    const bool cont = on_crack_or_boundary(a) || on_crack_or_boundary(b);
    const bool better =
        best < 0 || (cont && !best_continues) ||
        (cont == best_continues && score[l] < score[static_cast<std::size_t>(best)]);
    if (better) best = static_cast<int>(l), best_continues = cont;
  }
  if (best >= 0)
    mark_edge(node_of(m, e, static_cast<std::size_t>(best)),
              node_of(m, e, static_cast<std::size_t>(best) + 1));
}

bool Fracture::mark_edge(std::int32_t a, std::int32_t b) {
  if (pending_.count(key(a, b)) || triangles_with_edge(a, b) != 2) return false;
  pending_.insert(key(a, b));
  touched_.push_back(a);
  touched_.push_back(b);
  return true;
}

std::vector<std::vector<std::int32_t>> Fracture::fan_groups(std::int32_t n) const {
  const mesh::Mesh& m = solid_.mesh();
  const auto& fan = node_tris_[static_cast<std::size_t>(n)];
  UnionFind uf(fan.size());
  for (std::size_t i = 0; i < fan.size(); ++i)
    for (std::size_t j = i + 1; j < fan.size(); ++j)
      for (std::size_t c = 0; c < 3; ++c) {
        const std::int32_t o = node_of(m, static_cast<std::size_t>(fan[i]), c);
        if (o == n || local_edge(m, static_cast<std::size_t>(fan[j]), n, o) == 3) continue;
        if (!pending_.count(key(n, o)))  // an uncracked shared edge joins the two
          uf.unite(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
      }
  std::vector<std::vector<std::int32_t>> groups;
  std::vector<std::int32_t> slot(fan.size(), -1);
  for (std::size_t i = 0; i < fan.size(); ++i) {
    const auto r = static_cast<std::size_t>(uf.find(static_cast<std::int32_t>(i)));
    if (slot[r] < 0) slot[r] = static_cast<std::int32_t>(groups.size()), groups.emplace_back();
    groups[static_cast<std::size_t>(slot[r])].push_back(fan[i]);
  }
  return groups;
}

SplitReport Fracture::split(double t) {
  SplitReport r;
  if (cracks_.ready.empty()) return r;
  std::sort(cracks_.ready.begin(), cracks_.ready.end());  // deterministic order
  for (const std::int32_t e : cracks_.ready) choose_edge(static_cast<std::size_t>(e));
  cracks_.ready.clear();
  return split_marked(t);
}

SplitReport Fracture::split_marked(double t) {
  SplitReport r;
  r.cracked_edges = touched_.size() / 2;
  if (touched_.empty()) return r;
  const SplitReport s = split_nodes(t);
  r.new_nodes = s.new_nodes;
  r.new_faces = s.new_faces;
  return r;
}

SplitReport Fracture::split_nodes(double t) {
  SplitReport r;
  std::vector<std::int32_t> work(touched_.rbegin(), touched_.rend()), split;
  touched_.clear();
  const mesh::Mesh& m = solid_.mesh();
  while (!work.empty()) {
    const std::int32_t n = work.back();
    work.pop_back();
    auto groups = fan_groups(n);
    if (groups.size() < 2) continue;
    split.push_back(n);
    for (std::size_t g = 1; g < groups.size(); ++g) {
      const std::int32_t nn = solid_.split_node(n, groups[g]);
      auto& fan = node_tris_[static_cast<std::size_t>(n)];
      for (const std::int32_t tr : groups[g]) fan.erase(std::find(fan.begin(), fan.end(), tr));
      node_tris_.push_back(groups[g]);
      split.push_back(nn);
      ++r.new_nodes;
      assert(check_fan(solid_, nn, node_tris_.back()).empty());
    }
    assert(check_fan(solid_, n, node_tris_[static_cast<std::size_t>(n)]).empty());
    // The neighbours' fans may now fall apart too (a path reaching the boundary).
    for (const auto& g : groups)
      for (const std::int32_t tr : g)
        for (std::size_t c = 0; c < 3; ++c) {
          const std::int32_t o = node_of(m, static_cast<std::size_t>(tr), c);
          if (o != n && pending_.count(key(n, o)) == 0) continue;
          if (o != n) work.push_back(o);
        }
  }
  split_nodes_ += r.new_nodes;
  if (!split.empty()) {
    refresh_boundary(split, r);
    if (contact::Contact* c = solid_.contact()) c->set_vertex_pair_nodes(crack_nodes());
    solid_.mesh_changed();  // contact: the search switches on, candidates rebuilt
    // Internal forces moved with the triangles; the load and contact taken again. The
    // wetted faces and the load's edges are refreshed on the load's thread, beside the
    // contact's update on a threaded mesh (docs/SOLID.md, "Contact beside the forces"):
    // they read the new boundary, which the contact does not need.
    solid_.refresh_boundary_forces(t, [this] {
      refresh_wetted();
      if (load_ != nullptr) load_->set_edges(gas_boundary());
    });
  }
  return r;
}

void Fracture::refresh_boundary(const std::vector<std::int32_t>& split, SplitReport& r) {
  const mesh::Mesh& m = solid_.mesh();
  for (std::size_t k = 0; k < boundary_.size(); ++k) {  // re-point the edges of moved triangles
    const auto t = static_cast<std::size_t>(boundary_.triangle[k]);
    boundary_.a[k] = node_of(m, t, boundary_local_[k]);
    boundary_.b[k] = node_of(m, t, boundary_local_[k] + 1u);
  }
  for (const std::int32_t n : split)
    for (const std::int32_t tr : node_tris_[static_cast<std::size_t>(n)]) {
      const auto t = static_cast<std::size_t>(tr);
      for (std::size_t l = 0; l < 3; ++l) {
        const std::int32_t a = node_of(m, t, l), b = node_of(m, t, l + 1);
        if ((a != n && b != n) || (edge_mask_[t] >> l & 1u)) continue;
        if (triangles_with_edge(a, b) != 1) continue;
        boundary_.a.push_back(a);  // a -> b as in the triangle: the solid on its left
        boundary_.b.push_back(b);
        boundary_.triangle.push_back(tr);
        boundary_.side.push_back(mesh::Side::crack);
        boundary_local_.push_back(static_cast<std::uint8_t>(l));
        boundary_wet_.push_back(0);
        edge_mask_[t] |= static_cast<std::uint8_t>(1u << l);
        face_mask_[t] |= static_cast<std::uint8_t>(1u << l);
        solid_.mark_free_edge(t);  // takes part in contact from now on
        ++r.new_faces;
        ++crack_faces_;
      }
    }
  for (auto it = pending_.begin(); it != pending_.end();) {  // opened: now faces
    const auto a = static_cast<std::int32_t>(*it >> 32),
               b = static_cast<std::int32_t>(*it & 0xffffffffu);
    it = triangles_with_edge(a, b) < 2 ? pending_.erase(it) : std::next(it);
  }
}

void Fracture::refresh_wetted() {
  // Gas reaches a crack face when its chain of crack faces (crack faces and wetted edges of
  // the scene joined at their nodes) holds a wetted edge of the scene (a hole wall), or always
  // with wet_all_cracks (then the chains are not needed and not built). Dry edges of the scene
  // (the outer boundary) join nothing: gas that reached the outside through one crack does not
  // enter another crack that starts from the outside (docs/FRACTURE.md, wetted rule).
  const bool by_loop = params_.wet_cracks && !params_.wet_all_cracks;
  UnionFind uf(by_loop ? solid_.nodes() : 0);
  std::vector<std::uint8_t> wet_root(by_loop ? solid_.nodes() : 0, 0);
  if (by_loop) {
    for (std::size_t k = 0; k < boundary_.size(); ++k)
      if (boundary_wet_[k] || boundary_.side[k] == mesh::Side::crack)
        uf.unite(boundary_.a[k], boundary_.b[k]);
    for (std::size_t k = 0; k < boundary_.size(); ++k)
      if (boundary_wet_[k]) wet_root[static_cast<std::size_t>(uf.find(boundary_.a[k]))] = 1;
  }
  loads::WettedEdges w;
  std::vector<std::uint8_t> flag(boundary_.size(), 0), face(boundary_.size(), 0);
  for (std::size_t k = 0; k < boundary_.size(); ++k) {
    const bool crack = boundary_.side[k] == mesh::Side::crack;
    face[k] = crack;
    flag[k] = boundary_wet_[k] ||
              (crack && (params_.wet_all_cracks ||
                         (by_loop && wet_root[static_cast<std::size_t>(uf.find(boundary_.a[k]))])));
    if (flag[k]) {
      w.a.push_back(boundary_.a[k]);
      w.b.push_back(boundary_.b[k]);
    }
  }
  wetted_ = std::move(w);
  mouths_ = loads::gas_boundary_mouths(boundary_.a, boundary_.b, flag, face, solid_.nodes());
  ++wetted_version_;
}

std::vector<std::uint8_t> Fracture::crack_nodes() const {
  std::vector<std::uint8_t> flags(solid_.nodes(), 0);
  for (std::size_t k = 0; k < boundary_.size(); ++k)
    if (boundary_.side[k] == mesh::Side::crack)
      flags[static_cast<std::size_t>(boundary_.a[k])] =
          flags[static_cast<std::size_t>(boundary_.b[k])] = 1;
  return flags;
}

loads::WettedEdges Fracture::gas_boundary() const {
  loads::WettedEdges g = wetted_;
  g.a.insert(g.a.end(), mouths_.a.begin(), mouths_.a.end());
  g.b.insert(g.b.end(), mouths_.b.begin(), mouths_.b.end());
  return g;
}

std::string check_fan(const fem::Solid& s, std::int32_t node,
                      const std::vector<std::int32_t>& tris) {
  if (tris.empty()) return fmt::format("node {} is used by no triangle (dangling)", node);
  // Topology only: a triangle that the load has turned inside out is a state of the physics,
  // not a broken fan (an extreme charge does it between two erosion checks); the erosion of
  // solid_solver/fem/erosion.hpp removes it, or with solid.erosion.model = "off" the run stops
  // with a message. Asserting on it aborted the dense-charge stress scenes (docs/STRESS.md).
  for (const std::int32_t t : tris) {
    const auto [i, j, k] = s.mesh().triangle(static_cast<std::size_t>(t));
    if (i != node && j != node && k != node)
      return fmt::format("triangle {} is listed around node {} but does not use it", t, node);
  }
  return "";
}

std::string check_mesh(const fem::Solid& s, const mesh::BoundaryEdges& b) {
  const mesh::Mesh& m = s.mesh();
  std::string out;
  auto fail = [&out](const std::string& msg) {
    if (out.size() < 2000) out += msg + "\n";
  };
  if (m.nodes() != s.nodes() || m.tri.size() % 3 != 0)
    fail("node arrays out of step with the mesh");
  std::vector<std::uint8_t> used(s.nodes(), 0);
  std::unordered_map<std::uint64_t, int> count;
  for (std::size_t t = 0; t < m.triangles(); ++t) {
    for (std::size_t l = 0; l < 3; ++l) {
      const std::int32_t a = node_of(m, t, l), c = node_of(m, t, l + 1);
      if (a < 0 || static_cast<std::size_t>(a) >= s.nodes()) {
        fail(fmt::format("triangle {} has node {} out of range", t, a));
        return out;
      }
      used[static_cast<std::size_t>(a)] = 1;
      ++count[key(a, c)];
    }
    if (!(twice_area(s, t) > 0)) fail(fmt::format("triangle {} is inverted or degenerate", t));
  }
  for (std::size_t n = 0; n < s.nodes(); ++n)
    if (!used[n]) fail(fmt::format("node {} is used by no triangle (dangling)", n));
  std::size_t ones = 0;
  for (const auto& [k, c] : count) {
    if (c > 2)
      fail(fmt::format("edge {}-{} is shared by {} triangles", k >> 32, k & 0xffffffffu, c));
    if (c == 1) ++ones;
  }
  std::unordered_map<std::uint64_t, int> seen;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const auto t = static_cast<std::size_t>(b.triangle[k]);
    const std::size_t l = local_edge(m, t, b.a[k], b.b[k]);
    if (l == 3 || node_of(m, t, l) != b.a[k])
      fail(fmt::format("boundary edge {} ({}->{}) is not an edge of its triangle {} in its order",
                       k, b.a[k], b.b[k], t));
    if (count[key(b.a[k], b.b[k])] != 1)
      fail(fmt::format("boundary edge {} ({}-{}) is shared by two triangles", k, b.a[k], b.b[k]));
    if (++seen[key(b.a[k], b.b[k])] > 1) fail(fmt::format("boundary edge {} is listed twice", k));
  }
  if (b.size() != ones)
    fail(fmt::format("{} boundary edges listed, {} edges of one triangle", b.size(), ones));
  return out;
}

}  // namespace blast::solid::fracture
