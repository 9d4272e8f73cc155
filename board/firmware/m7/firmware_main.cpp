// The Cortex-M7 firmware's main (concerto_firmware_main, called by the reset handler):
// configures the arm application, runs its cycles from the SysTick interrupt (the periodic
// hook, 1 kHz) until the scenario is over, then reports the commands, the stack's
// high-water mark (stack painting) and the FPU over semihosting.
#include <cstdint>
#include <cstdio>
#include <sys/time.h>

#include "firmware/arm_application.hpp"

#ifndef CONCERTO_CORE_CLOCK_HZ
#define CONCERTO_CORE_CLOCK_HZ 25000000u  // QEMU's mps2-an500 (the FPGA's 25 MHz); 480 MHz on an STM32H743
#endif

extern "C" {
extern std::uint32_t __stack_bottom, __stack_top;
void SysTick_Handler();
}

namespace {

volatile std::uint32_t& reg(std::uintptr_t address) noexcept { return *reinterpret_cast<volatile std::uint32_t*>(address); }
constexpr std::uintptr_t kSystCsr = 0xE000E010;  // SysTick control and status
constexpr std::uintptr_t kSystRvr = 0xE000E014;  // reload value
constexpr std::uintptr_t kSystCvr = 0xE000E018;  // current value
constexpr std::uintptr_t kMvfr0 = 0xE000EF40;    // media and FP feature register 0
constexpr std::uint32_t kPaint = 0xC0DEFACEu;

volatile bool scenario_over = false;
volatile std::uint32_t ticks = 0;

// Fills the stack below the caller's frame (less a guard for this function's own) with
// the pattern; returns the stack pointer the interrupt will start from.
__attribute__((noinline)) std::uintptr_t paint_stack() noexcept {
  std::uintptr_t sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  const std::uintptr_t end = (sp - 64) & ~std::uintptr_t{7};
  for (auto* p = &__stack_bottom; reinterpret_cast<std::uintptr_t>(p) < end; ++p) *p = kPaint;
  return sp;
}
// The lowest stack address written since the paint (the stack grows down).
std::uintptr_t deepest_stack_use() noexcept {
  const auto* p = &__stack_bottom;
  while (p < &__stack_top && *p == kPaint) ++p;
  return reinterpret_cast<std::uintptr_t>(p);
}

}  // namespace

// The periodic hook: one control cycle per tick. A cycle that runs longer than the period
// only delays the next tick (the pending bit holds one), so the scenario's commands depend
// on the cycle count alone.
extern "C" void SysTick_Handler() {
  ticks = ticks + 1;
  if (scenario_over) return;
  if (!concerto_firmware_cycle()) scenario_over = true;
}

// The wall clock newlib's gettimeofday (and std::chrono's clocks through it) reads: the
// SysTick ticks (ms) and the counter within the tick. Only the cycle report's timing
// reads it; the commands never depend on it.
extern "C" int _gettimeofday(struct timeval* tv, void*) {
  if (tv == nullptr) return 0;
  std::uint32_t t0, count;
  do {
    t0 = ticks;
    count = reg(kSystCvr);
  } while (t0 != ticks);
  const std::uint32_t reload = reg(kSystRvr) + 1;
  const std::uint64_t us = std::uint64_t{t0} * 1000u + std::uint64_t{reload - count} * 1000u / reload;
  tv->tv_sec = static_cast<long>(us / 1000000u);
  tv->tv_usec = static_cast<long>(us % 1000000u);
  return 0;
}

extern "C" int concerto_firmware_main() {
  const std::uint32_t mvfr0 = reg(kMvfr0);
  // MVFR0[11:8]: double-precision support (2 = v3+ with VSQRT/VDIV in double).
  std::printf("fpu mvfr0 0x%08lx double precision %s\n", static_cast<unsigned long>(mvfr0),
              ((mvfr0 >> 8) & 0xFu) == 2u ? "yes" : "NO");
  if (!concerto::board::firmware::configure_application()) {
    std::printf("configuration FAILED\n");
    return 2;
  }
  const std::uintptr_t sp_at_paint = paint_stack();
  reg(kSystRvr) = CONCERTO_CORE_CLOCK_HZ / 1000u - 1u;  // 1 ms
  reg(kSystCvr) = 0;
  reg(kSystCsr) = 0x7;  // processor clock, interrupt, enabled
  while (!scenario_over) asm volatile("wfi");
  reg(kSystCsr) = 0;
  const std::uintptr_t deepest = deepest_stack_use();
  const int failures = concerto::board::firmware::report_application();
  // The cycle's stack: from main's stack pointer while it waits (where the exception frame
  // is pushed) to the deepest word the cycles wrote.
  std::printf("stack_painted_cycle_bytes %lu\n", static_cast<unsigned long>(sp_at_paint - deepest));
  std::printf("stack_reserved_bytes %lu\n",
              static_cast<unsigned long>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                         reinterpret_cast<std::uintptr_t>(&__stack_bottom)));
  std::printf("ticks %lu\n", static_cast<unsigned long>(ticks));
  return failures == 0 ? 0 : 1;
}
