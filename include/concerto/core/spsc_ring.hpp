// A lock-free single-producer single-consumer ring of fixed capacity: how trace records
// leave the control cycle (the cycle pushes, a non-real-time thread pops and writes files).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <type_traits>

namespace concerto {

// One producer thread calls push(), one consumer thread calls pop(); both are wait-free,
// never allocate and never block. A push into a full ring drops the record and counts it
// (the cycle never waits for the logger). kCapacity is a power of two; the ring holds up to
// kCapacity records. Indices are std::size_t, lock-free on every target (a 64-bit atomic is
// not on a Cortex-M7), and wrap around modulo 2^N: head - tail stays exact since the ring
// never holds more than kCapacity < 2^(N-1).
// Memory order: the producer publishes a record with a release store of its head, which
// the consumer reads with acquire before reading the record; the consumer frees a slot
// with a release store of its tail, which the producer reads with acquire before reusing it.
template <class T, std::size_t kCapacity>
class SpscRing {
  static_assert(kCapacity >= 2 && (kCapacity & (kCapacity - 1)) == 0, "concerto: a ring's capacity is a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "concerto: ring records are trivially copyable");
  static_assert(std::atomic<std::size_t>::is_always_lock_free, "concerto: the ring's indices must be lock-free");

 public:
  // Producer side. False (and the record counted as dropped) when the ring is full.
  [[nodiscard]] bool push(const T& record) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == kCapacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (kCapacity - 1)] = record;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. False when the ring is empty.
  [[nodiscard]] bool pop(T& record) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    record = slots_[tail & (kCapacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Records pushed into a full ring since construction (either thread may read it).
  [[nodiscard]] std::size_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  // Records waiting, as seen now (exact only from a thread that is not pushing or popping).
  [[nodiscard]] std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  static constexpr std::size_t capacity() noexcept { return kCapacity; }

 private:
  // Head and tail on their own cache lines: the two threads write one each.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::size_t> dropped_{0};
  std::array<T, kCapacity> slots_{};
};

}  // namespace concerto
