// bench_fdem — throughput of the whole solid step with fracture and contact (issues 5 and 15).
// Run from a release build (docs/CONTACT.md §9):
//   cmake --preset release && cmake --build --preset release --target bench_fdem
//   build/release/bin/bench_fdem [phases [end_time=5e-4]]   # the borehole block, by phase
//   build/release/bin/bench_fdem scaling [triangles...]     # fragmented rock, 1e4 1e5 1e6
//   build/release/bin/bench_fdem early [steps=800]          # issue 5's first 800 steps
// The thread count is OpenMP's (OMP_NUM_THREADS).
//
// phases: the scene of configs/verification/borehole-block.json as the solver builds it (1 x
// 1 m block, 0.1 m borehole, 100 MPa pulse, E 50 GPa, f_t 10 MPa, G_f 50 N/m, wet crack
// faces, mu 0.6, Gmsh 0.0155 m: about 1e4 triangles) to 0.5 ms, stepped as solid_solver
// steps it: the split pass after every step, the erosion check and the stable step every
// fem::kCheckEvery steps (before 2026-12-18: the stable step at every step, about a tenth of
// the fragmented phase's time). Every step (s.step, the check, the split pass) is timed in
// CPU and wall seconds and booked to its phase:
//   intact     before the first split pass that changes the mesh,
//   cracking   from then until the block is in at least kFragmentedPerTriangle x triangles
//              fragments (1 per 100 triangles: about 100),
//   fragmented after that.
// The fragment count (fragments::label, not timed) is taken after every pass that changed
// the mesh. The bare elastic kernel (the same mesh and load without fracture and contact) is
// measured in the same run; each phase prints its ratio to it.
//
// scaling: pre-fragmented rock built by the bench: a structured mesh of right triangles (side
// 0.01 m, nodes jittered by 10 %) cut into Voronoi cells of about 9 triangles each (the
// borehole block's end: about 1e4 triangles in 1e3 fragments), every cell with its own
// nodes, each fragment moving rigidly at a random velocity (components uniform in ±2 m/s),
// contact (penalty 10 E, mu 0.6) searching from the start with vertex pairs at the fragments'
// boundary nodes. The square region grows with the triangle count (the same fragments,
// more of them). Every size runs the same 40 steps after 10 untimed ones (the same physical
// interval: the same contacts per triangle), small sizes repeated (median). It prints the
// CPU time per triangle-step of the whole step and of the bare kernel on the same mesh, and
// the ratio of each size's figure to the first's (issue 15, item 4: 1e6 within 1.3 x of 1e4).
#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/fracture/fracture.hpp"
#include "solid_solver/fragments/label.hpp"
#include "solid_solver/loads/pressure.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"
#include "tests/verification/fracture/scene_model.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace blast::solid;
using Clock = std::chrono::steady_clock;

constexpr double kFragmentedPerTriangle = 0.01;  ///< fragments per triangle: fragmented phase

/// CPU seconds of the process (all threads).
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// CPU and wall seconds of a stretch of steps.
struct Timer {
  double cpu = 0, wall = 0;
  double c0 = 0;
  Clock::time_point w0;
  void start() {
    c0 = cpu_now();
    w0 = Clock::now();
  }
  void stop() {
    cpu += cpu_now() - c0;
    wall += std::chrono::duration<double>(Clock::now() - w0).count();
  }
};

nlohmann::json borehole_solid() {
  std::ifstream in(BLAST_SOURCE_DIR "/configs/verification/borehole-block.json");
  if (!in) {
    fmt::print(stderr, "bench_fdem: cannot read {}\n",
               BLAST_SOURCE_DIR "/configs/verification/borehole-block.json");
    std::exit(1);
  }
  return nlohmann::json::parse(in).at("solid");
}

/// Triangle-steps per CPU second of the bare elastic kernel (no fracture, no contact) on the
/// borehole block's mesh with its load, over `steps` steps.
double bare_borehole_rate(int steps) {
  nlohmann::json solid = borehole_solid();
  solid.erase("fracture");
  solid["contact"] = {{"model", "off"}};
  Model m = testing::model_from_scene(solid);
  fem::Solid& s = *m.solid;
  attach_load(m, std::make_unique<loads::UniformPressureLoad>(m.wetted, m.prescribed));
  s.compute_forces(0, false);
  const double dt = m.safety * s.critical_time_step();
  Timer t;
  t.start();
  for (int k = 1; k <= steps; ++k) s.step(dt, k * dt, false);
  t.stop();
  return static_cast<double>(s.triangles()) * steps / t.cpu;
}

struct Phase {
  explicit Phase(const char* n) : name(n) {}
  const char* name;
  int steps = 0;
  double t_end = 0;
  int fragments = 1;
  Timer timer;
  double candidates = 0, tested = 0, in_contact = 0;  ///< contact pairs summed over the steps
};

void print_phases(const std::vector<Phase>& phases, std::size_t nt, double bare) {
  fmt::print(
      "| phase | steps | to t (s) | fragments at its end | M triangle-steps / CPU s | "
      "M triangle-steps / wall s | ratio to the bare kernel (CPU) | contact candidates / step | "
      "box overlaps / step | in contact / step |\n| --- | --- | --- | --- | --- | --- | --- | --- "
      "| --- | --- |\n");
  for (const Phase& p : phases) {
    if (p.steps == 0) continue;
    const double work = static_cast<double>(nt) * p.steps;
    const double n = p.steps;
    fmt::print("| {} | {} | {:.3e} | {} | {:.2f} | {:.2f} | {:.3f} | {:.0f} | {:.0f} | {:.0f} |\n",
               p.name, p.steps, p.t_end, p.fragments, work / p.timer.cpu * 1e-6,
               work / p.timer.wall * 1e-6, work / p.timer.cpu / bare, p.candidates / n,
               p.tested / n, p.in_contact / n);
  }
}

/// With BENCH_FDEM_PERF_FIFO set to the control fifo of `perf record --control=fifo:PATH -D -1`,
/// writes "enable" to it: the profile then covers the fragmented phase only (docs/CONTACT.md §9).
void profile_from_here() {
  const char* fifo = std::getenv("BENCH_FDEM_PERF_FIFO");
  if (fifo == nullptr) return;
  std::ofstream ctl(fifo);
  ctl << "enable" << std::endl;
}

void run_phases(double end_time) {
  const double bare = bare_borehole_rate(300);
  Model m = testing::model_from_scene(borehole_solid());
  fem::Solid& s = *m.solid;
  attach_load(m,
              std::make_unique<loads::UniformPressureLoad>(m.fracture()->wetted(), m.prescribed));
  s.compute_forces(0, false);
  const std::size_t nt = s.triangles();
  std::vector<Phase> phases = {Phase("intact"), Phase("cracking"), Phase("fragmented")};
  std::size_t phase = 0;
  int fragments = 1;
  std::uint64_t version = s.mesh_version();
  double t = 0;
  Timer total;
  // As solid_solver/main.cpp steps: the erosion check and the stable step every kCheckEvery
  // steps (the step kept in between), the split pass after every step.
  fem::Erosion erosion(s, m.erosion);
  double bound = m.safety * s.critical_time_step();
  for (std::uint64_t k = 1; t < end_time * (1 - 1e-12); ++k) {
    Timer& timer = phases[phase].timer;
    total.start();
    timer.start();
    const double dt = std::min(bound, end_time - t);
    s.step(dt, t + dt, false);
    t += dt;
    const bool check = k % fem::kCheckEvery == 0;
    if (check) erosion.apply(s, t, k);
    m.fracture()->split(t);
    if (check) bound = m.safety * s.critical_time_step();
    timer.stop();
    total.stop();
    ++phases[phase].steps;
    phases[phase].t_end = t;
    if (const contact::Contact* c = s.contact(); c != nullptr && s.contact_searching()) {
      phases[phase].candidates += static_cast<double>(c->statistics().candidates);
      phases[phase].tested += static_cast<double>(c->statistics().tested);
      phases[phase].in_contact += static_cast<double>(c->statistics().in_contact);
    }
    if (s.mesh_version() != version) {
      version = s.mesh_version();
      fragments = fragments::label(s.mesh().tri, s.nodes()).count;
      if (phase == 0) phase = 1;
      if (phase == 1 && fragments >= kFragmentedPerTriangle * static_cast<double>(nt)) {
        phase = 2;
        profile_from_here();
      }
    }
    phases[phase].fragments = fragments;
  }
  const contact::Statistics& st = m.contact()->statistics();
  fmt::print(
      "bench_fdem phases: borehole block (configs/verification/borehole-block.json), {} "
      "triangles, {} thread(s), to {:.2e} s: {:.2f} CPU s, {:.2f} wall s; bare elastic kernel "
      "{:.2f} M triangle-steps / CPU s; at the end {} split nodes, {} contact triangles, {} "
      "candidates, {} in contact, {} rebuilds, {} updates after split passes{}\n",
      nt, omp_get_max_threads(), t, total.cpu, total.wall, bare * 1e-6,
      m.fracture()->split_nodes(), st.triangles, st.candidates, st.in_contact, st.rebuilds,
      st.updates, s.finite() ? "" : " (NOT FINITE)");
  print_phases(phases, nt, bare);
}

// --- scaling: pre-fragmented rock ---------------------------------------------------------

constexpr double kCell = 0.01;            ///< m, the structured mesh's cell side
constexpr double kTrianglesPerCell = 9;   ///< triangles per Voronoi fragment, about
constexpr double kFragmentSpeed = 2.0;    ///< m/s, bound of each velocity component
constexpr double kYoung = 50e9, kDensity = 4200;

/// A square of about `target` triangles cut into Voronoi fragments, each with its own nodes.
/// `boundary` gets one flag per node: 1 on a fragment's boundary (vertex-pair nodes).
mesh::Mesh fragmented_square(std::size_t target, std::vector<std::uint8_t>& boundary,
                             std::vector<std::int32_t>& fragment_of_node) {
  const int n = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(target) / 2.0)));
  const mesh::Mesh base = mesh::structured_rectangle(0, 0, n * kCell, n * kCell, n, n);
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  std::vector<double> bx = base.x, by = base.y;
  for (std::size_t k = 0; k < bx.size(); ++k) {
    const bool edge_x = bx[k] <= 0 || bx[k] >= n * kCell * (1 - 1e-12);
    const bool edge_y = by[k] <= 0 || by[k] >= n * kCell * (1 - 1e-12);
    if (!edge_x) bx[k] += 0.1 * kCell * u(rng);
    if (!edge_y) by[k] += 0.1 * kCell * u(rng);
  }
  // Seeds on a jittered lattice of pitch a (a² = area of kTrianglesPerCell triangles): the
  // nearest seed of a point is among the 3 x 3 lattice cells around its own.
  const double a = kCell * std::sqrt(kTrianglesPerCell / 2.0);
  const int ns = static_cast<int>(std::ceil(n * kCell / a)) + 1;
  std::vector<double> sx(static_cast<std::size_t>(ns * ns)), sy(sx.size());
  for (int j = 0; j < ns; ++j)
    for (int i = 0; i < ns; ++i) {
      sx[static_cast<std::size_t>(i + ns * j)] = (i + u01(rng)) * a;
      sy[static_cast<std::size_t>(i + ns * j)] = (j + u01(rng)) * a;
    }
  mesh::Mesh m;
  std::vector<std::int32_t> cell(base.triangles());
  for (std::size_t e = 0; e < base.triangles(); ++e) {
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; ++k) {
      cx += bx[static_cast<std::size_t>(base.tri[3 * e + static_cast<std::size_t>(k)])] / 3;
      cy += by[static_cast<std::size_t>(base.tri[3 * e + static_cast<std::size_t>(k)])] / 3;
    }
    const int ci = static_cast<int>(cx / a), cj = static_cast<int>(cy / a);
    double best = 1e300;
    for (int j = std::max(0, cj - 1); j <= std::min(ns - 1, cj + 1); ++j)
      for (int i = std::max(0, ci - 1); i <= std::min(ns - 1, ci + 1); ++i) {
        const auto q = static_cast<std::size_t>(i + ns * j);
        const double d = std::hypot(cx - sx[q], cy - sy[q]);
        if (d < best) best = d, cell[e] = static_cast<std::int32_t>(q);
      }
  }
  // Every (node, fragment) its own node.
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> copies(base.nodes());
  for (std::size_t e = 0; e < base.triangles(); ++e)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(base.tri[3 * e + static_cast<std::size_t>(k)]);
      std::int32_t id = -1;
      for (const auto& [c, node] : copies[v])
        if (c == cell[e]) id = node;
      if (id < 0) {
        id = m.add_node(bx[v], by[v]);
        copies[v].emplace_back(cell[e], id);
        fragment_of_node.push_back(cell[e]);
      }
      m.tri.push_back(id);
    }
  boundary.assign(m.nodes(), 0);
  for (std::size_t v = 0; v < copies.size(); ++v)
    if (copies[v].size() > 1)
      for (const auto& [c, node] : copies[v]) boundary[static_cast<std::size_t>(node)] = 1;
  return m;
}

struct ScaleRow {
  std::size_t triangles = 0;
  int fragments = 0;
  double ns_step = 0, ns_bare = 0;  ///< CPU ns per triangle-step
  contact::Statistics stats;
};

/// CPU ns per triangle-step of `steps` steps of a solid on `m` (contact when `boundary` is
/// not empty), after `warm` untimed ones.
double time_solid(const mesh::Mesh& m, const std::vector<std::uint8_t>* boundary,
                  const std::vector<std::int32_t>& fragment_of_node, int warm, int steps,
                  contact::Statistics* stats) {
  fem::Solid s(mesh::Mesh(m),
               material::StVenantKirchhoff{material::lame(kYoung, 0.25, material::Plane::strain)},
               kDensity, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-kFragmentSpeed, kFragmentSpeed);
  std::vector<double> fvx, fvy;
  for (std::size_t k = 0; k < s.nodes(); ++k) {
    const auto f = static_cast<std::size_t>(fragment_of_node[k]);
    while (fvx.size() <= f) fvx.push_back(u(rng)), fvy.push_back(u(rng));
    s.vx[k] = fvx[f];
    s.vy[k] = fvy[f];
  }
  if (boundary != nullptr) {
    auto c = std::make_unique<contact::Contact>(
        contact::Parameters{.penalty = 10 * kYoung, .friction = 0.6});
    c->set_vertex_pair_nodes(*boundary);
    s.set_contact(std::move(c), kYoung, true);
  }
  s.compute_forces(0, false);
  const double dt = 0.9 * contact::stable_time_step(s.cfl_time_step(), kYoung, 10 * kYoung);
  for (int k = 1; k <= warm; ++k) s.step(dt, k * dt, false);
  Timer t;
  t.start();
  for (int k = warm + 1; k <= warm + steps; ++k) s.step(dt, k * dt, false);
  t.stop();
  if (stats != nullptr && s.contact() != nullptr) *stats = s.contact()->statistics();
  return 1e9 * t.cpu / (static_cast<double>(s.triangles()) * steps);
}

/// The median over repetitions of time_solid: the same 40 steps (after 10) at every size, so
/// that each size runs the same physical interval; small sizes repeated up to about 2e7
/// triangle-steps.
double median_solid(const mesh::Mesh& m, const std::vector<std::uint8_t>* boundary,
                    const std::vector<std::int32_t>& fragment_of_node, contact::Statistics* stats) {
  constexpr int kWarm = 10, kSteps = 40;
  const int reps = std::clamp(
      static_cast<int>(2e7 / (kSteps * static_cast<double>(m.triangles()))), 1, 25);
  std::vector<double> t;
  for (int r = 0; r < reps; ++r)
    t.push_back(time_solid(m, boundary, fragment_of_node, kWarm, kSteps, stats));
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[static_cast<std::size_t>(reps / 2)];
}

ScaleRow scale_row(std::size_t target) {
  std::vector<std::uint8_t> boundary;
  std::vector<std::int32_t> fragment_of_node;
  mesh::Mesh m = fragmented_square(target, boundary, fragment_of_node);
  ScaleRow r;
  r.triangles = m.triangles();
  r.fragments = fragments::label(m.tri, m.nodes()).count;
  r.ns_step = median_solid(m, &boundary, fragment_of_node, &r.stats);
  r.ns_bare = median_solid(m, nullptr, fragment_of_node, nullptr);
  return r;
}

void run_scaling(const std::vector<double>& sizes) {
  fmt::print(
      "bench_fdem scaling: pre-fragmented rock (Voronoi fragments of ~{} triangles, random "
      "rigid velocities within ±{} m/s, contact mu 0.6 with vertex pairs at fragment "
      "boundaries), {} thread(s), CPU time\n",
      kTrianglesPerCell, kFragmentSpeed, omp_get_max_threads());
  fmt::print(
      "| triangles | fragments | ns / triangle-step (CPU) | bare kernel ns / triangle-step | "
      "ratio to bare | ratio to the first size | candidates / tri | tested / tri | in "
      "contact / tri | rebuilds |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  double first = 0;
  for (const double target : sizes) {
    const ScaleRow r = scale_row(static_cast<std::size_t>(target));
    if (first == 0) first = r.ns_step;
    const auto n = static_cast<double>(r.triangles);
    fmt::print("| {} | {} | {:.1f} | {:.1f} | {:.2f} | {:.3f} | {:.2f} | {:.2f} | {:.3f} | {} |\n",
               r.triangles, r.fragments, r.ns_step, r.ns_bare, r.ns_step / r.ns_bare,
               r.ns_step / first, static_cast<double>(r.stats.candidates) / n,
               static_cast<double>(r.stats.tested) / n,
               static_cast<double>(r.stats.in_contact) / n, r.stats.rebuilds);
    std::fflush(stdout);
  }
}

// --- early: issue 5's first 800 steps --------------------------------------------------------

void run_early(bool fracture_on, bool contact_on, int steps) {
  nlohmann::json geo = {{"type", "block_with_hole"},
                        {"size", {1.0, 1.0}},
                        {"centre", {0.0, 0.0}},
                        {"hole", {{"shape", "circle"}, {"size", 0.05}, {"offset", {0.0, 0.0}}}}};
  mesh::GeneratedMesh gen = mesh::make_mesh(geo, 0.0155, true);
  const mesh::BoundaryEdges edges = mesh::boundary_edges(gen.mesh, gen.is_hole);
  std::array<bool, mesh::kSides> wet{};
  wet[static_cast<std::size_t>(mesh::Side::hole)] = true;
  fem::Solid s(std::move(gen.mesh),
               material::StVenantKirchhoff{material::lame(28e9, 0.1, material::Plane::strain)},
               4200, 1.0);
  loads::EdgeLoad* edge_load = s.set_load(std::make_unique<loads::UniformPressureLoad>(
      loads::wetted_edges(edges, wet), loads::PressurePulse{1e8, 2e-5, 0}));
  std::unique_ptr<fracture::Fracture> f;
  if (fracture_on) {
    f = std::make_unique<fracture::Fracture>(s, fracture::Params{5e6, 50, 1.0, true, 28e9}, edges,
                                             wet);
    f->set_load(edge_load);
  }
  if (contact_on)
    s.set_contact(std::make_unique<contact::Contact>(contact::Parameters{.penalty = 10 * 28e9}),
                  28e9, false);  // one intact body: no search before a split
  s.compute_forces(0, false);
  const double dt = 0.9 * contact::stable_time_step(s.cfl_time_step(), 28e9, 10 * 28e9);
  const std::size_t nt = s.triangles();
  Timer t;
  t.start();
  for (int k = 1; k <= steps; ++k) {
    s.step(dt, k * dt, false);
    if (f) f->split(k * dt);
  }
  t.stop();
  fmt::print(
      "early, fracture {:3}, contact {:3}: {} triangles, {} steps to {:.2e} s: {:.2f} M "
      "triangle-steps / CPU s{}\n",
      fracture_on ? "on" : "off", contact_on ? "on" : "off", nt, steps, steps * dt,
      static_cast<double>(nt) * steps / t.cpu * 1e-6, s.finite() ? "" : " (NOT FINITE)");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "phases";
  if (mode == "phases") {
    run_phases(argc > 2 ? std::atof(argv[2]) : 5e-4);
  } else if (mode == "scaling") {
    std::vector<double> sizes;
    for (int i = 2; i < argc; ++i) sizes.push_back(std::atof(argv[i]));
    if (sizes.empty()) sizes = {1e4, 1e5, 1e6};
    run_scaling(sizes);
  } else if (mode == "early") {
    const int steps = argc > 2 ? std::atoi(argv[2]) : 800;  // ~2e-4 s at the contact step
    run_early(true, true, steps);
    run_early(true, false, steps);
    run_early(false, false, steps);
  } else {
    fmt::print(stderr,
               "bench_fdem: unknown mode '{}'; use phases [end_time], scaling [triangles...] or "
               "early [steps]\n",
               mode);
    return 1;
  }
  return 0;
}
