// blast::config — the `solid` and `gas` sections: one alternative per model, selected by
// the section's "model" key.
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

namespace {

const char* const kExecutableDoc = "program to run; a bare name is looked up beside the coupler";

/// What differs between the solid and the gas test participant.
struct LinearOdeDefaults {
  const char* doc;
  const char* executable;
  double rate;
  double gain;
  double initial;
  double time_step;
};

/// Fault injection, for the tests of the coupling runtime.
ObjectSchema fault_section() {
  ObjectSchema fault("fault injection, for tests of the coupling runtime");
  fault
      .number("hang_at", -1.0, "s", Range::any(),
              "simulated time at which the participant stops responding; negative: never")
      .number("exit_at", -1.0, "s", Range::any(),
              "simulated time at which it exits with status 3; negative: never")
      .integer("protocol_version", 0, Range::closed(0, 1000000),
               "pretend to speak this protocol version; 0: the real one");
  return fault;
}

/// A test participant integrating one linear ODE per G-node.
ObjectSchema linear_ode_model(const LinearOdeDefaults& d) {
  ObjectSchema model(d.doc);
  model.string("executable", d.executable, {}, kExecutableDoc)
      .number("rate", d.rate, "1/s", Range::non_negative(),
              "rate in the ODE above; rate_n grows from it along the nodes")
      .number("gain", d.gain, "1/s", Range::any(),
              "gain in the ODE above, on the other participant's field")
      .number("initial", d.initial, "1", Range::any(), "initial value at every node")
      .number("node_spread", 0.5, "1", Range::closed(0, 10),
              "relative growth of rate_n from the first to the last node")
      .number("time_step", d.time_step, "s", Range::positive(), "own sub-step inside each window")
      .object("fault", fault_section(), Presence::Defaulted);
  return model;
}

/// A gas solver of a third party, speaking the coupling protocol.
ObjectSchema external_gas_model() {
  ObjectSchema model("a third-party gas solver, driven through the coupling protocol");
  model.string("executable", Required{}, {}, kExecutableDoc)
      .free_object("options", "passed to the solver as given, not checked here");
  return model;
}

}  // namespace

std::map<std::string, ObjectSchema> solid_models() {
  const LinearOdeDefaults linear_ode{
      "a test participant: per G-node n the linear ODE dx/dt = -rate_n x + gain_n y, y being "
      "the gas field; rate_n = rate (1 + node_spread n/(N-1))",
      "blast_test_linear_solid",
      2000.0,
      1000.0,
      1.0,
      3e-7};
  std::map<std::string, ObjectSchema> models;
  models.emplace("linear-ode", linear_ode_model(linear_ode));
  models.emplace("fdem", fdem_solid_model());
  return models;
}

std::map<std::string, ObjectSchema> gas_models() {
  const LinearOdeDefaults linear_ode{
      "a test participant: per G-node n the linear ODE dy/dt = gain_n x - rate_n y, x being "
      "the solid field; rate_n = rate (1 + node_spread n/(N-1))",
      "blast_test_linear_gas",
      1500.0,
      800.0,
      0.0,
      7e-6};
  std::map<std::string, ObjectSchema> models;
  models.emplace("linear-ode", linear_ode_model(linear_ode));
  models.emplace("external", external_gas_model());
  models.emplace("porous-flow", porous_flow_gas_model());
  return models;
}

}  // namespace blast::config
