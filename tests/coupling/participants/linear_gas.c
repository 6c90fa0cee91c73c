/* The gas half of the linear test model (tests/coupling/participants/linear_ode.hpp), written
 * in C against common/coupling/blast_participant.h only: what a third-party gas solver in C does (docs/COUPLING.md).
 * It describes its keys (--describe), reads them from its scene section with the option
 * readers, declares scalars with their roles, and must reproduce the C++ participant of the
 * same model window by window (tests/coupling/CInterface.cpp).
 *
 * Besides the C++ participant's scalars (first, last, mean) it publishes a budget of its ODE,
 * u' = -r u + g f, summed over the nodes: what came in (the initial values and the integral
 * of g f, exact for f linear in a sub-step), what is held (u) and what decayed (the integral
 * of r u by the trapezoidal rule), and the relative balance error, which the coupler's
 * end-of-run summary adds up as an energy budget.
 *
 * On-disk restart (docs/COUPLING.md, "Restart"): its state is y, source and decayed, in a file
 * with a header (magic, scene hash, time, node count) and a checksum; a state that does not
 * fit this run is refused naming the file. */
#include "common/coupling/blast_participant.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The --describe document: one model, the keys of its scene section with their defaults. */
static const char* const kDescription =
    "{\"blastsim_describe\": 1, \"models\": {\"linear-ode\": {"
    "\"doc\": \"per G-node n the linear ODE dy/dt = gain_n x - rate_n y, x being the solid "
    "field; rate_n = rate (1 + node_spread n/(N-1)), gain_n likewise (written in C)\","
    "\"writes\": [\"pressure\"], \"order\": 0,"
    "\"keys\": {\"doc\": \"the linear-ode gas in C\", \"keys\": ["
    "{\"key\": \"rate\", \"kind\": \"number\", \"doc\": \"decay rate\", \"default\": 1500,"
    " \"unit\": \"1/s\", \"range\": {\"min\": 0, \"max\": null}},"
    "{\"key\": \"gain\", \"kind\": \"number\", \"doc\": \"gain on the solid field\","
    " \"default\": 800, \"unit\": \"1/s\"},"
    "{\"key\": \"initial\", \"kind\": \"number\", \"doc\": \"initial value\", \"default\": 0},"
    "{\"key\": \"node_spread\", \"kind\": \"number\", \"doc\": \"growth of rate_n along the "
    "nodes\", \"default\": 0.5, \"range\": {\"min\": 0, \"max\": 10}},"
    "{\"key\": \"time_step\", \"kind\": \"number\", \"doc\": \"own sub-step\","
    " \"default\": 7e-6, \"unit\": \"s\", \"range\": {\"min\": 0, \"max\": null,"
    " \"min_exclusive\": true}}]}}}}";

typedef struct model {
  double rate, gain, spread, initial, step;
} model;

/* Exact solution of u' = -r u + g f(t) over [0, h], f linear from f0 to f1. */
static double exact_step(double u0, double r, double g, double f0, double f1, double h) {
  const double rh = r * h;
  double phi1, phi2;
  if (rh < 1e-4) {
    phi1 = h * (1.0 - rh / 2.0 + rh * rh / 6.0 - rh * rh * rh / 24.0);
    phi2 = h * (0.5 - rh / 6.0 + rh * rh / 24.0 - rh * rh * rh / 120.0);
  } else {
    phi1 = -expm1(-rh) / r;
    phi2 = (h - phi1) / rh;
  }
  return u0 * exp(-rh) + g * (f0 * phi1 + (f1 - f0) * phi2);
}

static int fail(blast_participant* p, const char* what) {
  fprintf(stderr, "gas (C): %s: %s\n", what, blast_participant_last_error(p));
  blast_participant_abort(p, blast_participant_last_error(p));
  blast_participant_destroy(p);
  return 1;
}

/* The model's keys, from this participant's section of the resolved scene. */
static int read_model(blast_participant* p, model* m) {
  return blast_participant_option_double(p, "rate", &m->rate) ||
         blast_participant_option_double(p, "gain", &m->gain) ||
         blast_participant_option_double(p, "node_spread", &m->spread) ||
         blast_participant_option_double(p, "initial", &m->initial) ||
         blast_participant_option_double(p, "time_step", &m->step);
}

/* Declares the budget's scalars with their roles; first, last, mean go to initialize. */
static int declare_scalars(blast_participant* p) {
  return blast_participant_declare_scalar(p, "source", BLAST_SCALAR_ENERGY_IN) ||
         blast_participant_declare_scalar(p, "held", BLAST_SCALAR_ENERGY_OUT) ||
         blast_participant_declare_scalar(p, "decayed", BLAST_SCALAR_ENERGY_OUT) ||
         blast_participant_declare_scalar(p, "balance_error", BLAST_SCALAR_BALANCE_ERROR) ||
         /* the largest |balance_error| the coupler's end summary should expect: the
            trapezoidal decay's error at these steps is far below it */
         blast_participant_declare_target(p, "balance_error", 1e-6);
}

/* The gas state: the values, the budget's running sums. */
typedef struct state {
  double* y;
  double source, decayed;
} state;

static const char kStateMagic[8] = {'B', 'L', 'G', 'A', 'S', 'C', '0', '1'};

static uint64_t fnv1a64(const unsigned char* bytes, size_t n, uint64_t h) {
  for (size_t i = 0; i < n; ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
  return h;
}

/* Writes the state whole: <file>.tmp, flushed, renamed. 0 on success. */
static int write_state(blast_participant* p, const state* st, size_t n) {
  const char* file = blast_participant_restart_path(p);
  if (!file) return 1;
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", file);
  FILE* f = fopen(tmp, "wb");
  if (!f) return 1;
  uint64_t head[3] = {blast_participant_scene_hash(p), 0, (uint64_t)n};
  const double t = blast_participant_time(p), sums[2] = {st->source, st->decayed};
  memcpy(&head[1], &t, sizeof t);
  uint64_t sum = fnv1a64((const unsigned char*)head, sizeof head, 0xcbf29ce484222325ull);
  sum = fnv1a64((const unsigned char*)st->y, n * sizeof(double), sum);
  sum = fnv1a64((const unsigned char*)sums, sizeof sums, sum);
  int ok = fwrite(kStateMagic, 1, 8, f) == 8 && fwrite(head, sizeof head, 1, f) == 1 &&
           fwrite(st->y, sizeof(double), n, f) == n && fwrite(sums, sizeof sums, 1, f) == 1 &&
           fwrite(&sum, sizeof sum, 1, f) == 1;
  ok = fflush(f) == 0 && ok;
  ok = fclose(f) == 0 && ok;
  return !(ok && rename(tmp, file) == 0);
}

/* Reads the state of a resumed run; 0 on success, else a message on stderr naming the file. */
static int read_state(blast_participant* p, state* st, size_t n) {
  const char* file = blast_participant_restart_path(p);
  if (!file) return 1;
  FILE* f = fopen(file, "rb");
  char magic[8];
  uint64_t head[3], sum = 0;
  double sums[2];
  const int read = f && fread(magic, 1, 8, f) == 8 && fread(head, sizeof head, 1, f) == 1 &&
                   head[2] == n && fread(st->y, sizeof(double), n, f) == n &&
                   fread(sums, sizeof sums, 1, f) == 1 && fread(&sum, sizeof sum, 1, f) == 1 &&
                   fgetc(f) == EOF;
  if (f) fclose(f);
  uint64_t want = fnv1a64((const unsigned char*)head, sizeof head, 0xcbf29ce484222325ull);
  want = fnv1a64((const unsigned char*)st->y, n * sizeof(double), want);
  want = fnv1a64((const unsigned char*)sums, sizeof sums, want);
  double t;
  memcpy(&t, &head[1], sizeof t);
  if (!read || memcmp(magic, kStateMagic, 8) != 0 || sum != want ||
      head[0] != blast_participant_scene_hash(p) || t != blast_participant_time(p)) {
    fprintf(stderr, "gas (C): restart state '%s' is refused: missing, short, corrupt, or of "
            "another scene, time or grid\n", file);
    return 1;
  }
  st->source = sums[0];
  st->decayed = sums[1];
  return 0;
}

int main(int argc, char** argv) {
  const char* const* args = (const char* const*)argv;
  const int described = blast_describe_if_asked(argc, args, kDescription);
  if (described != 0) return described == 1 ? 0 : 1;

  /* 1. Attach; read the model. */
  blast_participant* p = blast_participant_create(argc, args);
  if (!p) return 1;
  model m;
  if (read_model(p, &m)) return fail(p, "reading the scene section");
  const size_t n = blast_participant_node_count(p);
  double* y = malloc(n * sizeof(double));
  double* f0 = calloc(n, sizeof(double));
  double* f1 = calloc(n, sizeof(double));
  double source = 0.0, decayed = 0.0;
  state st;

  /* 2. Initial data, then declare fields and scalars. */
  double* w = blast_participant_write_data(p, "pressure");
  for (size_t i = 0; i < n; ++i) {
    w[i] = y[i] = m.initial;
    source += m.initial;
  }
  const char* writes[] = {"pressure"};
  const char* reads[] = {"solid_volume"};
  const char* scalars[] = {"first", "last", "mean"};
  if (declare_scalars(p) || blast_participant_declare_restart(p)) return fail(p, "declare");
  if (blast_participant_initialize(p, writes, 1, reads, 1, scalars, 3)) return fail(p, "initialize");
  st.y = y;
  if (blast_participant_is_restart(p)) {
    if (read_state(p, &st, n)) return fail(p, "reading the restart state");
    source = st.source;
    decayed = st.decayed;
  }

  /* 3. The coupling loop. */
  while (blast_participant_is_coupling_ongoing(p)) {
    st.source = source;
    st.decayed = decayed;
    if (blast_participant_requires_writing_restart(p) &&
        (write_state(p, &st, n) || blast_participant_restart_written(p)))
      return fail(p, "writing the restart state");
    const double left = blast_participant_max_time_step_size(p);
    const double dt = m.step < left ? m.step : left;
    const double tau0 = blast_participant_time(p) - blast_participant_window_start(p);
    if (blast_participant_read_data_at(p, "solid_volume", tau0, f0, n) ||
        blast_participant_read_data_at(p, "solid_volume", tau0 + dt, f1, n))
      return fail(p, "read");
    double held = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double s = n > 1 ? 1.0 + m.spread * (double)i / (double)(n - 1) : 1.0;
      const double r = m.rate * s, g = m.gain * s, u0 = y[i];
      y[i] = exact_step(u0, r, g, f0[i], f1[i], dt);
      source += g * 0.5 * (f0[i] + f1[i]) * dt;
      decayed += r * 0.5 * (u0 + y[i]) * dt;
      held += y[i];
    }
    w = blast_participant_write_data(p, "pressure");  /* every value, every window */
    for (size_t i = 0; i < n; ++i) w[i] = y[i];
    if (blast_participant_write_scalar(p, "first", y[0]) ||
        blast_participant_write_scalar(p, "last", y[n - 1]) ||
        blast_participant_write_scalar(p, "mean", held / (double)n) ||
        blast_participant_write_scalar(p, "source", source) ||
        blast_participant_write_scalar(p, "held", held) ||
        blast_participant_write_scalar(p, "decayed", decayed) ||
        blast_participant_write_scalar(p, "balance_error",
                                       (source - held - decayed) / fmax(fabs(source), 1e-300)))
      return fail(p, "write_scalar");
    if (blast_participant_advance(p, dt)) return fail(p, "advance");
  }

  /* 4. Done. */
  if (blast_participant_finalize(p)) return fail(p, "finalize");
  blast_participant_destroy(p);
  free(y);
  free(f0);
  free(f1);
  return 0;
}
