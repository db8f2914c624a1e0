#include <runtime/worker_priority.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace msk::runtime {
namespace {

int thread_nice() { return ::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid))); }

TEST(WorkerPriority, LowersOnlyTheCallingThread) {
  const int process = thread_nice();
  int before = 0, after = 0;
  bool lowered = false;
  std::thread worker([&] {
    before = thread_nice();
    lowered = lower_worker_priority();
    after = thread_nice();
  });
  worker.join();
  ASSERT_TRUE(lowered);
  EXPECT_EQ(after, std::min(before + kWorkerNiceIncrement, 19));
  EXPECT_EQ(thread_nice(), process);  // the caller's own thread is untouched
}

}  // namespace
}  // namespace msk::runtime
