// The global allocation entry points of a test binary, replaced by counting versions that
// forward to glibc's allocator (or, under AddressSanitizer and ThreadSanitizer, the
// sanitizer's allocation hooks).
#include "support/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#include <malloc.h>  // memalign, pvalloc: their declarations, so the definitions below must match

#if defined(__SANITIZE_ADDRESS__)  // g++
#define CONCERTO_COUNTER_UNDER_ASAN 1
#elif defined(__SANITIZE_THREAD__)
#define CONCERTO_COUNTER_UNDER_TSAN 1
#elif defined(__has_feature)  // clang++
#if __has_feature(address_sanitizer)
#define CONCERTO_COUNTER_UNDER_ASAN 1
#elif __has_feature(thread_sanitizer)
#define CONCERTO_COUNTER_UNDER_TSAN 1
#endif
#endif
#ifndef CONCERTO_COUNTER_UNDER_ASAN
#define CONCERTO_COUNTER_UNDER_ASAN 0
#endif
#ifndef CONCERTO_COUNTER_UNDER_TSAN
#define CONCERTO_COUNTER_UNDER_TSAN 0
#endif

namespace concerto::test {
namespace {

// constinit: these are read by the first malloc of the process, before any dynamic
// initializer has run, so they must be initialized at compile time.
constinit std::atomic<int> g_armed{0};
constinit std::atomic<std::uint64_t> g_allocations{0};
constinit std::atomic<std::uint64_t> g_deallocations{0};
constinit std::atomic<std::uint64_t> g_bytes{0};
constinit std::atomic<bool> g_abort_on_allocation{false};

// Relaxed is enough: each counter is only ever incremented, and a test reads it either on
// the thread that allocated or after joining the threads it started (which orders them).
void note_allocation(std::size_t size) noexcept {
  if (g_armed.load(std::memory_order_relaxed) == 0) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(size, std::memory_order_relaxed);
  if (g_abort_on_allocation.load(std::memory_order_relaxed)) std::abort();
}
void note_deallocation(const volatile void* p) noexcept {
  if (p == nullptr || g_armed.load(std::memory_order_relaxed) == 0) return;
  g_deallocations.fetch_add(1, std::memory_order_relaxed);
}

// Reads CONCERTO_ALLOCATION_ABORT once at start-up; getenv does not allocate.
[[maybe_unused]] const bool g_abort_from_environment = [] {
  const char* v = std::getenv("CONCERTO_ALLOCATION_ABORT");
  const bool on = v != nullptr && v[0] == '1';
  if (on) g_abort_on_allocation.store(true);
  return on;
}();

}  // namespace

AllocationCounts counted_totals() noexcept {
  return {g_allocations.load(std::memory_order_relaxed), g_deallocations.load(std::memory_order_relaxed),
          g_bytes.load(std::memory_order_relaxed)};
}

void set_abort_on_counted_allocation(bool abort_on_allocation) noexcept {
  g_abort_on_allocation.store(abort_on_allocation);
}

CountingScope::CountingScope() noexcept : start_(counted_totals()) { g_armed.fetch_add(1); }
CountingScope::~CountingScope() { g_armed.fetch_sub(1); }

std::uint64_t CountingScope::allocations() const noexcept { return counted_totals().allocations - start_.allocations; }
std::uint64_t CountingScope::deallocations() const noexcept {
  return counted_totals().deallocations - start_.deallocations;
}
std::uint64_t CountingScope::bytes_requested() const noexcept {
  return counted_totals().bytes_requested - start_.bytes_requested;
}

const char* to_string(CounterBackend backend) noexcept {
  switch (backend) {
    case CounterBackend::kReplacedEntryPoints: return "replaced operator new/delete and malloc family";
    case CounterBackend::kSanitizerHooks: return "AddressSanitizer allocation hooks";
    case CounterBackend::kThreadSanitizerHooks:
      return "ThreadSanitizer allocation hooks, its aligned allocators counted on the way in";
  }
  return "unknown";
}

}  // namespace concerto::test

#if CONCERTO_COUNTER_UNDER_ASAN || CONCERTO_COUNTER_UNDER_TSAN

// Under ASan and TSan the entry points stay the sanitizer's (replacing them would take the
// program's heap away from it, or clash with its definitions: TSan's runtime defines every
// operator new and delete), and its allocator calls these hooks for the allocations and
// deallocations it serves: under ASan every one, malloc family and operator new alike;
// under TSan all but the aligned C allocators' (see below).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                          void (*free_hook)(const volatile void*));

namespace concerto::test {
namespace {
void sanitizer_malloc_hook(const volatile void*, std::size_t size) { note_allocation(size); }
void sanitizer_free_hook(const volatile void* p) { note_deallocation(p); }

// Installed by a static initializer: single-threaded, as the ASan interface asks, and
// before main, so before any scope can be armed. A runtime that refused the hooks would
// count nothing and every zero-allocation test would pass blind: stop the binary instead.
[[maybe_unused]] const bool g_hooks_installed = [] {
  if (__sanitizer_install_malloc_and_free_hooks(sanitizer_malloc_hook, sanitizer_free_hook) == 0) std::abort();
  return true;
}();
}  // namespace

CounterBackend counter_backend() noexcept {
  return CONCERTO_COUNTER_UNDER_TSAN ? CounterBackend::kThreadSanitizerHooks : CounterBackend::kSanitizerHooks;
}
}  // namespace concerto::test

#if CONCERTO_COUNTER_UNDER_TSAN

// clang 14's TSan calls the malloc hook from its malloc, calloc, realloc and operator new
// interceptors (and the free hook from free and operator delete), but not from those of
// posix_memalign, aligned_alloc, memalign, valloc and pvalloc. Its interceptors are weak
// aliases of __interceptor_<name>: these strong definitions count and forward to exactly
// that implementation, so the memory is still TSan's (tracked, and released by its free).
// A runtime without these symbols fails to link rather than count blind; one that called
// the hook itself would count twice, which the counter's exact-count test catches.
extern "C" {
int __interceptor_posix_memalign(void** out, std::size_t alignment, std::size_t size);
void* __interceptor_aligned_alloc(std::size_t alignment, std::size_t size);
void* __interceptor_memalign(std::size_t alignment, std::size_t size);
void* __interceptor_valloc(std::size_t size);
void* __interceptor_pvalloc(std::size_t size);

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  // POSIX: a power of two that is a multiple of sizeof(void*); nothing is allocated otherwise.
  if (alignment % sizeof(void*) == 0 && (alignment & (alignment - 1)) == 0 && alignment != 0) {
    concerto::test::note_allocation(size);
  }
  return __interceptor_posix_memalign(out, alignment, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  concerto::test::note_allocation(size);
  return __interceptor_aligned_alloc(alignment, size);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  concerto::test::note_allocation(size);
  return __interceptor_memalign(alignment, size);
}

void* valloc(std::size_t size) noexcept {
  concerto::test::note_allocation(size);
  return __interceptor_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  concerto::test::note_allocation(size);
  return __interceptor_pvalloc(size);
}

}  // extern "C"

#endif  // CONCERTO_COUNTER_UNDER_TSAN

#else  // neither ASan nor TSan: replace the entry points

// glibc's allocator under its exported internal names, so the replacements can forward to
// it without recursing into themselves.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
}

namespace concerto::test {

CounterBackend counter_backend() noexcept { return CounterBackend::kReplacedEntryPoints; }

namespace {

// The behaviour [new.delete.single] asks of the throwing forms: retry through the new
// handler, throw std::bad_alloc when there is none. Counted once per call, here.
void* new_or_throw(std::size_t size, std::size_t alignment) {
  note_allocation(size);
  if (size == 0) size = 1;  // a distinct non-null pointer even for zero bytes
  for (;;) {
    void* p = alignment == 0 ? __libc_malloc(size) : __libc_memalign(alignment, size);
    if (p != nullptr) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
void* new_or_null(std::size_t size, std::size_t alignment) noexcept {
  try {
    return new_or_throw(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void release(void* p) noexcept {
  note_deallocation(p);
  __libc_free(p);
}

}  // namespace
}  // namespace concerto::test

namespace ct = concerto::test;

// The eight replaceable allocation functions and twelve deallocation functions of
// [new.delete.single] and [new.delete.array]. Sized and aligned deletes all end in free:
// glibc's free takes any pointer its malloc or memalign returned.
void* operator new(std::size_t size) { return ct::new_or_throw(size, 0); }
void* operator new[](std::size_t size) { return ct::new_or_throw(size, 0); }
void* operator new(std::size_t size, std::align_val_t al) {
  return ct::new_or_throw(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al) {
  return ct::new_or_throw(size, static_cast<std::size_t>(al));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return ct::new_or_null(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return ct::new_or_null(size, 0); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return ct::new_or_null(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return ct::new_or_null(size, static_cast<std::size_t>(al));
}

void operator delete(void* p) noexcept { ct::release(p); }
void operator delete[](void* p) noexcept { ct::release(p); }
void operator delete(void* p, std::size_t) noexcept { ct::release(p); }
void operator delete[](void* p, std::size_t) noexcept { ct::release(p); }
void operator delete(void* p, std::align_val_t) noexcept { ct::release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { ct::release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { ct::release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { ct::release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { ct::release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { ct::release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { ct::release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { ct::release(p); }

// The C allocation functions glibc lets a program replace (its manual, "Replacing malloc",
// lists these as the set to provide together). glibc calls them through the PLT from inside
// libc as well (strdup, fopen, ...), so those allocations count too. noexcept matches
// glibc's __THROW on the declarations.
extern "C" {

void* malloc(std::size_t size) noexcept {
  ct::note_allocation(size);
  return __libc_malloc(size);
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  ct::note_allocation(count * size);  // a wrapped product only skews the byte tally; glibc rejects it
  return __libc_calloc(count, size);
}

void* realloc(void* p, std::size_t size) noexcept {
  if (p == nullptr || size != 0) ct::note_allocation(size);  // realloc(p, 0) only frees, in glibc
  ct::note_deallocation(p);
  return __libc_realloc(p, size);
}

// glibc's own reallocarray is not exported under an internal name; the overflow check is
// the whole difference from realloc.
void* reallocarray(void* p, std::size_t count, std::size_t size) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(p, bytes);
}

void free(void* p) noexcept {
  ct::note_deallocation(p);
  __libc_free(p);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  // POSIX: a power of two that is a multiple of sizeof(void*); nothing is allocated otherwise.
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0 || alignment == 0) return EINVAL;
  ct::note_allocation(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  ct::note_allocation(size);
  return __libc_memalign(alignment, size);  // glibc's aligned_alloc is this same function
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  ct::note_allocation(size);
  return __libc_memalign(alignment, size);
}

void* valloc(std::size_t size) noexcept {
  ct::note_allocation(size);
  return __libc_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  ct::note_allocation(size);
  return __libc_pvalloc(size);
}

}  // extern "C"

#endif  // CONCERTO_COUNTER_UNDER_ASAN || CONCERTO_COUNTER_UNDER_TSAN
