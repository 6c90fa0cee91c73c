// The keys of the linear-ode test participant, per side (linear_ode_schema.hpp).
#include "tests/coupling/participants/linear_ode_schema.hpp"

#include <cassert>

namespace blast::testing {
namespace {

using config::ObjectSchema;
using config::Presence;
using config::Range;

/// What differs between the solid and the gas side.
struct Side {
  const char* doc;
  const char* writes;
  std::int64_t order;
  double rate;
  double gain;
  double initial;
  double time_step;
};

const Side kSolid{"a test participant: per G-node n the linear ODE dx/dt = -rate_n x + gain_n y, "
                  "y being the gas field; rate_n = rate (1 + node_spread n/(N-1))",
                  "solid_volume", 1, 2000.0, 1000.0, 1.0, 3e-7};
const Side kGas{"a test participant: per G-node n the linear ODE dy/dt = gain_n x - rate_n y, "
                "x being the solid field; rate_n = rate (1 + node_spread n/(N-1))",
                "pressure", 0, 1500.0, 800.0, 0.0, 7e-6};

/// Fault injection, for the tests of the coupling runtime.
ObjectSchema fault_section() {
  ObjectSchema fault("fault injection, for tests of the coupling runtime");
  fault
      .number("hang_at", -1.0, "s", Range::any(),
              "simulated time at which the participant stops responding; negative: never")
      .number("exit_at", -1.0, "s", Range::any(),
              "simulated time at which it exits with status 3; negative: never")
      .integer("protocol_version", 0, Range::closed(0, 1000000),
               "pretend to speak this protocol version; 0: the real one")
      .number("getters_at", -1.0, "s", Range::any(),
              "simulated time from which it only calls getters (never advances); negative: never")
      .number("overrun_at", -1.0, "s", Range::any(),
              "simulated time at which it advances past the window end; negative: never")
      .string("read_field", "", {},
              "a field it reads at the first sub-step (one the run does not exchange is a "
              "protocol error); empty: none")
      .boolean("ignore_checkpoints", false,
               "never ask requiresWritingCheckpoint()/requiresReadingCheckpoint() (implicit "
               "coupling), as a solver that forgot them does")
      .boolean("ignore_restarts", false,
               "declare restart support but never write the states asked for (never call "
               "restartWritten()), as a solver that forgot them does")
      .boolean("no_restart", false,
               "declare no restart support (Interface::restart false), as a solver that cannot "
               "write its state does")
      .boolean("report_errors", true,
               "call abort(message) on an error; false: exit 1 without it, as a careless "
               "solver does");
  return fault;
}

ObjectSchema linear_ode_keys(const Side& d) {
  ObjectSchema model(d.doc);
  model
      .number("rate", d.rate, "1/s", Range::non_negative(),
              "rate in the ODE above; rate_n grows from it along the nodes")
      .number("gain", d.gain, "1/s", Range::any(),
              "gain in the ODE above, on the other participant's field")
      .number("initial", d.initial, "1", Range::any(), "initial value at every node")
      .number("node_spread", 0.5, "1", Range::closed(0, 10),
              "relative growth of rate_n from the first to the last node")
      .number("time_step", d.time_step, "s", Range::positive(), "own sub-step inside each window")
      .number("source", 0.0, "1/s", Range::any(),
              "a constant added to the right-hand side above from source_start on (a sudden "
              "onset after a quiet phase, for adaptive windows)")
      .number("source_start", 0.0, "s", Range::non_negative(), "when the source switches on")
      .boolean("interface_work", false,
               "publish the scalar 'work', the sum over the nodes of the integral of y dx (the "
               "gas: InterfaceWorkDone, its own y against the x it reads; the solid: "
               "InterfaceWorkReceived, the y it reads against its own x), for adaptive windows")
      .object("fault", fault_section(), Presence::Defaulted);
  return model;
}

}  // namespace

config::Description linear_ode_description(const std::string& side) {
  assert((side == "solid" || side == "gas") && "a linear-ode executable plays solid or gas");
  const Side& d = side == "solid" ? kSolid : kGas;
  config::Description out;
  // It saves and restores its state for implicit coupling (linear_ode_participant.cpp).
  out.emplace("linear-ode", config::ModelDescription{d.doc, {d.writes}, d.order,
                                                     linear_ode_keys(d), true});
  return out;
}

bool describe_if_asked(int argc, const char* const* argv, const std::string& side) {
  return config::describe_if_asked(argc, argv, [&] { return linear_ode_description(side); });
}

}  // namespace blast::testing
