// blast::solid::restart — the state of a whole solid::Model (solid_solver/setup.hpp): the Solid
// with its contact, the fracture model and the edges of the load, in that order (the fracture's
// indices are checked against the loaded mesh). The time-step controller, the erosion and the
// outputs are main's and save themselves beside these records.
#pragma once

#include "solid_solver/restart/stream.hpp"
#include "solid_solver/setup.hpp"

namespace blast::solid::restart {

void save(Writer& w, const Model& m);
/// Into a Model built from the same scene (with its load attached); restart::Error names
/// the record that does not fit it.
void load(Reader& r, Model& m);

}  // namespace blast::solid::restart
