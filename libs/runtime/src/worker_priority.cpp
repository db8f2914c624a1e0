#include <runtime/worker_priority.hpp>

#include <algorithm>
#include <cerrno>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace msk::runtime {

bool lower_worker_priority() noexcept {
  // On Linux PRIO_PROCESS with a thread id sets that thread's nice value alone.
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if (now == -1 && errno != 0) return false;
  const int lowered = std::min(now + kWorkerNiceIncrement, 19);
  return ::setpriority(PRIO_PROCESS, tid, lowered) == 0;
}

}  // namespace msk::runtime
