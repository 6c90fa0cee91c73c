#include "gas_solver/checkpoint.hpp"

#include "common/io/state_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace blast::gas {
namespace {

// A member added to State, Balance or Counters must be added to the lists below: these sizes
// say so at compile time (docs/CONTRIBUTING.md rule 9: a bug of ours).
static_assert(sizeof(State) == 31 * sizeof(std::vector<double>) + sizeof(double),
              "State changed: save and load the new member in gas_solver/checkpoint.cpp");
static_assert(sizeof(Balance) == 8 * sizeof(double),
              "Balance changed: save and load the new member in gas_solver/checkpoint.cpp");
static_assert(sizeof(Counters) == 4 * sizeof(long) + sizeof(long long) + sizeof(int) + 4 +
                                      3 * sizeof(double),
              "Counters changed: save and load the new member in gas_solver/checkpoint.cpp");

/// Every array of State whose length the grid fixes, by its record name.
template <class S, class F>
void for_each_array(S& s, F&& f) {
  f("M", s.M), f("U", s.U), f("p", s.p), f("Vs0", s.Vs0), f("V", s.V), f("Vp", s.Vp);
  f("phi", s.phi), f("rho", s.rho), f("T", s.T), f("e", s.e), f("c2", s.c2), f("Vx", s.Vx);
  f("p_pad", s.p_pad), f("coef", s.coef), f("coef_e", s.coef_e), f("q", s.q), f("r", s.r);
  f("Es", s.Es), f("Es_p", s.Es_p), f("row_a", s.row_a), f("row_b", s.row_b);
  f("row_c", s.row_c), f("row_d", s.row_d), f("row_w", s.row_w);
}

/// The cracks' mobility: empty (no crack flow yet) or one value per element.
template <class S, class F>
void for_each_crack_array(S& s, F&& f) {
  f("kc_xx", s.kc_xx), f("kc_yy", s.kc_yy), f("kc_xy", s.kc_xy);
  f("kc_px", s.kc_px), f("kc_py", s.kc_py), f("kc_ss", s.kc_ss);
}

std::array<double, 8> balance_values(const Balance& b) {
  return {b.initial_mass, b.initial_energy, b.released_mass, b.released_energy,
          b.escaped_mass, b.escaped_energy, b.work,          b.clipped_mass};
}

Balance balance_of(const std::vector<double>& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
}

std::array<std::int64_t, 6> counter_counts(const Counters& c) {
  return {c.substeps, c.step8_iterations, c.step8_max_iterations, c.step8_isentropic_work,
          c.newton_iterations, c.linear_iterations};
}

std::array<double, 3> counter_times(const Counters& c) {
  return {c.min_step, c.last_bound, c.window_start};
}

std::array<double, 5> grid_values(const grid::Grid& g) {
  return {static_cast<double>(g.nx), static_cast<double>(g.ny), g.a, g.x0, g.y0};
}

std::vector<std::uint8_t> bytes_of(std::string_view text) { return {text.begin(), text.end()}; }

io::StateHeader header(double time, std::uint64_t scene_hash) {
  return {std::string(kStateMagic), kStateVersion, scene_hash, time};
}

void read_solver_scalars(io::StateReader& in, GasSolver& solver) {
  std::vector<double> v;
  in.get("balance", v, 8);
  solver.balance = balance_of(v);
  std::vector<std::int64_t> c;
  in.get("counters", c, 6);
  Counters& k = solver.counters;
  k.substeps = static_cast<long>(c[0]);
  k.step8_iterations = static_cast<long long>(c[1]);
  k.step8_max_iterations = static_cast<int>(c[2]);
  k.step8_isentropic_work = static_cast<long>(c[3]);
  k.newton_iterations = static_cast<long>(c[4]);
  k.linear_iterations = static_cast<long>(c[5]);
  in.get("counter_times", v, 3);
  k.min_step = v[0];
  k.last_bound = v[1];
  k.window_start = v[2];
  const std::int64_t burnt = in.get_int("burnt");
  if (burnt < 0 || static_cast<std::uint64_t>(burnt) > solver.detonation.charge_nodes())
    in.fail("burnt", fmt::format("{} burns released, the scene's charges have {}", burnt,
                                 solver.detonation.charge_nodes()));
  const double floor = in.get_double("detonation_porosity_floor");
  solver.detonation.restore(static_cast<std::size_t>(burnt), floor);
  const double overlap = in.get_double("max_overlap");
  solver.restore_log_state(overlap, in.get_flag("warned_isentropic_work"));
}

}  // namespace

void save_state(const std::filesystem::path& file, const GasSolver& solver,
                std::string_view integrator, const LoopCounters& loop, std::uint64_t scene_hash) {
  io::StateWriter out(header(solver.t, scene_hash));
  out.put("grid", grid_values(solver.grid));
  out.put("integrator", bytes_of(integrator));
  out.put_int("charge_nodes", static_cast<std::int64_t>(solver.detonation.charge_nodes()));
  out.put("t", solver.t);
  for_each_array(solver.s, [&](std::string_view name, const std::vector<double>& v) {
    out.put(name, v);
  });
  for_each_crack_array(solver.s, [&](std::string_view name, const std::vector<double>& v) {
    out.put(name, v);
  });
  out.put("kc_limit", solver.s.kc_limit);
  out.put("peak_pressure", solver.s.peak_pressure);
  out.put("balance", balance_values(solver.balance));
  out.put("counters", counter_counts(solver.counters));
  out.put("counter_times", counter_times(solver.counters));
  out.put_int("burnt", static_cast<std::int64_t>(solver.detonation.burnt()));
  out.put("detonation_porosity_floor", solver.detonation.porosity_floor());
  out.put("max_overlap", solver.max_overlap());
  out.put_flag("warned_isentropic_work", solver.warned_isentropic_work());
  out.put_int("output_cycle", static_cast<std::int64_t>(loop.output_cycle));
  out.commit(file);
}

LoopCounters load_state(const std::filesystem::path& file, GasSolver& solver,
                        std::string_view integrator, std::uint64_t scene_hash) {
  io::StateReader in(file, header(0.0, scene_hash));
  std::vector<double> v;
  in.get("grid", v, 5);
  const std::array<double, 5> own = grid_values(solver.grid);
  if (!std::equal(v.begin(), v.end(), own.begin()))
    in.fail("grid", fmt::format("a {}x{} grid of cell {} m at ({}, {}), this scene's is {}x{} of "
                                "{} m at ({}, {})",
                                v[0], v[1], v[2], v[3], v[4], solver.grid.nx, solver.grid.ny,
                                solver.grid.a, solver.grid.x0, solver.grid.y0));
  std::vector<std::uint8_t> name;
  in.get("integrator", name, integrator.size());
  if (name != bytes_of(integrator))
    in.fail("integrator", fmt::format("written by another integrator, this scene's is '{}'",
                                      integrator));
  const std::int64_t charge_nodes = in.get_int("charge_nodes");
  if (charge_nodes != static_cast<std::int64_t>(solver.detonation.charge_nodes()))
    in.fail("charge_nodes", fmt::format("{} node burns, this scene's charges have {}",
                                        charge_nodes, solver.detonation.charge_nodes()));
  solver.t = in.get_double("t");
  if (solver.t != in.time())
    in.fail("t", fmt::format("{} s, the header says {} s", solver.t, in.time()));
  for_each_array(solver.s, [&](std::string_view field, std::vector<double>& a) {
    in.get(field, a, a.size());
  });
  const std::size_t elements = solver.grid.cell_count();
  for_each_crack_array(solver.s, [&](std::string_view field, std::vector<double>& a) {
    a = in.get_any(field);
    if (!a.empty() && a.size() != elements)
      in.fail(field, fmt::format("{} values, neither none nor one per element ({})", a.size(),
                                 elements));
  });
  solver.s.kc_limit = in.get_any("kc_limit");
  if (!solver.s.kc_limit.empty() && solver.s.kc_limit.size() != solver.grid.node_count())
    in.fail("kc_limit", fmt::format("{} values, neither none nor one per G-node ({})",
                                    solver.s.kc_limit.size(), solver.grid.node_count()));
  solver.s.peak_pressure = in.get_double("peak_pressure");
  read_solver_scalars(in, solver);
  const std::int64_t cycle = in.get_int("output_cycle");
  if (cycle < 0) in.fail("output_cycle", fmt::format("{}, not a cycle", cycle));
  in.finish();
  return {static_cast<std::uint64_t>(cycle)};
}

}  // namespace blast::gas
