#include "solid_solver/fem/solid.hpp"

#include "solid_solver/contact/contact.hpp"
#include "solid_solver/contact/contact_load.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/fracture/fracture.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <exception>
#include <limits>

#include <omp.h>

namespace blast::solid::fem {

namespace {

// Threads (docs/SOLID.md, "Threads"): OpenMP loops with a static schedule whose results do
// not depend on how the work is shared (triangle_kernel.hpp: the sizes below which a loop
// stays on one thread).

/// Runs body(n0, n1, s) over the nodes [0, n) in blocks of kNodeBlock, each with its own
/// K partial sums s (zeroed), and returns them added block by block in order: the same at
/// every thread count (one block: the plain serial sum). On the threads when `team` (the
/// step's rule, Solid::step), else on the calling one.
template <std::size_t K, class Body>
std::array<double, K> node_blocks(std::size_t n, std::vector<double>& partial, bool team,
                                  Body&& body);

/// The node blocks of node_blocks on the team that calls it (every thread of a parallel
/// region, or one thread outside any): `partial` sized by the caller (node_block_sums).
template <std::size_t K, class Body>
void node_blocks_on_team(std::size_t n, std::vector<double>& partial, Body&& body) {
  const auto nb = static_cast<std::int64_t>((n + kNodeBlock - 1) / kNodeBlock);
  assert(partial.size() >= K * static_cast<std::size_t>(nb));
#pragma omp for schedule(static)
  for (std::int64_t b = 0; b < nb; ++b) {
    const auto i = static_cast<std::size_t>(b);
    double* const s = partial.data() + K * i;
    std::fill(s, s + K, 0.0);
    body(i * kNodeBlock, std::min(n, (i + 1) * kNodeBlock), s);
  }
}

/// `partial` sized for node_blocks_on_team over n nodes.
template <std::size_t K>
void size_node_blocks(std::size_t n, std::vector<double>& partial) {
  partial.resize(std::max<std::size_t>(1, K * ((n + kNodeBlock - 1) / kNodeBlock)));
}

/// The block sums of node_blocks_on_team added block by block in order.
template <std::size_t K>
std::array<double, K> node_block_sums(std::size_t n, const std::vector<double>& partial) {
  std::array<double, K> total{};
  if constexpr (K > 0)
    for (std::size_t i = 0; i < (n + kNodeBlock - 1) / kNodeBlock; ++i)
      for (std::size_t k = 0; k < K; ++k) total[k] += partial[K * i + k];
  return total;
}

template <std::size_t K, class Body>
std::array<double, K> node_blocks(std::size_t n, std::vector<double>& partial, bool team,
                                  Body&& body) {
  size_node_blocks<K>(n, partial);
#pragma omp parallel if (team)
  node_blocks_on_team<K>(n, partial, body);
  return node_block_sums<K>(n, partial);
}

/// The force loop runs on the threads: the mesh is large enough, there are several, and the
/// caller is not already one thread of a team (Solid::forces_beside_contact).
bool threaded(std::size_t triangles) {
  return static_cast<std::int64_t>(triangles) >= kThreadTriangles && omp_get_max_threads() > 1 &&
         !omp_in_parallel();
}

/// In one parallel region: before() on the team (a loop over it that ends at its barrier),
/// then first() on thread 0 beside second() on thread 1 (both on thread 0 in a team of one).
/// An exception of either is caught on its thread and thrown after the region (none may
/// leave it). Solid::forces_beside_contact and Solid::refresh_beside_contact.
template <class Before, class First, class Second>
void side_by_side(Before&& before, First&& first, Second&& second) {
  std::exception_ptr failed[2];
  const auto guarded = [](auto& part, std::exception_ptr& e) {
    try {
      part();
    } catch (...) {
      e = std::current_exception();
    }
  };
#pragma omp parallel
  {
    before();
    const int me = omp_get_thread_num();
    if (me == 0) guarded(first, failed[0]);
    if (me == std::min(1, omp_get_num_threads() - 1)) guarded(second, failed[1]);
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

/// On one thread: each triangle's corner forces scattered to its nodes as they come, in
/// element order (the order the gather of the threaded loop keeps); returns the energy.
template <class Law, bool kEnergy>
double serial_pass(const Law& law, const ElementData& el, fracture::Cracks* c, const double* x,
                   const double* y, double* fx, double* fy) {
  double energy = 0.0;
  for (std::size_t e = 0; e < el.count; ++e) {
    double g[6];
    if (c == nullptr) {
      const double u = elastic_triangle<Law, kEnergy>(law, el, e, x, y, g);
      if constexpr (kEnergy) energy += u;
    } else {
      double F[4], S[3];
      deformation_gradient(el, e, x, y, F);
      law.pk2(F, S);
      const double q =
          fracture::takes_crack_path(*c, e, S) ? fracture::crack_path(*c, el, e, S) : 0.0;
      pk2_corner_forces(el, e, F, S, g);
      if constexpr (kEnergy) energy += el.vol[e] * (law.energy(F) - q);
    }
    scatter_corner_forces(el, e, g, fx, fy);
  }
  return energy;
}

/// The corner forces (and energies) of every triangle, elastic kernel, on the calling team
/// (as node_blocks_on_team).
template <class Law, bool kEnergy>
void elastic_pass(const Law& law, const ElementData& el, const double* x, const double* y,
                  ForceWorkspace& w) {
  const auto nt = static_cast<std::int64_t>(el.count);
  double* const g = w.g.data();
  double* const u = w.u.data();
#pragma omp for schedule(static)
  for (std::int64_t e = 0; e < nt; ++e) {
    const auto k = static_cast<std::size_t>(e);
    const double energy = elastic_triangle<Law, kEnergy>(law, el, k, x, y, g + 6 * k);
    if constexpr (kEnergy) u[k] = energy;
  }
}

/// The same with the Rankine crack band, every triangle on the threads, those on the crack
/// path too (fracture::crack_path_local: each writes its own entries and its effect on the
/// totals into `effects`); the effects are then booked on one thread in element order, as
/// fracture::crack_path books them in serial_pass: the same bits at every thread count
/// (solid_solver/fracture/cracks.hpp). On the calling team, as node_blocks_on_team; the
/// booking does not wait for the team (nowait: the gather after it reads only the corner
/// forces), the region's end does.
template <class Law, bool kEnergy>
void cracking_pass(const Law& law, const ElementData& el, fracture::Cracks& c, const double* x,
                   const double* y, ForceWorkspace& w, std::vector<fracture::PathEffect>& effects) {
  const auto nt = static_cast<std::int64_t>(el.count);
  double* const g = w.g.data();
  double* const u = w.u.data();
  std::uint8_t* const crack = w.crack.data();
  fracture::PathEffect* const effect = effects.data();
#pragma omp for schedule(static)
  for (std::int64_t e = 0; e < nt; ++e) {
    const auto k = static_cast<std::size_t>(e);
    double F[4], S[3];
    deformation_gradient(el, k, x, y, F);
    law.pk2(F, S);
    crack[k] = fracture::takes_crack_path(c, k, S) ? 1 : 0;
    double q = 0.0;
    if (crack[k] != 0) {
      effect[k] = {};
      q = fracture::crack_path_local(c, el, k, S, effect[k]);
    }
    pk2_corner_forces(el, k, F, S, g + 6 * k);
    if constexpr (kEnergy) u[k] = el.vol[k] * (law.energy(F) - q);
  }
#pragma omp single nowait
  for (std::size_t k = 0; k < el.count; ++k)
    if (crack[k] != 0) fracture::book(c, k, effect[k]);
}

}  // namespace

PhaseTimes::PhaseTimes() : current_(Phase::setup), since_(omp_get_wtime()) {}

bool PhaseTimes::mine() {
  // The thread that runs the step outside a parallel region, thread 0 of the step's team
  // inside one (the others' time lies inside the first's: forces_beside_contact).
  return omp_get_level() == 0 || omp_get_ancestor_thread_num(1) == 0;
}

void PhaseTimes::book() {
  const double now = omp_get_wtime();
  seconds_[static_cast<std::size_t>(current_)] += now - since_;
  since_ = now;
}

Phase PhaseTimes::enter(Phase p) {
  if (!mine()) return p;
  book();
  const Phase left = current_;
  current_ = p;
  ++calls_[static_cast<std::size_t>(p)];
  return left;
}

void PhaseTimes::leave(Phase p) {
  if (!mine()) return;
  book();
  current_ = p;
}

int PhaseTimes::threads() { return omp_get_max_threads(); }

const char* PhaseTimes::name(Phase p) {
  static constexpr const char* kNames[kCount] = {
      "other",  "nodal",  "forces", "load",     "contact", "split",  "bounds",
      "erosion", "window_end", "output", "setup", "coupling", "restart"};
  return kNames[static_cast<std::size_t>(p)];
}

Solid::Solid(mesh::Mesh m, material::Law law, double density, double thickness)
    : mesh_(std::move(m)), law_(law), density_(density), thickness_(thickness) {
  const std::size_t nn = mesh_.nodes(), nt = mesh_.triangles();
  scene_nodes_ = nn;
  x = mesh_.x;
  y = mesh_.y;
  for (auto* v : {&vx, &vy, &fx, &fy, &fex, &fey, &mass}) v->assign(nn, 0.0);
  for (auto* v : {&b0_, &b1_, &b2_, &c0_, &c1_, &c2_, &vol_}) v->resize(nt);
  for (std::size_t e = 0; e < nt; ++e) {
    const auto [i, j, k] = mesh_.triangle(e);
    const double xi = x[i], xj = x[j], xk = x[k], yi = y[i], yj = y[j], yk = y[k];
    const double two_a = (xj - xi) * (yk - yi) - (xk - xi) * (yj - yi);
    assert(two_a > 0 && "triangles must be counter-clockwise (make_counter_clockwise)");
    // Gradients of the linear shape functions in the reference configuration.
    b0_[e] = (yj - yk) / two_a;
    b1_[e] = (yk - yi) / two_a;
    b2_[e] = (yi - yj) / two_a;
    c0_[e] = (xk - xj) / two_a;
    c1_[e] = (xi - xk) / two_a;
    c2_[e] = (xj - xi) / two_a;
    vol_[e] = 0.5 * two_a * thickness_;
    const double m3 = density_ * vol_[e] / 3.0;  // lumped mass: a third to each node
    mass[i] += m3;
    mass[j] += m3;
    mass[k] += m3;
  }
  live_vol_ = vol_;
  eroded_.assign(nt, 0);
  imx.resize(nn);
  imy.resize(nn);
  for (std::size_t n = 0; n < nn; ++n) imx[n] = imy[n] = mass[n] > 0 ? 1.0 / mass[n] : 0.0;
  lame_ = std::visit([](const auto& l) { return l.c; }, law_);
  c_p_ = material::p_wave_speed(lame_, density_);
}

Solid::Solid(Solid&&) noexcept = default;

Solid::~Solid() {
  fracture_.reset();  // it detaches its crack band (set_fracture(nullptr)) from a whole Solid
  contact_.reset();
  load_.reset();
}

fracture::Fracture& Solid::adopt_fracture(std::unique_ptr<fracture::Fracture> f) {
  assert(f != nullptr && cracks_ == &f->cracks() && "a fracture model built on this Solid");
  fracture_ = std::move(f);
  return *fracture_;
}

ElementData Solid::elements() const {
  return {mesh_.tri.data(), b0_.data(), b1_.data(),  b2_.data(),       c0_.data(),
          c1_.data(),       c2_.data(), live_vol_.data(), mesh_.triangles()};
}

void Solid::set_fracture(fracture::Cracks* c) {
  assert(c == nullptr || c->size() == triangles());
  cracks_ = c;
  if (c != nullptr) {
    c->lambda = lame_.lambda;
    c->mu = lame_.mu;
  }
}

std::int32_t Solid::split_node(std::int32_t node, std::span<const std::int32_t> triangles) {
  const auto o = static_cast<std::size_t>(node);
  assert(o < nodes());
  const std::int32_t n = mesh_.add_node(mesh_.x[o], mesh_.y[o]);
  std::vector<std::int32_t>& moved = work_.moved;  // the corners that move to the new node
  moved.clear();
  double share = 0.0;
  for (const std::int32_t t : triangles) {
    const auto e = static_cast<std::size_t>(t);
    int found = 0;
    for (std::size_t c = 0; c < 3; ++c)
      if (mesh_.tri[3 * e + c] == node)
        mesh_.tri[3 * e + c] = n, ++found, moved.push_back(static_cast<std::int32_t>(3 * e + c));
    assert(found == 1 && "split_node: a listed triangle does not use the node");
    (void)found;
    share += density_ * vol_[e] / 3.0;  // the lumped share of the triangle
  }
  if (!work_.corners_stale && work_.corners.nodes() == static_cast<std::size_t>(n)) {
    std::sort(moved.begin(), moved.end());
    work_.corners.split(node, n, moved);
  } else {
    work_.corners_stale = true;
  }
  x.push_back(x[o]);
  y.push_back(y[o]);
  vx.push_back(vx[o]);
  vy.push_back(vy[o]);
  for (auto* v : {&fx, &fy, &fex, &fey}) v->push_back(0.0);
  if (!fcx_.empty()) fcx_.push_back(0.0), fcy_.push_back(0.0);
  const auto nu = static_cast<std::size_t>(n);
  for (const std::int32_t t : triangles) {  // their internal forces go with them
    const auto e = static_cast<std::size_t>(t);
    double f[6];
    element_forces(e, f);
    for (std::size_t c = 0; c < 3; ++c)
      if (mesh_.tri[3 * e + c] == n) {
        fx[o] -= f[2 * c], fy[o] -= f[2 * c + 1];
        fx[nu] += f[2 * c], fy[nu] += f[2 * c + 1];
      }
  }
  mass[o] -= share;
  mass.push_back(share);
  assert(mass[o] > 0 && share > 0);
  imx.push_back(imx[o] > 0 ? 1.0 / share : 0.0);  // constraints copied
  imy.push_back(imy[o] > 0 ? 1.0 / share : 0.0);
  if (imx[o] > 0) imx[o] = 1.0 / mass[o];
  if (imy[o] > 0) imy[o] = 1.0 / mass[o];
  return n;
}

void Solid::set_contact(std::unique_ptr<contact::Contact> c, double young, bool search_now) {
  assert(c == nullptr || young > 0);
  contact_ = std::move(c);
  young_ = young;
  searching_ = contact_ != nullptr && search_now;
  active_ = contact_ != nullptr ? contact::triangles_with_free_edge(mesh_)
                                : std::vector<std::uint8_t>{};
  if (contact_ != nullptr) contact_->invalidate();
}

void Solid::mesh_changed() {
  ++mesh_version_;
  if (contact_ == nullptr) return;
  searching_ = true;  // the first split switches the search on
  contact_->invalidate();
}

void Solid::element_forces(std::size_t e, double f[6]) const {
  const ElementData el = elements();
  double F[4], S[3];
  deformation_gradient(el, e, x.data(), y.data(), F);
  std::visit([&](const auto& law) { law.pk2(F, S); }, law_);
  if (cracks_ != nullptr && cracks_->state[e] != fracture::Cracks::intact) {
    // S = C : (E - e N⊗N) with the crack strain e of the last evaluation
    // (solid_solver/fracture/cracks.hpp)
    const double ecr = cracks_->strain[e], nx = cracks_->nx[e], ny = cracks_->ny[e];
    S[0] -= ecr * (cracks_->lambda + 2 * cracks_->mu * nx * nx);
    S[1] -= ecr * (cracks_->lambda + 2 * cracks_->mu * ny * ny);
    S[2] -= ecr * 2 * cracks_->mu * nx * ny;
  }
  const double v = el.vol[e];  // f_a = -V₀ F S ∇₀N_a
  const double p0 = v * (F[0] * S[0] + F[1] * S[2]), p1 = v * (F[0] * S[2] + F[1] * S[1]);
  const double p2 = v * (F[2] * S[0] + F[3] * S[2]), p3 = v * (F[2] * S[2] + F[3] * S[1]);
  const double b[3] = {el.b0[e], el.b1[e], el.b2[e]}, c[3] = {el.c0[e], el.c1[e], el.c2[e]};
  for (std::size_t a = 0; a < 3; ++a) {
    f[2 * a] = -(p0 * b[a] + p1 * c[a]);
    f[2 * a + 1] = -(p2 * b[a] + p3 * c[a]);
  }
}

double Solid::erode(std::size_t e) {
  assert(e < triangles() && !eroded_[e]);
  const ElementData el = elements();
  double F[4], S[3], f[6];
  deformation_gradient(el, e, x.data(), y.data(), F);
  double u = std::visit([&](const auto& law) { return law.energy(F); }, law_);
  if (cracks_ != nullptr && cracks_->state[e] != fracture::Cracks::intact) {
    // Psi = W(E) - e sigma_n / 2 with the trial sigma_n (solid_solver/fracture/cracks.hpp)
    std::visit([&](const auto& law) { law.pk2(F, S); }, law_);
    const double nx = cracks_->nx[e], ny = cracks_->ny[e];
    u -= 0.5 * cracks_->strain[e] * (S[0] * nx * nx + S[1] * ny * ny + 2 * S[2] * nx * ny);
  }
  u *= vol_[e];
  element_forces(e, f);
  for (std::size_t c = 0; c < 3; ++c) {
    const auto n = static_cast<std::size_t>(mesh_.tri[3 * e + c]);
    fx[n] -= f[2 * c], fy[n] -= f[2 * c + 1];
  }
  if (cracks_ != nullptr) {
    // Frozen: fully softened (no dissipation changes with V = 0) and never queued to split.
    cracks_->strain_max[e] = std::numeric_limits<double>::infinity();
    cracks_->flagged[e] = 1;
  }
  if (!active_.empty()) active_[e] = 0;
  double c = 0;  // the contact energy of its pairs leaves with it (docs/CONTACT.md §11)
  if (contact_ != nullptr) {
    c = contact_->take_pair_energy(static_cast<std::int32_t>(e));
    contact_->invalidate();
  }
  live_vol_[e] = 0.0;
  eroded_[e] = 1;
  eroded_energy_ += u + c;
  strain_ -= u;  // the last evaluation's strain energy no longer holds it
  contact_energy_ -= c;
  return u + c;
}

void Solid::refresh_boundary_forces(double t, const std::function<void()>& before_load) {
  const std::size_t nn = nodes();
  const bool contact = fc_in_f_;  // the contact part in (fx, fy) now (not yet at a switch-on)
  assert(!contact || fcx_.size() == nn);
  for (std::size_t n = 0; n < nn; ++n) {
    fx[n] -= fex[n] + (contact ? fcx_[n] : 0.0);
    fy[n] -= fey[n] + (contact ? fcy_[n] : 0.0);
  }
  if (contact && threaded(triangles())) {
    refresh_beside_contact(t, before_load);
    return;
  }
  if (before_load) before_load();
  if (!contact || !repoint_contact_forces()) {
    add_boundary_forces(t);
    return;
  }
  // The contact forces moved with the re-pointed corners (no positions changed since their
  // evaluation: docs/CONTACT.md §13); the load on the faces as they are now.
  std::fill(fex.begin(), fex.end(), 0.0);
  std::fill(fey.begin(), fey.end(), 0.0);
  if (load_ != nullptr) {
    const PhaseScope scope(phases_, Phase::load);
    load_->add(*this, t, fex, fey);
  }
  add_boundary_part(0, nn);
}

void Solid::refresh_beside_contact(double t, const std::function<void()>& before_load) {
  // As refresh_boundary_forces below on one thread, the same bits: the contact part (moved
  // with the corners, or evaluated again where that does not apply) and the load are
  // independent, each the serial code on its thread (docs/SOLID.md, "Contact beside the
  // forces"); the contact's loops make tasks the second thread takes when its load is done.
  side_by_side(
      [] {},
      [&] {
        if (!repoint_contact_forces()) add_contact_forces(false);
      },
      [&] {
        if (before_load) before_load();
        std::fill(fex.begin(), fex.end(), 0.0);
        std::fill(fey.begin(), fey.end(), 0.0);
        if (load_ != nullptr) load_->add(*this, t, fex, fey);
      });
  add_boundary_part(0, nodes());
}

bool Solid::repoint_contact_forces() {
  const PhaseScope scope(phases_, Phase::contact);
  if (!contact_->repoint_after_split(mesh_.tri, active_, x, y, vx, vy, thickness_, fcx_, fcy_))
    return false;
  const contact::Statistics& st = contact_->statistics();
  contact_energy_ = contact_->energy();
  friction_power_ = st.friction_power;
  contact_pairs_ = st.in_contact;
  return true;
}

void Solid::add_boundary_forces(double t) {
  evaluate_boundary_forces(t, false);
  add_boundary_part(0, nodes());
}

void Solid::evaluate_boundary_forces(double t, bool zeroed) {
  if (!zeroed) {
    std::fill(fex.begin(), fex.end(), 0.0);
    std::fill(fey.begin(), fey.end(), 0.0);
  }
  if (load_ != nullptr) {
    const PhaseScope scope(phases_, Phase::load);
    load_->add(*this, t, fex, fey);
  }
  fc_in_f_ = contact_searching();
  if (fc_in_f_) add_contact_forces(zeroed);  // internal to the rock: not in fex, fey
}

void Solid::add_boundary_part(std::size_t n0, std::size_t n1) {
  if (fc_in_f_) {  // no external work: kept apart from fex, fey
    for (std::size_t n = n0; n < n1; ++n) fx[n] += fex[n] + fcx_[n], fy[n] += fey[n] + fcy_[n];
  } else {
    for (std::size_t n = n0; n < n1; ++n) fx[n] += fex[n], fy[n] += fey[n];
  }
}

void Solid::clear_boundary_part(std::size_t n0, std::size_t n1) {
  std::fill(fex.begin() + static_cast<std::ptrdiff_t>(n0),
            fex.begin() + static_cast<std::ptrdiff_t>(n1), 0.0);
  std::fill(fey.begin() + static_cast<std::ptrdiff_t>(n0),
            fey.begin() + static_cast<std::ptrdiff_t>(n1), 0.0);
  if (fcx_.size() != nodes()) return;  // add_contact_forces sizes and zeroes them
  std::fill(fcx_.begin() + static_cast<std::ptrdiff_t>(n0),
            fcx_.begin() + static_cast<std::ptrdiff_t>(n1), 0.0);
  std::fill(fcy_.begin() + static_cast<std::ptrdiff_t>(n0),
            fcy_.begin() + static_cast<std::ptrdiff_t>(n1), 0.0);
}

void Solid::add_contact_forces(bool zeroed) {
  const PhaseScope scope(phases_, Phase::contact);
  if (!zeroed || fcx_.size() != nodes()) {
    fcx_.assign(nodes(), 0.0);
    fcy_.assign(nodes(), 0.0);
  }
  contact_->add_forces(mesh_.tri, active_, x, y, vx, vy, thickness_, fcx_, fcy_);
  const contact::Statistics& st = contact_->statistics();
  contact_energy_ = contact_->energy();
  friction_power_ = st.friction_power;
  contact_pairs_ = st.in_contact;
  wall_fx_ = wall_fy_ = 0;
  for (const auto& w : contact_->wall_forces()) wall_fx_ += w[0], wall_fy_ += w[1];
}

void Solid::constrain(std::size_t node, bool cx, bool cy) {
  assert(node < nodes());
  if (cx) imx[node] = 0.0, vx[node] = 0.0;
  if (cy) imy[node] = 0.0, vy[node] = 0.0;
}

namespace {

/// The largest of p[i], p[j], p[k] and 0, in the order of the loop it replaces.
double largest(const double* p, std::size_t i, std::size_t j, std::size_t k) {
  return std::max(std::max(std::max(0.0, p[i]), p[j]), p[k]);
}

/// The motion bound of one triangle whose nodes reach speed² v2 (speed v = sqrt(v2)) and
/// acceleration a, with bh = kMotionFraction times its altitude: the root of
/// |v| dt + |a| dt² / 2 = b h, in the form without cancellation; infinite at rest.
double motion_step(double v2, double v, double a, double bh) {
  if (v2 == 0 && a == 0) return std::numeric_limits<double>::infinity();
  return 2 * bh / (v + std::sqrt(v2 + 2 * a * bh));
}

}  // namespace

void Solid::scan_nodes(std::span<const double> dfx, std::span<const double> dfy) const {
  const bool extra = !dfx.empty();
  const auto nn = static_cast<std::int64_t>(nodes());
  double* const v2 = bound_work_.speed2.data();
  double* const v = bound_work_.speed.data();
  double* const a = bound_work_.accel.data();
  double* const b = bound_work_.accel_end.data();
#pragma omp for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i) {
    const auto n = static_cast<std::size_t>(i);
    const double ax = fx[n] * imx[n], ay = fy[n] * imy[n];
    const double bx = (fx[n] + (extra ? dfx[n] : 0.0)) * imx[n];
    const double by = (fy[n] + (extra ? dfy[n] : 0.0)) * imy[n];
    v2[n] = vx[n] * vx[n] + vy[n] * vy[n];
    v[n] = std::sqrt(v2[n]);
    a[n] = std::sqrt(ax * ax + ay * ay);
    b[n] = std::sqrt(bx * bx + by * by);
  }
}

Solid::BoundScan Solid::scan_bounds(std::span<const double> dfx,
                                    std::span<const double> dfy) const {
  assert(dfx.size() == dfy.size() && (dfx.empty() || dfx.size() == nodes()));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double h2_min = kInf, now = kInf, end = kInf;
  const auto nt = static_cast<std::int64_t>(mesh_.triangles());
  for (auto* w : {&bound_work_.speed2, &bound_work_.speed, &bound_work_.accel,
                  &bound_work_.accel_end})
    w->resize(nodes());
  const double* const v2 = bound_work_.speed2.data();
  const double* const v = bound_work_.speed.data();
  const double* const a = bound_work_.accel.data();
  const double* const b = bound_work_.accel_end.data();
  // Each node's speed and accelerations once (the square roots of the nodes', whose largest
  // is the root of the largest square: the same bits as per triangle), then the minima over
  // the triangles, exact in any order: the same bits at every thread count.
#pragma omp parallel if (threaded(mesh_.triangles()))
  {
    scan_nodes(dfx, dfy);
#pragma omp for schedule(static) reduction(min : h2_min, now, end)
    for (std::int64_t t = 0; t < nt; ++t) {
      const auto e = static_cast<std::size_t>(t);
      if (eroded_[e]) continue;  // an eroded triangle bounds nothing
      const auto [i, j, k] = mesh_.triangle(e);
      const auto ni = static_cast<std::size_t>(i), nj = static_cast<std::size_t>(j),
                 nk = static_cast<std::size_t>(k);
      const double tv2 = largest(v2, ni, nj, nk);
      const double tv = largest(v, ni, nj, nk);
      const double ta = largest(a, ni, nj, nk);
      const double tb = largest(b, ni, nj, nk);
      double two_a = 0;
      const double h2 = altitude_squared(x.data(), y.data(), i, j, k, two_a);
      h2_min = std::min(h2_min, h2);
      const double bh = kMotionFraction * std::sqrt(h2);
      now = std::min(now, motion_step(tv2, tv, ta, bh));
      end = std::min(end, motion_step(tv2, tv, tb, bh));
    }
  }
  return {std::sqrt(h2_min) / c_p_, now, end};  // docs/PHYSICS.md §3: dt <= h_min / c_p
}

double Solid::wave_time_step(double cfl) const {
  return contact_searching() ? contact::stable_time_step(cfl, young_, contact_->parameters().penalty)
                             : cfl;
}

double Solid::critical_time_step() const {
  const BoundScan b = scan_bounds({}, {});
  return std::min(wave_time_step(b.cfl), b.motion_now);
}

std::array<double, 2> Solid::step_bounds(std::span<const double> dfx,
                                         std::span<const double> dfy) const {
  assert(dfx.size() == nodes() && dfy.size() == nodes());
  const BoundScan b = scan_bounds(dfx, dfy);
  return {std::min(wave_time_step(b.cfl), b.motion_now), b.motion_end};
}

double Solid::motion_time_step(std::span<const double> dfx, std::span<const double> dfy) const {
  return scan_bounds(dfx, dfy).motion_end;
}

double Solid::cfl_time_step() const { return scan_bounds({}, {}).cfl; }

void Solid::compute_forces(double t, bool energy) {
  internal_forces(energy);
  add_boundary_forces(t);
}

void Solid::internal_forces(bool energy) {
  const PhaseScope scope(phases_, Phase::forces);
  const ElementData el = elements();
  if (!threaded(el.count)) {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    const double u = std::visit(
        [&](const auto& law) {
          using L = std::decay_t<decltype(law)>;
          return energy ? serial_pass<L, true>(law, el, cracks_, x.data(), y.data(), fx.data(),
                                               fy.data())
                        : serial_pass<L, false>(law, el, cracks_, x.data(), y.data(), fx.data(),
                                                fy.data());
        },
        law_);
    if (energy) strain_ = u;
  } else {
    threaded_forces(el, energy, [] {});
  }
}

void Solid::prepare_threaded_forces(const ElementData& el) {
  const std::size_t nn = nodes();
  // Rebuilt when stale, and compacted once the lists the splits appended have doubled it.
  if (work_.corners_stale || work_.corners.nodes() != nn ||
      work_.corners.corner.size() > 6 * el.count) {
    work_.corners.build(el.conn, el.count, nn);
    work_.corners_stale = false;
  }
  work_.g.resize(6 * el.count);
  work_.u.resize(el.count);
  if (cracks_ != nullptr) work_.crack.resize(el.count), path_.resize(el.count);
}

template <class Law>
void Solid::forces_on_team(const Law& law, const ElementData& el, bool energy) {
  if (cracks_ != nullptr) {
    if (energy)
      cracking_pass<Law, true>(law, el, *cracks_, x.data(), y.data(), work_, path_);
    else
      cracking_pass<Law, false>(law, el, *cracks_, x.data(), y.data(), work_, path_);
  } else if (energy) {
    elastic_pass<Law, true>(law, el, x.data(), y.data(), work_);
  } else {
    elastic_pass<Law, false>(law, el, x.data(), y.data(), work_);
  }
  node_blocks_on_team<0>(nodes(), work_.partial, [&](std::size_t n0, std::size_t n1, double*) {
    gather_corner_forces(work_.corners, work_.g.data(), n0, n1, fx.data(), fy.data());
  });
}

template <class Before>
void Solid::threaded_forces(const ElementData& el, bool energy, Before&& before) {
  prepare_threaded_forces(el);
  std::visit(
      [&](const auto& law) {
        // One parallel region: `before` (the step's half kick and drift), the triangles, the
        // crack path's booking (one thread) and the gather, each loop ending at a barrier.
#pragma omp parallel
        {
          before();
          forces_on_team(law, el, energy);
        }
      },
      law_);
  if (energy) {  // in element order, as serial_pass adds them
    double u = 0.0;
    for (std::size_t e = 0; e < el.count; ++e) u += work_.u[e];
    strain_ = u;
  }
}

template <class Kick>
void Solid::forces_beside_contact(double t_new, bool energy, Kick&& kick) {
  fc_in_f_ = true;
  ++steps_beside_;
  // The contact is the larger part in broken rock (docs/SOLID.md, "Contact beside the
  // forces"); each part on one thread writes arrays of its own ((fcx_, fcy_); (fx, fy),
  // (fex, fey) and the crack band) and reads the positions and velocities the kick wrote,
  // so the results are the serial step's bit for bit at any thread count. Their own loops
  // stay on their thread or make tasks (threaded() here, solid_solver/contact/parallel.hpp,
  // solid_solver/loads/grid_traction.cpp: not a team of their own inside one).
  side_by_side([&] { node_blocks_on_team<2>(nodes(), work_.partial, kick); },
               [&] {
                 add_contact_forces(true);      // enters its phase, then back to nodal
                 phases_.enter(Phase::forces);  // the wait for the other part
               },
               [&] {
                 internal_forces(energy);
                 if (load_ != nullptr) load_->add(*this, t_new, fex, fey);
               });
}

double Solid::step_change_energy(double dt_old, double dt) const {
  // diagnostics() takes (1/2) v^{n-1/2} M v^{n+1/2} = (1/2) Σ m (v² - (dt/2)² a²) with the
  // last step's dt; from the same state (v^n, a^n) a step of length dt has its own
  // (1/2) v^{n-1/2} M v^{n+1/2}, and the exact balance of the steps that follow is in that one
  // (docs/STRESS.md, "A step of another length"). What the change of length took from it:
  double maa = 0.0;
  for (std::size_t n = 0; n < nodes(); ++n) {
    const double ax = fx[n] * imx[n], ay = fy[n] * imy[n];
    maa += mass[n] * (ax * ax + ay * ay);
  }
  return 0.125 * (dt * dt - dt_old * dt_old) * maa;
}

void Solid::step(double dt, double t_new, bool energy) {
  assert(dt > 0);
  const std::size_t nn = nodes();
  const double h = 0.5 * dt;
  wall_ix_ += h * wall_fx_;  // the walls' impulse in the first half kick
  wall_iy_ += h * wall_fy_;
  const Phase caller = phases_.enter(Phase::nodal);
  // (the first step too: diagnostics() before it takes last_dt_ = 0)
  if (dt != last_dt_) step_change_ += step_change_energy(last_dt_, dt);
  // Half kick with a^n (damping at v^n), then drift.
  const auto kick = [&](std::size_t n0, std::size_t n1, double* s) {
    double work = 0.0, power = 0.0;
    for (std::size_t n = n0; n < n1; ++n) {
      vx[n] += h * (fx[n] * imx[n] - (imx[n] > 0 ? damping * vx[n] : 0.0));
      vy[n] += h * (fy[n] * imy[n] - (imy[n] > 0 ? damping * vy[n] : 0.0));
      x[n] += dt * vx[n];
      y[n] += dt * vy[n];
      work += fex[n] * vx[n] + fey[n] * vy[n];
      power += mass[n] * (vx[n] * vx[n] + vy[n] * vy[n]);
    }
    s[0] = work;
    s[1] = power;
  };
  wall_fx_ = wall_fy_ = 0;
  std::array<double, 2> sums{};
  // On the threads the external and contact parts are zeroed in the kick (after it has
  // read fex for the work) and added into (fx, fy) in the second kick's loop, node by node
  // as add_boundary_forces adds them: no serial pass over the nodes between the regions.
  const bool team = threaded(triangles());
  if (team && contact_searching()) {
    size_node_blocks<2>(nn, work_.partial);
    forces_beside_contact(t_new, energy, [&](std::size_t n0, std::size_t n1, double* s) {
      kick(n0, n1, s);
      clear_boundary_part(n0, n1);
    });
    sums = node_block_sums<2>(nn, work_.partial);
    phases_.enter(Phase::nodal);
  } else if (team) {  // the kick and the internal forces in one parallel region
    size_node_blocks<2>(nn, work_.partial);
    threaded_forces(elements(), energy, [&] {
      node_blocks_on_team<2>(nn, work_.partial, [&](std::size_t n0, std::size_t n1, double* s) {
        kick(n0, n1, s);
        clear_boundary_part(n0, n1);
      });
#pragma omp master
      phases_.enter(Phase::forces);
    });
    sums = node_block_sums<2>(nn, work_.partial);
    evaluate_boundary_forces(t_new, true);  // enters its own phases
    phases_.enter(Phase::nodal);
  } else {
    sums = node_blocks<2>(nn, work_.partial, false, kick);
    compute_forces(t_new, energy);  // enters its own phases, then back to nodal
  }
  const auto [work_old, damp] = sums;
  wall_ix_ += h * wall_fx_;  // and in the second
  wall_iy_ += h * wall_fy_;
  // Friction power at v^{n+1/2} (the velocities of the evaluation) over the step.
  if (contact_searching()) friction_work_ -= dt * friction_power_;
  const double shrink = 1.0 / (1.0 + h * damping);
  const auto [work_new] =
      node_blocks<1>(nn, work_.partial, team, [&](std::size_t n0, std::size_t n1, double* s) {
        if (team) add_boundary_part(n0, n1);
        double work = 0.0;
        for (std::size_t n = n0; n < n1; ++n) {
          work += fex[n] * vx[n] + fey[n] * vy[n];
          vx[n] = (vx[n] + h * fx[n] * imx[n]) * (imx[n] > 0 ? shrink : 1.0);
          vy[n] = (vy[n] + h * fy[n] * imy[n]) * (imy[n] > 0 ? shrink : 1.0);
        }
        s[0] = work;
      });
  // Trapezoidal work of the external forces over dx = dt v^{n+1/2}.
  external_work_ += 0.5 * dt * (work_old + work_new);
  last_dt_ = dt;
  damping_work_ += damping * dt * damp;
  phases_.leave(caller);
}

Diagnostics Solid::diagnostics() const {
  Diagnostics d;
  const double h2 = 0.25 * last_dt_ * last_dt_;
  for (std::size_t n = 0; n < nodes(); ++n) {
    d.kinetic += 0.5 * mass[n] * (vx[n] * vx[n] + vy[n] * vy[n]);
    const double ax = fx[n] * imx[n], ay = fy[n] * imy[n];
    d.kinetic_midstep += 0.5 * mass[n] * (vx[n] * vx[n] + vy[n] * vy[n] - h2 * (ax * ax + ay * ay));
    d.momentum_x += mass[n] * vx[n];
    d.momentum_y += mass[n] * vy[n];
    d.mass += mass[n];
    d.max_speed = std::max(d.max_speed, vx[n] * vx[n] + vy[n] * vy[n]);
  }
  d.max_speed = std::sqrt(d.max_speed);
  d.contact_searching = contact_searching();
  d.contact = d.contact_searching ? contact_energy_ : 0.0;
  d.friction_work = friction_work_;
  d.wall_impulse_x = wall_ix_;
  d.wall_impulse_y = wall_iy_;
  d.contact_pairs = d.contact_searching ? contact_pairs_ : 0;
  d.strain = strain_;
  d.external_work = external_work_;
  d.damping_work = damping_work_;
  d.dissipated = cracks_ != nullptr ? cracks_->dissipated_total : 0.0;
  d.eroded = eroded_energy_;
  d.step_change = step_change_;
  double volume = 0;
  for (const double v : vol_) volume += v;
  d.energy_floor = 0.5 * (lame_.lambda + 2 * lame_.mu) * 1e-12 * volume;  // strain 1e-6
  return d;
}

double energy_residual(const Diagnostics& d, double initial) {
  return d.kinetic_midstep + d.strain + d.dissipated + d.contact + d.damping_work +
         d.friction_work + d.eroded + d.step_change - d.external_work - initial;
}

double energy_balance_error(const Diagnostics& d, double initial) {
  // The energy put in so far, not what is stored: a stored energy that runs away would
  // hide its own error. The floor keeps the first windows' round-off from reading as O(1).
  const double scale =
      std::max({std::abs(d.external_work) + std::abs(initial), d.energy_floor, 1e-300});
  return energy_residual(d, initial) / scale;
}

void Solid::cauchy_stress(std::span<double> out) const {
  assert(out.size() == 3 * triangles());
  const ElementData el = elements();
  std::visit(
      [&](const auto& law) {
        for (std::size_t e = 0; e < el.count; ++e) {
          double F[4], P[4];
          deformation_gradient(el, e, x.data(), y.data(), F);
          law.pk1(F, P);
          const double J = F[0] * F[3] - F[1] * F[2];
          out[3 * e] = (P[0] * F[0] + P[1] * F[1]) / J;  // sigma = P Fᵀ / J
          out[3 * e + 1] = (P[2] * F[2] + P[3] * F[3]) / J;
          out[3 * e + 2] = (P[0] * F[2] + P[1] * F[3]) / J;
        }
      },
      law_);
}

bool Solid::finite() const {
  double s = 0.0;
  for (std::size_t n = 0; n < nodes(); ++n) s += x[n] + y[n] + vx[n] + vy[n];
  return std::isfinite(s);
}

}  // namespace blast::solid::fem
