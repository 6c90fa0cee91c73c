/* blast_participant.h — the C interface of a blastsim participant (docs/DESIGN.md §2).
 *
 * For solvers in C, Fortran (bind(C)) or Python (ctypes): link libblast_participant.so and
 * include this header; nothing else of blastsim is needed. It wraps the C++ class
 * blast::coupling::Participant (participant.hpp) one to one; read that header for the
 * semantics of each call. Every function that can fail returns 0 on success and a non-zero
 * code otherwise; blast_participant_last_error() then holds the message. On BLAST_ABORTED
 * or BLAST_PROTOCOL_ERROR, print the message and exit non-zero.
 *
 * The order of calls a solver must make:
 *
 *   blast_participant* p = blast_participant_create(argc, argv);   NULL: see stderr
 *   blast_participant_grid(p, &g);  blast_participant_has_data(p, "solid_volume");
 *   double* w = blast_participant_write_data(p, "pressure");   fill the start-time values
 *   blast_participant_initialize(p, writes, n_writes, reads, n_reads, scalars, n_scalars);
 *   while (blast_participant_is_coupling_ongoing(p)) {
 *     double dt = fmin(my_dt, blast_participant_max_time_step_size(p));
 *     const double* r = blast_participant_read_data(p, "solid_volume");   window start
 *     (or blast_participant_read_data_at(p, "solid_volume", tau, out))
 *     step(dt);
 *     w = blast_participant_write_data(p, "pressure");            fill window-end values
 *     blast_participant_write_scalar(p, "gas_mass", m);
 *     blast_participant_advance(p, dt);               blocks at the window end
 *   }
 *   blast_participant_finalize(p);
 *   blast_participant_destroy(p);
 *
 * Pointers returned by read/write_data stay valid until the next advance. Arrays hold one
 * double per interface-grid node, node (i, j) at index i + (nx + 1) j.
 */
#ifndef BLAST_PARTICIPANT_H
#define BLAST_PARTICIPANT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum blast_status {
  BLAST_OK = 0,
  BLAST_ABORTED = 1,        /* the run was stopped elsewhere: exit non-zero */
  BLAST_PROTOCOL_ERROR = 2, /* incompatible segment or calls out of order */
  BLAST_ERROR = 3           /* any other failure */
};

typedef struct blast_participant blast_participant;

typedef struct blast_grid {
  int64_t nx, ny;     /* cells in x and y */
  double origin[2];   /* lower-left corner (m) */
  double cell_size;   /* side of a square cell (m) */
  double thickness;   /* out-of-plane thickness (m) */
} blast_grid;

/* Attaches to the run named by --blast-segment and --blast-participant in argv.
 * Returns NULL on failure, after printing the reason to stderr. */
blast_participant* blast_participant_create(int argc, const char* const* argv);
void blast_participant_destroy(blast_participant* p);
const char* blast_participant_last_error(const blast_participant* p);

const char* blast_participant_name(const blast_participant* p);
void blast_participant_grid(const blast_participant* p, blast_grid* grid);
size_t blast_participant_node_count(const blast_participant* p);
/* The resolved scene (JSON file) of this run. */
const char* blast_participant_scene_file(const blast_participant* p);
int blast_participant_has_data(const blast_participant* p, const char* field);

int blast_participant_initialize(blast_participant* p, const char* const* writes, size_t n_writes,
                                 const char* const* reads, size_t n_reads,
                                 const char* const* scalars, size_t n_scalars);
int blast_participant_is_coupling_ongoing(const blast_participant* p);
double blast_participant_max_time_step_size(const blast_participant* p);
int blast_participant_advance(blast_participant* p, double dt);
int blast_participant_finalize(blast_participant* p);
int blast_participant_abort(blast_participant* p, const char* message);

double blast_participant_time(const blast_participant* p);
double blast_participant_window_start(const blast_participant* p);
double blast_participant_window_end(const blast_participant* p);
uint64_t blast_participant_window_index(const blast_participant* p);
int blast_participant_requires_output(const blast_participant* p);
int blast_participant_set_max_next_window(blast_participant* p, double seconds);

/* Partner's values at the window start (NULL on error). */
const double* blast_participant_read_data(blast_participant* p, const char* field);
int blast_participant_is_end_data_available(const blast_participant* p);
/* Partner's values at window start + tau into out[node_count]. */
int blast_participant_read_data_at(blast_participant* p, const char* field, double tau,
                                   double* out, size_t count);
/* This participant's slot for the window-end values (NULL on error). */
double* blast_participant_write_data(blast_participant* p, const char* field);
int blast_participant_write_scalar(blast_participant* p, const char* name, double value);

#ifdef __cplusplus
}
#endif

#endif /* BLAST_PARTICIPANT_H */
