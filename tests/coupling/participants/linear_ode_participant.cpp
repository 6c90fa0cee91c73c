// A test participant of the coupling runtime: the linear ODE model of
// tests/coupling/participants/linear_ode.hpp, built once per side (BLAST_LINEAR_ODE_SIDE),
// "solid" or "gas". Its main follows the participant loop of
// common/coupling/participant.hpp step by step, like every blastsim solver.
//
// Published scalars per window: the state at the first and last node and its mean; with
// interface_work also 'work', sum_n of the integral of y_n dx_n (x: solid, y: gas), by the
// trapezoidal rule over each sub-step: the gas integrates its own y against the x it reads
// (whose change since its last read it sees at once), the solid the y it reads against its own
// x; the two differ by the coupling error (docs/COUPLING.md §15). The work and the last x read
// are part of the checkpoint and of the restart state (appended to the values).
// Fault injection (scene key <role>.fault): hang at a time, exit at a time, pretend to
// speak another protocol version, only call getters from a time on, advance past the window
// end, read a field of its choice, exit on an error without abort(), and ignore the
// checkpoints of implicit coupling (never ask for them).
//
// Implicit coupling: the state (the values and the output counter) is saved when
// requiresWritingCheckpoint() and restored when requiresReadingCheckpoint(); a window run
// again from its checkpoint with the same input gives the same bits (tests/coupling/ImplicitRestart.cpp).
//
// On-disk restart (docs/COUPLING.md, "Restart"): it writes its state (the values and the
// output counter) when requiresWritingRestart() and resumes from it when isRestart()
// (linear_ode_restart.hpp); fault.ignore_restarts and fault.no_restart misbehave.
#include "common/coupling/participant.hpp"
#include "tests/coupling/participants/linear_ode.hpp"
#include "tests/coupling/participants/linear_ode_restart.hpp"
#include "tests/coupling/participants/linear_ode_schema.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

using blast::coupling::Participant;
using json = nlohmann::json;

std::string option(int argc, char** argv, const std::string& name) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  throw std::runtime_error("missing option " + name);
}

json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the scene file " + file);
  return json::parse(in);
}

/// The fault injection's protocol version (0: the real one). It must be known before
/// attaching, so it is read from the scene file on the command line, tolerantly: a scene
/// that cannot be read here is reported after the attach, which checks the segment first.
int fault_protocol_version(int argc, char** argv, const std::string& role) {
  try {
    return read_json(option(argc, argv, "--blast-scene"))
        .at(role)
        .at("fault")
        .at("protocol_version")
        .get<int>();
  } catch (const std::exception&) {
    return 0;
  }
}

/// The faults that misuse the library or only look busy: getters only (never advancing),
/// an advance() past the window end, a read of the field fault.read_field.
void inject_protocol_faults(Participant& p, const json& fault, const std::string& theirs,
                            std::vector<double>& scratch) {
  const double getters_at = fault.at("getters_at").get<double>();
  if (getters_at >= 0 && p.time() >= getters_at)
    for (;;) {  // looks busy, proves nothing: the coupler must declare it hung
      (void)p.isCouplingOngoing();
      (void)p.time();
      (void)p.maxTimeStepSize();
      if (p.hasData(theirs)) p.readDataAt(theirs, 0.0, scratch);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  const double overrun_at = fault.at("overrun_at").get<double>();
  if (overrun_at >= 0 && p.time() >= overrun_at) p.advance(2.0 * p.maxTimeStepSize() + 1e-12);
  const std::string field = fault.at("read_field").get<std::string>();
  if (!field.empty()) (void)p.readData(field);
}

/// On-disk restart (linear_ode_restart.hpp): in a resumed run, the state and the output
/// counter of the set it resumes from.
void resume(const Participant& p, std::vector<double>& u, int& outputs) {
  if (!p.isRestart()) return;
  blast::testing::LinearOdeState s =
      blast::testing::read_state(p.restartPath(), p.sceneHash(), p.time(), u.size());
  u = std::move(s.u);
  outputs = static_cast<int>(s.outputs);
}

/// The restart state the coupler asks for at the window start (unless fault.ignore_restarts).
void write_restart(Participant& p, const json& fault, const std::vector<double>& u, int outputs) {
  if (fault.at("ignore_restarts").get<bool>() || !p.requiresWritingRestart()) return;
  blast::testing::write_state(p.restartPath(), {p.sceneHash(), p.time(), outputs, u});
  p.restartWritten();
}

/// What it writes, reads (`theirs`, empty when uncoupled) and publishes; restart support
/// unless fault.no_restart.
blast::coupling::Interface interface_of(const std::string& mine, const std::string& theirs,
                                        const json& fault, bool work, bool solid) {
  blast::coupling::Interface iface{{mine}, {}, {"first", "last", "mean"}, {}};
  using blast::coupling::ScalarRole;
  if (work)
    iface.scalars.emplace_back("work", solid ? ScalarRole::InterfaceWorkReceived
                                             : ScalarRole::InterfaceWorkDone);
  iface.restart = !fault.at("no_restart").get<bool>();
  if (!theirs.empty()) iface.reads.push_back(theirs);
  return iface;
}

/// Whether this participant reports its errors with abort() (fault.report_errors).
bool report_errors(const Participant& p, const std::string& role) {
  try {
    return read_json(p.sceneFile()).at(role).at("fault").at("report_errors").get<bool>();
  } catch (const std::exception&) {
    return true;
  }
}

/// interface_work: the state u of n values grows by the last x read (NaN until the first
/// sub-step reads it) and the work.
void with_work_state(std::vector<double>& u, std::size_t n) {
  u.insert(u.end(), n, std::numeric_limits<double>::quiet_NaN());
  u.push_back(0.0);
}

/// The mean of the first n values (the nodes' state).
double mean_of(const std::vector<double>& u, std::size_t n) {
  return std::accumulate(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(n), 0.0) /
         static_cast<double>(n);
}

/// One sub-step of every node. With interface work, u holds the n values, then the last x
/// read (the gas) and the work, whose increment over the sub-step is added.
/// The source (its value, its start) and the sub-step's start time `t0`: what it adds exactly.
struct Source {
  double value = 0.0, start = 0.0, t0 = 0.0;
};

/// The scene's source (keys source, source_start) for a sub-step from t0.
Source source_at(const json& cfg, double t0) {
  return {cfg.at("source").get<double>(), cfg.at("source_start").get<double>(), t0};
}

void step_nodes(const blast::testing::LinearOde& ode, bool work, bool solid, std::size_t n,
                double dt, const std::vector<double>& f0, const std::vector<double>& f1,
                const Source& source, std::vector<double>& u) {
  double dw = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = ode.scale(i, n);
    const double old = u[i];
    u[i] = blast::testing::LinearOde::step(u[i], ode.rate * s, ode.gain * s, f0[i], f1[i], dt) +
           blast::testing::LinearOde::source_step(ode.rate * s, source.value, source.start,
                                                  source.t0, dt);
    if (!work) continue;
    if (solid) {
      dw += 0.5 * (f0[i] + f1[i]) * (u[i] - old);  // the y read against its own x
    } else {
      if (std::isnan(u[n + i])) u[n + i] = f0[i];  // the first read of the run
      dw += 0.5 * (old + u[i]) * (f1[i] - u[n + i]);  // its own y against the x read
      u[n + i] = f1[i];
    }
  }
  if (work) u[2 * n] += dw;
}

}  // namespace

int main(int argc, char** argv) {
  if (blast::testing::describe_if_asked(argc, argv, BLAST_LINEAR_ODE_SIDE)) return 0;
  std::optional<Participant> p;
  std::string role = "linear-ode";
  try {
    // 1. Attach to the run (the segment is checked before the scene file it names is read).
    role = option(argc, argv, "--blast-participant");
    const int version = fault_protocol_version(argc, argv, role);
    blast::coupling::LayoutExpectation expect;
    if (version > 0) expect.protocol_version = static_cast<std::uint32_t>(version);
    p.emplace(argc, argv, expect);
    const json cfg = read_json(p->sceneFile()).at(role);
    const json& fault = cfg.at("fault");
    const bool solid = std::string_view(BLAST_LINEAR_ODE_SIDE) == "solid";  // its side, not its name
    const std::string mine = solid ? "solid_volume" : "pressure";
    const std::string theirs = solid ? "pressure" : "solid_volume";
    const bool coupled = p->hasData(theirs);

    // 2. Model and initial data.
    const blast::testing::LinearOde ode{cfg.at("rate").get<double>(), cfg.at("gain").get<double>(),
                                        cfg.at("node_spread").get<double>()};
    const double own_dt = cfg.at("time_step").get<double>();
    const std::size_t n = p->nodeCount();
    std::vector<double> u(n, cfg.at("initial").get<double>());
    std::vector<double> f0(n, 0.0), f1(n, 0.0);
    std::copy(u.begin(), u.end(), p->writeData(mine).begin());
    // interface_work: u is followed by the last x read (n values, the gas) and the work.
    const bool work = cfg.at("interface_work").get<bool>() && coupled;

    // 3. Declare fields and scalars.
    p->initialize(interface_of(mine, coupled ? theirs : "", fault, work, solid));
    int outputs = 0;  // output requests so far, each logged with its time
    if (work) with_work_state(u, n);
    resume(*p, u, outputs);

    // 4. The coupling loop.
    const double hang_at = fault.at("hang_at").get<double>();
    const double exit_at = fault.at("exit_at").get<double>();
    const bool checkpoints = !fault.at("ignore_checkpoints").get<bool>();
    std::vector<double> saved_u;  // the checkpoint: the state at the window start
    int saved_outputs = 0;
    while (p->isCouplingOngoing()) {
      if (checkpoints && p->requiresWritingCheckpoint()) {
        saved_u = u;
        saved_outputs = outputs;
      }
      write_restart(*p, fault, u, outputs);
      const double dt = std::min(own_dt, p->maxTimeStepSize());
      const double tau0 = p->time() - p->windowStart();
      if (coupled) {
        p->readDataAt(theirs, tau0, f0);
        p->readDataAt(theirs, tau0 + dt, f1);
      }
      step_nodes(ode, work, solid, n, dt, f0, f1, source_at(cfg, p->time()), u);
      if (work) p->writeScalar("work", u[2 * n]);
      std::copy_n(u.begin(), n, p->writeData(mine).begin());
      p->writeScalar("first", u.front());
      p->writeScalar("last", u[n - 1]);
      p->writeScalar("mean", mean_of(u, n));
      if (hang_at >= 0 && p->time() >= hang_at)
        for (;;) ::pause();  // stops responding: the coupler must detect it
      if (exit_at >= 0 && p->time() >= exit_at) std::_Exit(3);
      inject_protocol_faults(*p, fault, theirs, f0);
      p->advance(dt);
      if (checkpoints && p->requiresReadingCheckpoint()) {
        u = saved_u;
        outputs = saved_outputs;
      }
      if (p->requiresOutput()) fmt::print("{}: output {} at t = {:.9e} s\n", role, ++outputs, p->time());
    }
    // 5. Done.
    p->finalize();
    fmt::print("{}: finished at t = {:.6e} s\n", role, p->time());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: {}\n", role, e.what());
    if (p && report_errors(*p, role)) p->abort(e.what());
    return 1;
  }
}
