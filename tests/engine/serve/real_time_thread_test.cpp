// The pacing thread's SCHED_FIFO: raised for that thread alone, the threads it starts back on
// the default policy, and the old policy restored from any thread.
#include "engine/serve/real_time_thread.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <future>
#include <optional>
#include <string>
#include <thread>

namespace twin::engine {
namespace {

// the calling thread's policy without the reset-on-fork flag, and whether the flag is set
int Policy(bool* reset_on_fork = nullptr) {
  const int p = sched_getscheduler(0);
  if (reset_on_fork) *reset_on_fork = (p & SCHED_RESET_ON_FORK) != 0;
  return p & ~SCHED_RESET_ON_FORK;
}

TEST(RealTimeThread, RaisesTheCallingThreadAloneAndRestoresItFromAnyThread) {
  std::optional<RealTimeThread> rt;
  pid_t tid = 0;
  std::promise<void> raised, restored;
  std::thread pacing([&] {
    rt.emplace(10);
    tid = gettid();
    if (rt->raised()) {
      bool reset = false;
      EXPECT_EQ(Policy(&reset), SCHED_FIFO);
      EXPECT_TRUE(reset);
      sched_param p{};
      sched_getparam(0, &p);
      EXPECT_EQ(p.sched_priority, 10);
      // a thread it starts (as the camera's std::async) runs under the default policy
      EXPECT_EQ(std::async(std::launch::async, [] { return Policy(); }).get(), SCHED_OTHER);
    }
    raised.set_value();
    restored.get_future().wait();  // alive while the main thread restores it
  });
  raised.get_future().wait();
  EXPECT_NE(Policy(), SCHED_FIFO) << "the other threads stay as they were";
  const bool was_raised = rt->raised();
  const std::string why = rt->why();
  if (was_raised) {
    EXPECT_EQ(rt->priority(), 10);
    rt.reset();  // here, on the main thread
    EXPECT_EQ(sched_getscheduler(tid), SCHED_OTHER);
  }
  restored.set_value();
  pacing.join();
  if (!was_raised) GTEST_SKIP() << "this host refuses SCHED_FIFO: " << why;
}

TEST(RealTimeThread, PriorityZeroLeavesTheThreadAndARefusalSaysWhy) {
  {
    const RealTimeThread off(0);
    EXPECT_FALSE(off.raised());
    EXPECT_EQ(off.priority(), 0);
    EXPECT_EQ(off.why(), "");
    EXPECT_EQ(Policy(), SCHED_OTHER);
  }
  const RealTimeThread invalid(100);  // SCHED_FIFO's priorities are 1-99
  EXPECT_FALSE(invalid.raised());
  EXPECT_NE(invalid.why().find("priority 100 refused"), std::string::npos) << invalid.why();
  EXPECT_EQ(Policy(), SCHED_OTHER);
}

}  // namespace
}  // namespace twin::engine
