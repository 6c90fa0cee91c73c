// The C interface of blast_participant.h over blast::coupling::Participant.
#include "common/coupling/blast_participant.h"

#include "common/coupling/participant.hpp"

#include <cstdio>
#include <memory>
#include <string>

struct blast_participant {
  std::unique_ptr<blast::coupling::Participant> impl;
  std::string error;
  std::string name;
  std::string scene;
};

namespace {

/// Runs `f`, turning exceptions into a status code and the stored message.
template <class F>
int guarded(blast_participant* p, F&& f) {
  if (p == nullptr) return BLAST_ERROR;
  try {
    f(*p->impl);
    return BLAST_OK;
  } catch (const blast::coupling::Aborted& e) {
    p->error = e.what();
    return BLAST_ABORTED;
  } catch (const blast::coupling::ProtocolError& e) {
    p->error = e.what();
    return BLAST_PROTOCOL_ERROR;
  } catch (const std::exception& e) {
    p->error = e.what();
    return BLAST_ERROR;
  }
}

std::vector<std::string> strings(const char* const* list, size_t n) {
  return list == nullptr ? std::vector<std::string>{} : std::vector<std::string>(list, list + n);
}

}  // namespace

extern "C" {

blast_participant* blast_participant_create(int argc, const char* const* argv) {
  try {
    auto p = std::make_unique<blast_participant>();
    p->impl = std::make_unique<blast::coupling::Participant>(argc, argv);
    p->name = p->impl->name();
    p->scene = p->impl->sceneFile();
    return p.release();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blast_participant_create: %s\n", e.what());
    return nullptr;
  }
}

void blast_participant_destroy(blast_participant* p) { delete p; }

const char* blast_participant_last_error(const blast_participant* p) {
  return p == nullptr ? "null participant" : p->error.c_str();
}

const char* blast_participant_name(const blast_participant* p) { return p->name.c_str(); }

void blast_participant_grid(const blast_participant* p, blast_grid* grid) {
  const auto& g = p->impl->grid();
  *grid = blast_grid{g.nx, g.ny, {g.x0, g.y0}, g.a, g.thickness};
}

size_t blast_participant_node_count(const blast_participant* p) { return p->impl->nodeCount(); }
const char* blast_participant_scene_file(const blast_participant* p) { return p->scene.c_str(); }
int blast_participant_has_data(const blast_participant* p, const char* field) {
  return p->impl->hasData(field) ? 1 : 0;
}

int blast_participant_initialize(blast_participant* p, const char* const* writes, size_t n_writes,
                                 const char* const* reads, size_t n_reads,
                                 const char* const* scalars, size_t n_scalars) {
  return guarded(p, [&](auto& q) {
    const std::vector<std::string> names = strings(scalars, n_scalars);
    q.initialize({strings(writes, n_writes), strings(reads, n_reads),
                  std::vector<blast::coupling::Scalar>(names.begin(), names.end()), {}});
  });
}

int blast_participant_is_coupling_ongoing(const blast_participant* p) {
  return p->impl->isCouplingOngoing() ? 1 : 0;
}

double blast_participant_max_time_step_size(const blast_participant* p) {
  return p->impl->isCouplingOngoing() ? p->impl->maxTimeStepSize() : 0.0;
}

int blast_participant_advance(blast_participant* p, double dt) {
  return guarded(p, [&](auto& q) { q.advance(dt); });
}
int blast_participant_finalize(blast_participant* p) {
  return guarded(p, [&](auto& q) { q.finalize(); });
}
int blast_participant_abort(blast_participant* p, const char* message) {
  return guarded(p, [&](auto& q) { q.abort(message); });
}

double blast_participant_time(const blast_participant* p) { return p->impl->time(); }
double blast_participant_window_start(const blast_participant* p) {
  return p->impl->windowStart();
}
double blast_participant_window_end(const blast_participant* p) { return p->impl->windowEnd(); }
uint64_t blast_participant_window_index(const blast_participant* p) {
  return p->impl->windowIndex();
}
int blast_participant_requires_output(const blast_participant* p) {
  return p->impl->requiresOutput() ? 1 : 0;
}
int blast_participant_set_max_next_window(blast_participant* p, double seconds) {
  return guarded(p, [&](auto& q) { q.setMaxNextWindow(seconds); });
}

const double* blast_participant_read_data(blast_participant* p, const char* field) {
  const double* data = nullptr;
  return guarded(p, [&](auto& q) { data = q.readData(field).data(); }) == BLAST_OK ? data
                                                                                  : nullptr;
}

int blast_participant_is_end_data_available(const blast_participant* p) {
  return p->impl->isEndDataAvailable() ? 1 : 0;
}

int blast_participant_read_data_at(blast_participant* p, const char* field, double tau,
                                   double* out, size_t count) {
  return guarded(p, [&](auto& q) { q.readDataAt(field, tau, {out, count}); });
}

double* blast_participant_write_data(blast_participant* p, const char* field) {
  double* data = nullptr;
  return guarded(p, [&](auto& q) { data = q.writeData(field).data(); }) == BLAST_OK ? data
                                                                                   : nullptr;
}

int blast_participant_write_scalar(blast_participant* p, const char* name, double value) {
  return guarded(p, [&](auto& q) { q.writeScalar(name, value); });
}

}  // extern "C"
