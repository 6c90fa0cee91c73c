// blast_test_tracer — a participant in a folder of its own (docs/CONTRIBUTING.md, "Adding a
// gas model"): the tracer model of tracer.hpp, its keys in schema.cpp. It follows the
// participant loop of common/coupling/participant.hpp step by step.
//
// Per window it publishes energy_in = source N t (EnergyIn), stored = sum z (EnergyOut),
// decayed = the integral of rate z so far (EnergyOut) and mean = stored / N (Diagnostic).
#include "common/config/schema.hpp"
#include "common/coupling/participant.hpp"
#include "tests/coupling/participants/tracer/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <vector>

namespace tracer = blast::testing::tracer;
using blast::coupling::Participant;
using blast::coupling::ScalarRole;

int main(int argc, char** argv) {
  if (blast::config::describe_if_asked(argc, argv, tracer::description)) return 0;
  std::optional<Participant> p;
  try {
    // 1. Attach; 2. the run and this participant's section of the resolved scene.
    p.emplace(argc, argv);
    const auto scene = blast::config::load_json_file(p->sceneFile());
    const tracer::Params prm = tracer::params_of(scene.at(p->name()));
    const std::size_t n = p->nodeCount();
    std::vector<double> z(n, 0.0);
    // 3. Initial data; 4. fields and scalars.
    std::ranges::fill(p->writeData(prm.field), 0.0);
    p->initialize({{prm.field},
                   {},
                   {{"energy_in", ScalarRole::EnergyIn},
                    {"stored", ScalarRole::EnergyOut},
                    {"decayed", ScalarRole::EnergyOut},
                    {"mean", ScalarRole::Diagnostic}},
                   {}});
    // 5. The coupling loop.
    double energy_in = 0.0, decayed = 0.0;
    while (p->isCouplingOngoing()) {
      const double dt = std::min(prm.time_step, p->maxTimeStepSize());
      double stored = 0.0;
      for (double& zi : z) {
        const tracer::Step s = tracer::step(zi, prm.source, prm.rate, dt);
        zi = s.z;
        decayed += s.decayed;
        stored += zi;
      }
      energy_in += prm.source * static_cast<double>(n) * dt;
      std::ranges::copy(z, p->writeData(prm.field).begin());
      p->writeScalar("energy_in", energy_in);
      p->writeScalar("stored", stored);
      p->writeScalar("decayed", decayed);
      p->writeScalar("mean", stored / static_cast<double>(n));
      p->advance(dt);
    }
    // 6. Done.
    p->finalize();
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tracer: {}\n", e.what());
    if (p) p->abort(e.what());
    return 1;
  }
}
