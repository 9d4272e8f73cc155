// Lock-free hand-off of a parameter set from one non-real-time writer to the control cycle:
// the cycle takes the latest complete set published since it last looked, never waits,
// never sees a half-written one.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace concerto {

// Triple buffer: the writer fills its back buffer and swaps it with the middle one (marked
// fresh); the reader, seeing fresh, swaps the middle one with its front buffer. Each side
// owns one buffer at any time, the middle one is exchanged by one atomic operation, so
// both sides are wait-free. T is trivially copyable (copied by the writer, read in place).
// One writer thread and one reader thread.
template <class T>
class ParameterHandoff {
  static_assert(std::is_trivially_copyable_v<T>, "concerto: a handed-off parameter set is trivially copyable");
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free, "concerto: the hand-off needs a lock-free byte");

 public:
  explicit ParameterHandoff(const T& initial = T{}) noexcept { buffers_.fill(initial); }

  // Writer side (not the cycle).
  void publish(const T& value) noexcept {
    buffers_[back_] = value;
    const std::uint8_t previous = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  // Reader side (the cycle): true and `current()` updated when a set was published
  // since the last call.
  [[nodiscard]] bool take() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    return true;
  }
  [[nodiscard]] const T& current() const noexcept { return buffers_[front_]; }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;

  std::array<T, 3> buffers_{};
  std::uint8_t front_ = 0;              // the reader's
  std::uint8_t back_ = 1;               // the writer's
  std::atomic<std::uint8_t> middle_{2};  // exchanged, with the fresh bit
};

}  // namespace concerto
