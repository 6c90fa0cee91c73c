/* The gas half of the linear test model (linear_ode.hpp), written in C against
 * blast_participant.h only: what a third-party gas solver in C does. Its parameters are
 * the defaults of the scene's linear-ode gas (rate 1500 1/s, gain 800 1/s, spread 0.5,
 * initial 0, step 7e-7 s), so that a run with it must reproduce a run with the C++ one. */
#include "common/coupling/blast_participant.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const double kRate = 1500.0, kGain = 800.0, kSpread = 0.5, kStep = 7.0e-7;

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
  blast_participant_destroy(p);
  return 1;
}

int main(int argc, char** argv) {
  /* 1. Attach. */
  blast_participant* p = blast_participant_create(argc, (const char* const*)argv);
  if (!p) return 1;
  const size_t n = blast_participant_node_count(p);
  double* y = calloc(n, sizeof(double));
  double* f0 = calloc(n, sizeof(double));
  double* f1 = calloc(n, sizeof(double));

  /* 2. Initial data, then declare fields and scalars. */
  double* w = blast_participant_write_data(p, "pressure");
  for (size_t i = 0; i < n; ++i) w[i] = y[i];
  const char* writes[] = {"pressure"};
  const char* reads[] = {"solid_volume"};
  const char* scalars[] = {"first", "last", "mean"};
  if (blast_participant_initialize(p, writes, 1, reads, 1, scalars, 3)) return fail(p, "initialize");

  /* 3. The coupling loop. */
  while (blast_participant_is_coupling_ongoing(p)) {
    const double left = blast_participant_max_time_step_size(p);
    const double dt = kStep < left ? kStep : left;
    const double tau0 = blast_participant_time(p) - blast_participant_window_start(p);
    if (blast_participant_read_data_at(p, "solid_volume", tau0, f0, n) ||
        blast_participant_read_data_at(p, "solid_volume", tau0 + dt, f1, n))
      return fail(p, "read");
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double s = n > 1 ? 1.0 + kSpread * (double)i / (double)(n - 1) : 1.0;
      y[i] = exact_step(y[i], kRate * s, kGain * s, f0[i], f1[i], dt);
      sum += y[i];
    }
    w = blast_participant_write_data(p, "pressure");
    for (size_t i = 0; i < n; ++i) w[i] = y[i];
    blast_participant_write_scalar(p, "first", y[0]);
    blast_participant_write_scalar(p, "last", y[n - 1]);
    blast_participant_write_scalar(p, "mean", sum / (double)n);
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
