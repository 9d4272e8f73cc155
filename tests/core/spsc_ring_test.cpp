// The trace ring: order, full and empty, wrap-around and counted drops in one thread; two
// threads passing a million sequence numbers with none lost, duplicated or reordered except
// the counted drops; push and pop never allocate.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "concerto/core/spsc_ring.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

struct Record {
  std::uint64_t sequence;
  double value;
};

TEST(SpscRing, FifoFullEmptyAndDrops) {
  SpscRing<Record, 4> ring;
  Record r{};
  EXPECT_FALSE(ring.pop(r));
  for (std::uint64_t i = 0; i < 4; ++i) EXPECT_TRUE(ring.push({i, 0.5 * static_cast<double>(i)}));
  EXPECT_EQ(ring.size(), 4u);
  EXPECT_FALSE(ring.push({99, 0.0}));  // full: dropped, counted
  EXPECT_EQ(ring.dropped(), 1u);
  for (std::uint64_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(r));
    EXPECT_EQ(r.sequence, i);
    EXPECT_EQ(r.value, 0.5 * static_cast<double>(i));
  }
  EXPECT_FALSE(ring.pop(r));
  // Wrap-around many times over.
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ring.push({i, 0.0}));
    if (i % 3 == 2) {
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(ring.pop(r));
      EXPECT_EQ(r.sequence, i);
    }
  }
  EXPECT_EQ(ring.dropped(), 1u);
}

TEST(SpscRing, TwoThreadsLoseNothingButTheCountedDrops) {
  constexpr std::uint64_t kRecords = 1'000'000;
  auto ring = std::make_unique<SpscRing<Record, 1024>>();
  std::uint64_t received = 0, out_of_order = 0, last = 0;
  bool first = true;
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    Record r{};
    for (;;) {
      // done is read before the pop: an empty ring after the producer finished is final.
      const bool finished = done.load(std::memory_order_acquire);
      if (ring->pop(r)) {
        if ((!first && r.sequence <= last) || r.value != static_cast<double>(r.sequence)) ++out_of_order;
        first = false;
        last = r.sequence;
        ++received;
      } else if (finished) {
        break;
      }
    }
  });
  std::uint64_t accepted = 0;
  for (std::uint64_t i = 0; i < kRecords; ++i) accepted += ring->push({i, static_cast<double>(i)}) ? 1 : 0;
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(accepted + ring->dropped(), kRecords);
  EXPECT_GT(accepted, 0u);
}

TEST(SpscRing, PushAndPopDoNotAllocate) {
  auto ring = std::make_unique<SpscRing<Record, 256>>();
  Record r{};
  CountingScope scope;
  for (std::uint64_t i = 0; i < 10'000; ++i) {
    (void)ring->push({i, 1.0});
    if (i % 2 == 0) (void)ring->pop(r);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace concerto::test
