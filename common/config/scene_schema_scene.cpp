// blast::config — the `scene` section: what the run is called, how long it lasts, what it
// writes.
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

namespace {

ObjectSchema output_section() {
  ObjectSchema output("what is written to the results folder, and how often");
  output.string("folder", "", {}, "results folder, any path (no NUL, not only '.'); empty: results/<scene.name>")
      .number("every", 0.0, "s", Range::non_negative(),
              "interval between field outputs; 0: initial and final state only")
      .number("history_every", 0.0, "s", Range::non_negative(),
              "interval between rows of histories.csv; 0: every coupling window");
  return output;
}

}  // namespace

ObjectSchema scene_section() {
  ObjectSchema scene("the run: its name, simulated time span and output");
  scene.string("name", Required{}, {},
               "name of the run and of its folder results/<name>: 1 to 64 characters of A-Z, "
               "a-z, 0-9, '.', '_', '-', not starting with '.'")
      .string("description", "", {},
              "what the scene models and where its values come from (free text, kept in run.json)")
      .number("start_time", 0.0, "s", Range::non_negative(), "simulated time at the start")
      .number("end_time", Required{}, "s", Range::positive(), "simulated time at the end")
      .number("progress_interval", 2.0, "s", Range::positive(),
              "wall-clock seconds between progress lines")
      .object("output", output_section(), Presence::Defaulted);
  return scene;
}

}  // namespace blast::config
