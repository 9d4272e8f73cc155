// The real-time set-up of a control thread (board/rt): what it was asked for is done, or
// refused with a warning naming the step and the reason, and the thread runs on either way.
// Each case runs in its own thread, so the test process keeps its own scheduling.
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "rt/realtime_setup.hpp"

namespace concerto::board {
namespace {

template <class F>
void in_thread(F&& f) {
  std::thread t(std::forward<F>(f));
  t.join();
}

TEST(RealtimeSetup, NothingAskedNothingDone) {
  in_thread([] {
    const RealtimeResult r = configure_realtime({false, 0, -1});
    EXPECT_FALSE(r.memory_locked);
    EXPECT_FALSE(r.fifo);
    EXPECT_FALSE(r.pinned);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings;
    int policy = -1;
    sched_param p{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
    EXPECT_EQ(policy, SCHED_OTHER);
  });
}

TEST(RealtimeSetup, PinsToTheRequestedCpu) {
  in_thread([] {
    const RealtimeResult r = configure_realtime({false, 0, 0});
    ASSERT_TRUE(r.pinned) << r.warnings;
    cpu_set_t set;
    CPU_ZERO(&set);
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(0, &set));
  });
}

// A CPU the machine does not have and a priority SCHED_FIFO does not have: refused with a
// warning each, nothing else changed.
TEST(RealtimeSetup, RefusedStepsFallBackWithAWarning) {
  in_thread([] {
    const RealtimeResult r = configure_realtime({false, 150, CPU_SETSIZE - 1});
    EXPECT_FALSE(r.fifo);
    EXPECT_FALSE(r.pinned);
    EXPECT_NE(r.warnings.find("warning: SCHED_FIFO not permitted ("), std::string::npos) << r.warnings;
    EXPECT_NE(r.warnings.find("warning: CPU affinity not permitted ("), std::string::npos) << r.warnings;
    int policy = -1;
    sched_param p{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
    EXPECT_EQ(policy, SCHED_OTHER);
  });
}

// Where the host permits SCHED_FIFO (root, CAP_SYS_NICE or an RLIMIT_RTPRIO), the thread
// gets exactly the priority asked for; where it does not, the warning says so.
TEST(RealtimeSetup, FifoAtTheRequestedPriorityOrAWarning) {
  in_thread([] {
    const RealtimeResult r = configure_realtime({false, 10, -1});
    int policy = -1;
    sched_param p{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
    if (r.fifo) {
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(p.sched_priority, 10);
      EXPECT_TRUE(r.warnings.empty()) << r.warnings;
    } else {
      EXPECT_EQ(policy, SCHED_OTHER);
      EXPECT_NE(r.warnings.find("SCHED_FIFO"), std::string::npos) << r.warnings;
    }
  });
}

TEST(RealtimeSetup, LocksMemoryOrWarns) {
  in_thread([] {
    const RealtimeResult r = configure_realtime({true, 0, -1});
    if (r.memory_locked) {
      EXPECT_TRUE(r.warnings.empty()) << r.warnings;
      EXPECT_EQ(munlockall(), 0);  // leave the test process as it was
    } else {
      EXPECT_NE(r.warnings.find("mlockall"), std::string::npos) << r.warnings;
    }
  });
}

}  // namespace
}  // namespace concerto::board
