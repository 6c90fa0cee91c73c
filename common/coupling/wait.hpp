// blast::coupling — bounded waiting on a process-shared semaphore.
//
// No process ever blocks without a bound: it waits in slices of kPollInterval and runs a
// check between slices (is the peer alive, has anyone aborted). The check throws to stop.
#pragma once

#include <boost/date_time/posix_time/posix_time_types.hpp>
#include <boost/interprocess/exceptions.hpp>
#include <boost/interprocess/sync/interprocess_semaphore.hpp>

#include <cerrno>
#include <chrono>

namespace blast::coupling {

inline constexpr std::chrono::milliseconds kPollInterval{100};

/// Before blocking, the coupler polls its semaphore for this long. A reply that arrives
/// within it costs a cache-line transfer (about 1 us) instead of a futex sleep and wake-up
/// (5-10 us on these machines); while a participant computes longer, the coupler burns at
/// most this much CPU per wait. Participants never spin: on two cores, three spinning
/// processes would starve the one that computes.
inline constexpr std::chrono::microseconds kSpinBeforeBlocking{20};

/// One timed wait of at most kPollInterval. False on timeout, and also when a signal
/// interrupted the wait (sem_timedwait is never restarted): the caller's checks run next.
inline bool timed_wait_slice(boost::interprocess::interprocess_semaphore& sem) {
  namespace pt = boost::posix_time;
  const auto deadline =
      pt::microsec_clock::universal_time() + pt::milliseconds(kPollInterval.count());
  try {
    return sem.timed_wait(deadline);
  } catch (const boost::interprocess::interprocess_exception& e) {
    if (e.get_native_error() == EINTR) return false;
    throw;
  }
}

/// Polls `sem` for kSpinBeforeBlocking; sets `taken` if it was posted meanwhile.
inline void spin_wait(boost::interprocess::interprocess_semaphore& sem, bool& taken) {
  const auto spin_until = std::chrono::steady_clock::now() + kSpinBeforeBlocking;
  do {
    if (sem.try_wait()) {
      taken = true;
      return;
    }
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  } while (std::chrono::steady_clock::now() < spin_until);
}

/// Waits until `sem` is posted, calling `check()` every kPollInterval while it is not.
template <class Check>
void wait_polling(boost::interprocess::interprocess_semaphore& sem, Check&& check) {
  for (;;) {
    if (timed_wait_slice(sem)) return;
    check();
  }
}

}  // namespace blast::coupling
