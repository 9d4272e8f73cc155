// Counts heap allocations in a test binary so a test can assert that a real-time path never
// touches the heap: link the concerto_allocation_counter object library, then open a CountingScope.
#pragma once

#include <cstddef>
#include <cstdint>

namespace concerto::test {

// How the counter sees allocations. Without a sanitizer the binary replaces every global
// entry point (all operator new / delete forms, malloc, calloc, realloc, reallocarray,
// free, posix_memalign, aligned_alloc, memalign, valloc, pvalloc) and forwards to glibc's
// allocator. AddressSanitizer and ThreadSanitizer interpose those same symbols (TSan's
// runtime even defines every operator new and delete, so the replacements would not
// link), and a second replacement would clash with them or blind them; there the counter
// registers the sanitizer's own allocation hooks instead:
//   - kSanitizerHooks (ASan): the hooks fire for every allocation the program makes
//     through any of these entry points;
//   - kThreadSanitizerHooks (TSan): the hooks fire for operator new and delete in every
//     form, malloc, calloc, realloc and free (so also for libc's own allocations), but
//     TSan's posix_memalign, aligned_alloc, memalign, valloc and pvalloc skip them; those
//     five are replaced by counting versions that forward to TSan's implementation.
// So the same tests, positive controls included, run and count exactly under all three.
enum class CounterBackend : std::uint8_t { kReplacedEntryPoints, kSanitizerHooks, kThreadSanitizerHooks };

[[nodiscard]] CounterBackend counter_backend() noexcept;
[[nodiscard]] const char* to_string(CounterBackend backend) noexcept;

// Heap events counted while at least one CountingScope was armed, on any thread, since
// the process started. Allocation attempts count (also one that fails), realloc counts as
// one allocation plus, for a non-null pointer, one deallocation; free(nullptr) and
// delete of nullptr do not count.
struct AllocationCounts {
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  std::uint64_t bytes_requested = 0;
};
[[nodiscard]] AllocationCounts counted_totals() noexcept;

// Debugging aid: while set, a counted allocation aborts the process at once, so a
// debugger or core dump shows the call path that allocated (also set by the environment
// variable CONCERTO_ALLOCATION_ABORT=1 at start-up).
void set_abort_on_counted_allocation(bool abort_on_allocation) noexcept;

// Arms counting for its lifetime and reports what happened since it was opened. Scopes
// nest (an outer scope sees the inner one's events) and count process-wide: another
// thread's allocation while a scope is open counts too, which is what a test of a cycle
// running on its own thread needs. Cheap enough to open around a single call.
class CountingScope {
 public:
  CountingScope() noexcept;
  ~CountingScope();
  CountingScope(const CountingScope&) = delete;
  CountingScope& operator=(const CountingScope&) = delete;

  [[nodiscard]] std::uint64_t allocations() const noexcept;
  [[nodiscard]] std::uint64_t deallocations() const noexcept;
  [[nodiscard]] std::uint64_t bytes_requested() const noexcept;

 private:
  AllocationCounts start_;
};

// Hides a pointer from the optimizer, so an allocation whose result is otherwise unused
// (a new/delete pair the compiler may elide) really happens.
inline void escape(const void* p) noexcept { asm volatile("" : : "g"(p) : "memory"); }

}  // namespace concerto::test
