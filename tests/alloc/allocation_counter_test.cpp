// The allocation counter's positive controls: every global allocation entry point counted
// exactly once, in the build's backend (replaced entry points, ASan's or TSan's hooks).

#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <malloc.h>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

// The backend this build must have (allocation_counter.hpp): the sanitizer decides.
#if defined(__SANITIZE_ADDRESS__)
constexpr CounterBackend kExpectedBackend = CounterBackend::kSanitizerHooks;
#elif defined(__SANITIZE_THREAD__)
constexpr CounterBackend kExpectedBackend = CounterBackend::kThreadSanitizerHooks;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr CounterBackend kExpectedBackend = CounterBackend::kSanitizerHooks;
#elif __has_feature(thread_sanitizer)
constexpr CounterBackend kExpectedBackend = CounterBackend::kThreadSanitizerHooks;
#else
constexpr CounterBackend kExpectedBackend = CounterBackend::kReplacedEntryPoints;
#endif
#else
constexpr CounterBackend kExpectedBackend = CounterBackend::kReplacedEntryPoints;
#endif

// Called through volatile pointers, the C functions are opaque to the optimizer: it
// cannot pair a malloc with its free and drop both, as it may for a visible call.
void* (*volatile g_malloc)(std::size_t) = &std::malloc;
void* (*volatile g_calloc)(std::size_t, std::size_t) = &std::calloc;
void* (*volatile g_realloc)(void*, std::size_t) = &std::realloc;
void (*volatile g_free)(void*) = &std::free;
int (*volatile g_posix_memalign)(void**, std::size_t, std::size_t) = &posix_memalign;
void* (*volatile g_aligned_alloc)(std::size_t, std::size_t) = &std::aligned_alloc;
void* (*volatile g_memalign)(std::size_t, std::size_t) = &memalign;
void* (*volatile g_valloc)(std::size_t) = &valloc;
char* (*volatile g_strdup)(const char*) = &strdup;

// Over-aligned for operator new: alignof above __STDCPP_DEFAULT_NEW_ALIGNMENT__ (16) makes
// a new-expression call the std::align_val_t forms.
struct alignas(64) Wide {
  double lanes[8];
};
static_assert(alignof(Wide) > __STDCPP_DEFAULT_NEW_ALIGNMENT__);

struct EntryPointCase {
  const char* name;
  void (*allocate_and_free)();
  std::uint64_t allocations;  // exactly what the counter must see, no more (no double counting)
  std::uint64_t deallocations;
};

// new-expressions may be elided in pairs ([expr.new]/14); escape() publishes each pointer
// so the allocation is observable and must happen.
const EntryPointCase kEntryPoints[] = {
    {"new", [] { int* p = new int(7); escape(p); delete p; }, 1, 1},
    {"new_array", [] { int* p = new int[16]; escape(p); delete[] p; }, 1, 1},
    {"aligned_new", [] { Wide* p = new Wide; escape(p); delete p; }, 1, 1},
    {"aligned_new_array", [] { Wide* p = new Wide[3]; escape(p); delete[] p; }, 1, 1},
    {"nothrow_new", [] { int* p = new (std::nothrow) int(3); escape(p); delete p; }, 1, 1},
    {"nothrow_new_array", [] { int* p = new (std::nothrow) int[5]; escape(p); delete[] p; }, 1, 1},
    {"nothrow_aligned_new", [] { Wide* p = new (std::nothrow) Wide; escape(p); delete p; }, 1, 1},
    {"nothrow_aligned_new_array", [] { Wide* p = new (std::nothrow) Wide[2]; escape(p); delete[] p; }, 1, 1},
#if defined(__cpp_sized_deallocation)  // clang 14 declares the sized forms only with -fsized-deallocation
    {"operator_new_sized_delete",
     [] {
       void* p = ::operator new(48);
       escape(p);
       ::operator delete(p, 48);
     },
     1, 1},
    {"operator_new_array_sized_delete",
     [] {
       void* p = ::operator new[](48);
       escape(p);
       ::operator delete[](p, 48);
     },
     1, 1},
    {"operator_new_aligned_sized_delete",
     [] {
       void* p = ::operator new(128, std::align_val_t{64});
       escape(p);
       ::operator delete(p, 128, std::align_val_t{64});
     },
     1, 1},
    {"operator_new_array_aligned_sized_delete",
     [] {
       void* p = ::operator new[](128, std::align_val_t{64});
       escape(p);
       ::operator delete[](p, 128, std::align_val_t{64});
     },
     1, 1},
#endif
    {"operator_new_nothrow_delete",
     [] {
       void* p = ::operator new(24, std::nothrow);
       escape(p);
       ::operator delete(p, std::nothrow);
     },
     1, 1},
    {"operator_new_aligned_nothrow_delete",
     [] {
       void* p = ::operator new(24, std::align_val_t{32}, std::nothrow);
       escape(p);
       ::operator delete(p, std::align_val_t{32}, std::nothrow);
     },
     1, 1},
    {"operator_new_array_nothrow_delete",
     [] {
       void* p = ::operator new[](24, std::nothrow);
       escape(p);
       ::operator delete[](p, std::nothrow);
     },
     1, 1},
    {"operator_new_array_aligned_nothrow_delete",
     [] {
       void* p = ::operator new[](24, std::align_val_t{32}, std::nothrow);
       escape(p);
       ::operator delete[](p, std::align_val_t{32}, std::nothrow);
     },
     1, 1},
    {"malloc", [] { void* p = g_malloc(40); escape(p); g_free(p); }, 1, 1},
    {"calloc", [] { void* p = g_calloc(10, 8); escape(p); g_free(p); }, 1, 1},
    // realloc from null allocates; growing to a page moves the block: allocate + free.
    {"realloc",
     [] {
       void* p = g_realloc(nullptr, 16);
       escape(p);
       p = g_realloc(p, 1 << 16);
       escape(p);
       g_free(p);
     },
     2, 2},
    {"posix_memalign",
     [] {
       void* p = nullptr;
       if (g_posix_memalign(&p, 64, 100) != 0) std::abort();
       escape(p);
       g_free(p);
     },
     1, 1},
    {"aligned_alloc", [] { void* p = g_aligned_alloc(64, 128); escape(p); g_free(p); }, 1, 1},
    {"memalign", [] { void* p = g_memalign(32, 96); escape(p); g_free(p); }, 1, 1},
    {"valloc", [] { void* p = g_valloc(64); escape(p); g_free(p); }, 1, 1},
    // libc allocating on its own behalf goes through the same (interposed) malloc.
    {"strdup_inside_libc", [] { char* p = g_strdup("allocation-free, except for this"); escape(p); g_free(p); }, 1, 1},
    {"vector_push_back",
     [] {
       std::vector<double> v;
       v.push_back(1.0);
       escape(v.data());
     },
     1, 1},
    {"string_longer_than_sso",
     [] {
       std::string s(100, 'x');  // libstdc++ keeps 15 chars inline
       escape(s.data());
     },
     1, 1},
};

// Names the case in test output, instead of gtest's byte dump of the struct.
void PrintTo(const EntryPointCase& c, std::ostream* os) { *os << c.name; }

class EntryPointTest : public ::testing::TestWithParam<EntryPointCase> {};

TEST_P(EntryPointTest, CountsEveryAllocationAndDeallocationExactlyOnce) {
  const EntryPointCase& c = GetParam();
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    c.allocate_and_free();
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  EXPECT_EQ(allocations, c.allocations) << c.name << " with the " << to_string(counter_backend());
  EXPECT_EQ(deallocations, c.deallocations) << c.name << " with the " << to_string(counter_backend());
}

INSTANTIATE_TEST_SUITE_P(AllocationCounter, EntryPointTest, ::testing::ValuesIn(kEntryPoints),
                         // the parameter is not `info`: the macro has one of that name, and -Wshadow
                         [](const ::testing::TestParamInfo<EntryPointCase>& c) { return std::string(c.param.name); });

TEST(AllocationCounterTest, BackendMatchesTheBuild) {
  EXPECT_EQ(counter_backend(), kExpectedBackend) << to_string(counter_backend());
}

TEST(AllocationCounterTest, CountsRequestedBytes) {
  CountingScope scope;
  void* p = g_malloc(1000);
  escape(p);
  g_free(p);
  EXPECT_EQ(scope.bytes_requested(), 1000u);
}

TEST(AllocationCounterTest, IgnoresAllocationsWhileNoScopeIsArmed) {
  const AllocationCounts before = counted_totals();
  void* p = g_malloc(64);
  escape(p);
  g_free(p);
  int* q = new int(1);
  escape(q);
  delete q;
  const AllocationCounts after = counted_totals();
  EXPECT_EQ(after.allocations, before.allocations);
  EXPECT_EQ(after.deallocations, before.deallocations);
  EXPECT_EQ(after.bytes_requested, before.bytes_requested);
}

TEST(AllocationCounterTest, NestedScopesEachSeeTheirOwnWindow) {
  CountingScope outer;
  void* a = g_malloc(8);
  escape(a);
  {
    CountingScope inner;
    void* b = g_malloc(8);
    escape(b);
    g_free(b);
    EXPECT_EQ(inner.allocations(), 1u);
    EXPECT_EQ(inner.deallocations(), 1u);
  }
  g_free(a);  // the outer scope is still armed after the inner one closed
  EXPECT_EQ(outer.allocations(), 2u);
  EXPECT_EQ(outer.deallocations(), 2u);
}

// Counting is process-wide and the counters are atomic: two threads allocating at once
// while a scope is open lose no event.
TEST(AllocationCounterTest, CountsOtherThreadsWithoutLosingEvents) {
  constexpr int kPerThread = 5000;
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::atomic<int> done{0};
  std::atomic<bool> leave{false};
  auto work = [&] {
    ready.fetch_add(1);
    while (!go.load()) std::this_thread::yield();
    for (int i = 0; i < kPerThread; ++i) {
      void* p = g_malloc(16);
      escape(p);
      g_free(p);
    }
    done.fetch_add(1);
    // Thread exit frees glibc's per-thread cache: only once the scope has closed.
    while (!leave.load()) std::this_thread::yield();
  };
  // Started, and running, before the scope opens: creating a thread allocates, and so does
  // its start-up on the new thread (ASan's thread registration reads its attributes).
  std::thread first(work);
  std::thread second(work);
  while (ready.load() < 2) std::this_thread::yield();
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    go.store(true);
    while (done.load() < 2) std::this_thread::yield();
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  leave.store(true);
  first.join();
  second.join();
  EXPECT_EQ(allocations, 2u * kPerThread);
  EXPECT_EQ(deallocations, 2u * kPerThread);
}

TEST(AllocationCounterDeathTest, AbortOnCountedAllocationStopsAtTheAllocation) {
  EXPECT_EXIT(
      {
        set_abort_on_counted_allocation(true);
        CountingScope scope;
        escape(g_malloc(8));
      },
      ::testing::KilledBySignal(SIGABRT), "");
}

}  // namespace
}  // namespace concerto::test
