// blast::solid::contact — how the contact's loops share their work (docs/SOLID.md, "Threads";
// docs/CONTACT.md §12). A loop whose iterations write only entries of their own gives the
// same bits however its iterations are shared; it runs
//  - as tasks of the calling team when the contact runs on one thread of a team of several
//    (fem::Solid::forces_beside_contact: the contact on the first thread, the internal forces
//    and the load on the second, which then takes the tasks left),
//  - else on a parallel loop of its own when the work is worth a team (threaded),
//  - else on the calling thread.
#pragma once

#include <omp.h>

#include <cstddef>

namespace blast::solid::contact {

/// Candidates (or slots) below this take the serial loops: waking the team costs more than
/// they do.
inline constexpr std::size_t kThreadPairs = 2048;

/// On a parallel loop of its own: enough work, several threads, and not called from inside
/// a team (whose threads are busy with their own parts).
inline bool threaded(std::size_t work) {
  return work >= kThreadPairs && omp_get_max_threads() > 1 && !omp_in_parallel();
}

/// The caller is one thread of a team of several (fem::Solid::forces_beside_contact).
inline bool on_team_thread() { return omp_in_parallel() && omp_get_num_threads() > 1; }

/// The loop's work is shared (as tasks or on a parallel loop of its own): the ranges of the
/// box filter and of the dense candidate scan are fixed by this alone.
inline bool shared(std::size_t work) {
  return work >= kThreadPairs && (on_team_thread() || threaded(work));
}

/// Below this work a loop makes no tasks for the other threads of its team: they are awake
/// already (at the region's barrier or in their own part), so a task costs far less than a
/// team's wake-up, and two of kTaskGrain hits (about 40 us) are worth sharing.
inline constexpr std::size_t kTaskWork = 512;

/// body(i) for every i in [0, n), in tasks of `grain` iterations (on_team_thread) or on a
/// parallel loop (threaded(work)) or on the calling thread; body writes only entries of its
/// own i. `work` measures the loop for the thresholds (iterations, candidates).
template <class Body>
void for_each_index(std::size_t n, std::size_t grain, std::size_t work, Body&& body) {
  if (work >= kTaskWork && n >= 2 * grain && on_team_thread()) {
#pragma omp taskloop grainsize(grain)
    for (std::size_t i = 0; i < n; ++i) body(i);
  } else {
#pragma omp parallel for schedule(static) if (threaded(work))
    for (std::size_t i = 0; i < n; ++i) body(i);
  }
}

}  // namespace blast::solid::contact
