// blast::config — the `coupling` section: how the coupler drives the participants.
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

ObjectSchema coupling_section() {
  ObjectSchema coupling("how the coupler advances the participants, window by window");
  coupling
      .string("scheme", "serial-explicit", {"serial-explicit", "parallel-explicit"},
              "how the participants take turns in a window: one after the other, the second "
              "using the first's new values (serial), or both at once from the last exchange "
              "(parallel); implicit schemes are planned, not yet available")
      .number("window", Required{}, "s", Range::positive(), "length of a coupling time window")
      .number("timeout", 30.0, "s", Range::positive(),
              "a participant that shows no progress for this long is declared hung")
      .number("startup_timeout", 30.0, "s", Range::positive(),
              "time a participant has to attach and initialize");
  return coupling;
}

}  // namespace blast::config
