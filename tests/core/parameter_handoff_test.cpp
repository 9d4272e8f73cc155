// The lock-free parameter hand-off: the reader sees each published set whole (never a mix
// of two), the newest one, and no set twice; writer and reader on two threads.
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "concerto/core/parameter_handoff.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

// Every field carries the same sequence number: a torn read shows as a mismatch.
struct Stamped {
  std::uint64_t a = 0;
  double b = 0.0;
  std::uint64_t c = 0;
};

TEST(ParameterHandoff, SingleThreadTakesTheNewestOnce) {
  ParameterHandoff<Stamped> h(Stamped{7, 7.0, 7});
  EXPECT_FALSE(h.take());
  EXPECT_EQ(h.current().a, 7u);
  h.publish({1, 1.0, 1});
  h.publish({2, 2.0, 2});
  ASSERT_TRUE(h.take());
  EXPECT_EQ(h.current().a, 2u) << "the newest set, the older one skipped";
  EXPECT_FALSE(h.take()) << "nothing new";
  EXPECT_EQ(h.current().c, 2u);
}

TEST(ParameterHandoff, ReaderNeverSeesATornOrOlderSet) {
  ParameterHandoff<Stamped> h;
  constexpr std::uint64_t kSets = 200000;
  std::atomic<bool> done{false};
  std::atomic<bool> started{false};
  std::atomic<bool> go{false};
  // The counting scope is process-wide: the writer thread is up (its start-up allocations
  // done) before it opens, and publishes only once it is open.
  std::thread writer([&] {
    started.store(true, std::memory_order_release);
    while (!go.load(std::memory_order_acquire)) std::this_thread::yield();
    for (std::uint64_t k = 1; k <= kSets; ++k) h.publish({k, static_cast<double>(k), k});
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, taken = 0, torn = 0, backwards = 0;
  auto read = [&] {
    if (!h.take()) return;
    const Stamped& s = h.current();
    ++taken;
    if (s.a != s.c || static_cast<double>(s.a) != s.b) ++torn;
    if (s.a <= last) ++backwards;
    last = s.a;
  };
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
  {
    CountingScope scope;
    go.store(true, std::memory_order_release);
    while (!done.load(std::memory_order_acquire)) read();
    read();
    EXPECT_EQ(scope.allocations(), 0u);
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_GT(taken, 0u);
  EXPECT_EQ(last, kSets) << "the last set published is the one the reader ends with";
}

}  // namespace
}  // namespace concerto::test
