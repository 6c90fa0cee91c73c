/* blast_participant.h — the C interface of a blastsim participant (docs/COUPLING.md).
 *
 * For solvers in C, Fortran (bind(C)) or Python (ctypes; the ready binding is
 * common/coupling/python/blastsim_participant.py): link libblast_participant.so and include
 * this header; nothing else of blastsim is needed. It wraps the C++ class
 * blast::coupling::Participant (participant.hpp) one to one; that header has the semantics of
 * each call in more words.
 *
 * Errors: every function returning int returns BLAST_OK (0) on success and a blast_status
 * otherwise; blast_participant_last_error() then holds the message (valid until the next call
 * on the same participant). On BLAST_ABORTED or BLAST_PROTOCOL_ERROR print the message and
 * exit non-zero; on any other failure of your own call blast_participant_abort(p, why) first,
 * so that the coupler can report why.
 *
 * The coupler starts the program as
 *     EXE [arguments...] --blast-segment NAME --blast-participant SECTION --blast-scene FILE
 * and, when the scene section lets it describe itself (the default), first as
 *     EXE [arguments...] --describe
 * The order of calls a solver makes:
 *
 *   if (blast_describe_if_asked(argc, argv, MY_DESCRIPTION)) return 0;   see below
 *   blast_participant* p = blast_participant_create(argc, argv);   NULL: reason on stderr
 *   blast_participant_option_double(p, "rate", &rate);   own keys of the scene section
 *   blast_participant_grid(p, &g);  blast_participant_has_data(p, "solid_volume");
 *   double* w = blast_participant_write_data(p, "pressure");   fill the start-time values
 *   blast_participant_declare_scalar(p, "energy_in", BLAST_SCALAR_ENERGY_IN);   optional
 *   blast_participant_declare_field_file(p, "my_gas.h5");                       optional
 *   blast_participant_initialize(p, writes, n_writes, reads, n_reads, scalars, n_scalars);
 *   while (blast_participant_is_coupling_ongoing(p)) {
 *     double dt = fmin(my_dt, blast_participant_max_time_step_size(p));
 *     const double* r = blast_participant_read_data(p, "solid_volume");   window start
 *     (or blast_participant_read_data_at(p, "solid_volume", tau, out, n))
 *     step(dt);
 *     w = blast_participant_write_data(p, "pressure");     fill ALL window-end values
 *     blast_participant_write_scalar(p, "energy_in", e);
 *     blast_participant_advance(p, dt);                     blocks at the window end
 *   }
 *   blast_participant_finalize(p);
 *   blast_participant_destroy(p);
 *
 * Pointers returned by read/write_data stay valid until the next advance. Arrays hold one
 * double per interface-grid node, node (i, j) at index i + (nx + 1) j. The write slot is
 * double-buffered: it holds whatever was written into it two windows earlier, so every
 * window must write every value of every field it declared (docs/COUPLING.md).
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
  BLAST_ABORTED = 1,          /* the run was stopped elsewhere: exit non-zero */
  BLAST_PROTOCOL_ERROR = 2,   /* incompatible segment or calls out of order */
  BLAST_ERROR = 3,            /* any other failure */
  BLAST_OPTION_MISSING = 4,   /* option readers: no value at that path */
  BLAST_OPTION_WRONG_TYPE = 5, /* option readers: the value is not of the type asked for */
  BLAST_BUFFER_TOO_SMALL = 6  /* blast_participant_option_string: the text does not fit */
};

/* What a per-window scalar means to the coupler's end-of-run summary (the values of
 * ScalarRole in common/coupling/layout.hpp). The summary adds up, at the end of the run, the
 * ENERGY_IN scalars of all participants against their ENERGY_OUT scalars (the energy budget),
 * the INTERFACE_WORK_DONE ones against the INTERFACE_WORK_RECEIVED ones (the interface-work
 * check), and reports the largest |.| and the last value of every BALANCE_ERROR scalar. */
enum blast_scalar_role {
  BLAST_SCALAR_DIAGNOSTIC = 0,              /* a column of histories.csv, nothing more */
  BLAST_SCALAR_BALANCE_ERROR = 1,           /* a relative balance error (1) */
  BLAST_SCALAR_ENERGY_IN = 2,               /* energy that entered the scene so far (J) */
  BLAST_SCALAR_ENERGY_OUT = 3,              /* energy stored, dissipated or carried out (J) */
  BLAST_SCALAR_INTERFACE_WORK_DONE = 4,     /* work done on the others across the grid (J) */
  BLAST_SCALAR_INTERFACE_WORK_RECEIVED = 5  /* work received from the others (J) */
};

typedef struct blast_participant blast_participant;

typedef struct blast_grid {
  int64_t nx, ny;     /* cells in x and y */
  double origin[2];   /* lower-left corner (m) */
  double cell_size;   /* side of a square cell (m) */
  double thickness;   /* out-of-plane thickness (m) */
} blast_grid;

/* --- describing the program ------------------------------------------------------------- */

/* If one of argv[1..argc-1] is "--describe": prints description_json and a newline on
 * stdout and returns 1 (main then returns 0 without creating a participant). Else returns 0
 * and prints nothing. description_json is the --describe document of docs/COUPLING.md; if it
 * is not a JSON object with "blastsim_describe" and "models", nothing goes to stdout, the
 * reason goes to stderr and it returns -1 (exit non-zero). */
int blast_describe_if_asked(int argc, const char* const* argv, const char* description_json);

/* --- attaching ------------------------------------------------------------------------- */

/* Attaches to the run named by --blast-segment and --blast-participant in argv (the other
 * arguments are left to the solver). Returns NULL on failure, after printing the reason to
 * stderr (started by hand, without the coupler: the reason says so). */
blast_participant* blast_participant_create(int argc, const char* const* argv);
void blast_participant_destroy(blast_participant* p);
const char* blast_participant_last_error(const blast_participant* p);

/* The participant's name: its scene section ("gas"). */
const char* blast_participant_name(const blast_participant* p);
void blast_participant_grid(const blast_participant* p, blast_grid* grid);
size_t blast_participant_node_count(const blast_participant* p);
/* The resolved scene (JSON file) of this run: every default filled in. */
const char* blast_participant_scene_file(const blast_participant* p);
int blast_participant_has_data(const blast_participant* p, const char* field);

/* --- reading the participant's own scene section (no JSON parser needed) ----------------
 *
 * `path` is a dotted path inside this participant's section of the resolved scene, e.g.
 * "rate", "options.rate" (a describe-false section) or "explosive.vod"; an array element is
 * its index, "probes.0.name". Keys containing '.' cannot be reached. Each reader returns
 * BLAST_OK and sets *out, or leaves *out alone and returns
 *   BLAST_OPTION_MISSING     nothing at that path (last_error: "gas.options.rate: missing;
 *                            gas.options has the keys: ..."), or the path is malformed,
 *   BLAST_OPTION_WRONG_TYPE  the value is of another type (last_error names the path, the
 *                            value found and its type),
 *   BLAST_ERROR              the scene file cannot be read.
 * A missing option is not fatal: use your own default then (a describe-true section holds
 * every key of its model, defaults filled in by the coupler). */

/* Any JSON number. */
int blast_participant_option_double(blast_participant* p, const char* path, double* out);
/* A JSON integer (or a number with an integral value) that fits int64_t. */
int blast_participant_option_int64(blast_participant* p, const char* path, int64_t* out);
/* true or false; *out is 1 or 0. */
int blast_participant_option_bool(blast_participant* p, const char* path, int* out);
/* A JSON string, copied with its terminating NUL into buf[size]. If it needs more than
 * `size` bytes: BLAST_BUFFER_TOO_SMALL (last_error says how many), buf holds "" (if size > 0). */
int blast_participant_option_string(blast_participant* p, const char* path, char* buf,
                                    size_t size);
/* The number of elements of the array (or members of the object) at `path`. */
int blast_participant_option_count(blast_participant* p, const char* path, size_t* out);

/* --- declaring, then initializing -------------------------------------------------------
 *
 * Everything a participant publishes is declared before (or in) initialize: afterwards the
 * set of fields, scalars and field files is fixed, and writing an undeclared scalar is a
 * protocol error. */

/* Declares a per-window scalar with its role (enum blast_scalar_role). Before initialize
 * only (else BLAST_PROTOCOL_ERROR); a name declared twice or an unknown role: BLAST_ERROR.
 * The scalars published are the names given to initialize (in that order; Diagnostic
 * unless declared here with a role), then the names declared here and not given to
 * initialize (in the order declared). At most 64, names of 1 to 47 characters: checked by
 * initialize. Each is the histories.csv column "<participant>.<name>". */
int blast_participant_declare_scalar(blast_participant* p, const char* name, int role);
/* Gives a scalar declared above with BLAST_SCALAR_BALANCE_ERROR its target: the largest |.|
 * this model should keep to over the run, which the coupler's end summary judges (finite,
 * > 0). Before initialize only; another role, an undeclared name or a bad value: BLAST_ERROR. */
int blast_participant_declare_target(blast_participant* p, const char* name, double target);
/* Declares an HDF5 field file this participant writes into the results folder (the folder
 * of blast_participant_scene_file), for scene.xdmf: a bare file name ending in .h5, 4 to 63
 * characters, at most 4 files (checked by initialize). Before initialize only. */
int blast_participant_declare_field_file(blast_participant* p, const char* file_name);

/* Declares the fields it writes and reads and its scalars, reports ready and blocks until the
 * coupler's first window. Every `writes` entry must be a field this participant writes, every
 * `reads` entry a field of this run written by another (check with has_data). */
int blast_participant_initialize(blast_participant* p, const char* const* writes, size_t n_writes,
                                 const char* const* reads, size_t n_reads,
                                 const char* const* scalars, size_t n_scalars);

/* --- the coupling loop ------------------------------------------------------------------- */

int blast_participant_is_coupling_ongoing(const blast_participant* p);
/* What is left of the current window (0 outside the loop): the largest dt advance accepts. */
double blast_participant_max_time_step_size(const blast_participant* p);
/* Advances the participant's clock by dt, 0 < dt <= max_time_step_size. At the window end it
 * publishes the written fields and scalars and blocks until the coupler's next command. */
int blast_participant_advance(blast_participant* p, double dt);
/* After the loop, once the coupler has ended the run. */
int blast_participant_finalize(blast_participant* p);
/* Reports a failure of this participant; the coupler stops the run and prints `message`. */
int blast_participant_abort(blast_participant* p, const char* message);
/* Start-up progress before initialize ("meshing", "mapping set-up"): each report restarts the
 * coupler's coupling.startup_timeout (Participant::startupProgress in participant.hpp). */
int blast_participant_startup_progress(blast_participant* p, const char* what);

double blast_participant_time(const blast_participant* p);
double blast_participant_window_start(const blast_participant* p);
double blast_participant_window_end(const blast_participant* p);
uint64_t blast_participant_window_index(const blast_participant* p);
/* 1 right after an advance that completed a window ending at an output time. */
int blast_participant_requires_output(const blast_participant* p);
/* Implicit coupling (Participant::requiresWritingCheckpoint / requiresReadingCheckpoint in
 * participant.hpp, docs/COUPLING.md §13): 1 when the state must be saved now (top of the
 * loop, first iteration of a window) / restored now (right after the advance that ended an
 * iteration to be repeated). In an implicit window asking is required before advancing. */
int blast_participant_requires_writing_checkpoint(const blast_participant* p);
int blast_participant_requires_reading_checkpoint(const blast_participant* p);
int blast_participant_set_max_next_window(blast_participant* p, double seconds);

/* On-disk restart (docs/COUPLING.md, "Restart"; Participant in participant.hpp).
 * declare_restart, before initialize: this participant writes restart states and resumes from
 * them (else the coupler writes no restart sets in the run). requires_writing_restart: 1 at the
 * top of the loop when the state at the current time must be written whole to restart_path()
 * (as <file>.tmp, flushed, renamed), then restart_written() called before the next advance (an
 * advance without it is BLAST_PROTOCOL_ERROR). is_restart: 1 in a run resumed with
 * `coupler --restart`: after initialize, read the state from restart_path() and drop the
 * outputs of later times from the own files. restart_path: NULL on error; valid until the
 * next call of it. scene_hash: the resolved scene's hash, for the state file's header. */
int blast_participant_declare_restart(blast_participant* p);
int blast_participant_requires_writing_restart(const blast_participant* p);
const char* blast_participant_restart_path(blast_participant* p);
int blast_participant_restart_written(blast_participant* p);
int blast_participant_is_restart(const blast_participant* p);
uint64_t blast_participant_scene_hash(const blast_participant* p);

/* Partner's values at the window start (NULL on error). */
const double* blast_participant_read_data(blast_participant* p, const char* field);
/* 1 when the partner's window-end values are there already (a later participant of the
 * serial-explicit window). */
int blast_participant_is_end_data_available(const blast_participant* p);
/* Partner's values at window start + tau into out[count], count = node_count: linear in time
 * when is_end_data_available, else the window-start values. */
int blast_participant_read_data_at(blast_participant* p, const char* field, double tau,
                                   double* out, size_t count);
/* This participant's slot for the window-end values (before initialize: the start-time
 * values); NULL on error. Fill every value every window: see the top of this file. */
double* blast_participant_write_data(blast_participant* p, const char* field);
/* Sets a scalar declared at initialize; published at the window end. */
int blast_participant_write_scalar(blast_participant* p, const char* name, double value);

#ifdef __cplusplus
}
#endif

#endif /* BLAST_PARTICIPANT_H */
