// blast::coupler — the reaper: a small process forked by the coupler that ends the
// participants' process groups if the coupler itself dies without doing it (SIGKILL, an OOM
// kill, a crash), so that nothing a participant or its wrapper script started survives a run
// (docs/COUPLING.md §11, docs/THREAT-MODEL.md).
//
// Why a process: PR_SET_PDEATHSIG ends each participant when the coupler dies, but not what a
// wrapper script left in the background (`sleep &`, the python behind `conda run`, mpirun's
// ranks): those are re-parented to init and live on. They stay in the participant's process
// group, though, and only someone alive can signal a group. The coupler tells the reaper, over
// a socket, each group it starts and each group it has ended; when the socket reads end-of-file
// (every copy of its write end closed: the coupler is gone, however it went), the reaper sends
// SIGKILL to every group still on its list and exits. After a normal end the list is empty.
//
// The reaper ignores the terminal's signals (a Ctrl-C reaches the coupler, which ends the run
// in order), holds nothing but the socket, allocates nothing after fork, and acts within
// milliseconds of the coupler's death, before a freed process-group id could be reused.
#pragma once

#include <sys/types.h>

namespace blast::coupler::reaper {

/// From now on, `group` (a participant's process-group id) is ended if the coupler dies
/// before calling released(group). Starts the reaper on first use. Never throws: without a
/// reaper (fork failed) the run goes on as before, PR_SET_PDEATHSIG still ending each child.
void watch(pid_t group);

/// The coupler has ended and reaped `group` itself: the reaper forgets it.
void released(pid_t group);

/// The reaper's pid (0: not started). For the tests.
pid_t pid();

}  // namespace blast::coupler::reaper
