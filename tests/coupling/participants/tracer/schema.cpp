// The tracer's keys, with the defaults of tracer.hpp's Params.
#include "tests/coupling/participants/tracer/schema.hpp"

namespace blast::testing::tracer {

using config::ObjectSchema;
using config::Range;

namespace {

ObjectSchema keys() {
  const Params d;
  ObjectSchema k("a test participant: per G-node dz/dt = source - rate z, integrated exactly; "
                 "writes z, reads nothing; publishes energy_in, stored, decayed and mean");
  k.string("field", d.field, {}, "the interface field it writes (give writes the same name)")
      .number("source", d.source, "W", Range::non_negative(), "energy fed into each G-node")
      .number("rate", d.rate, "1/s", Range::non_negative(), "decay rate of z")
      .number("time_step", d.time_step, "s", Range::positive(), "own sub-step inside each window");
  return k;
}

}  // namespace

config::Description description() {
  return config::single_model("tracer", {Params{}.field}, 2, keys());
}

Params params_of(const nlohmann::json& section) {
  return {section.at("field").get<std::string>(), section.at("source").get<double>(),
          section.at("rate").get<double>(), section.at("time_step").get<double>()};
}

}  // namespace blast::testing::tracer
