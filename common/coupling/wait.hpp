// blast::coupling — bounded waiting on a process-shared semaphore.
//
// No process ever blocks without a bound: it waits in slices of kPollInterval and runs a
// check between slices (is the peer alive, has anyone aborted). The check throws to stop.
#pragma once

#include <boost/date_time/posix_time/posix_time_types.hpp>
#include <boost/interprocess/sync/interprocess_semaphore.hpp>

#include <chrono>

namespace blast::coupling {

inline constexpr std::chrono::milliseconds kPollInterval{100};

/// Waits until `sem` is posted, calling `check()` every kPollInterval while it is not.
template <class Check>
void wait_polling(boost::interprocess::interprocess_semaphore& sem, Check&& check) {
  namespace pt = boost::posix_time;
  for (;;) {
    const auto deadline =
        pt::microsec_clock::universal_time() + pt::milliseconds(kPollInterval.count());
    if (sem.timed_wait(deadline)) return;
    check();
  }
}

}  // namespace blast::coupling
