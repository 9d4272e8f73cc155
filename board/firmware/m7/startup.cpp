// Start-up of the Cortex-M7 firmware: the vector table, the reset handler (FPU on, .data
// copied from flash, .bss zeroed, static constructors, main) and the fault handlers.
#include <cstdint>
#include <cstdlib>

#include "m7/semihosting.hpp"

extern "C" {
extern std::uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[], __preinit_array_end[], __init_array_start[], __init_array_end[];
int concerto_firmware_main();  // firmware_main.cpp (C++ may not call main)
[[noreturn]] void Reset_Handler();
void SysTick_Handler();
}

namespace {

// System control space registers (ARMv7-M ARM, B3.2).
volatile std::uint32_t& reg(std::uintptr_t address) noexcept { return *reinterpret_cast<volatile std::uint32_t*>(address); }
constexpr std::uintptr_t kCpacr = 0xE000ED88;  // coprocessor access control: CP10, CP11 = the FPU
constexpr std::uintptr_t kCfsr = 0xE000ED28;   // configurable fault status
constexpr std::uintptr_t kHfsr = 0xE000ED2C;   // hard fault status

[[noreturn]] void fault(const char* what) noexcept {
  concerto::firmware::semihosting_write0(what);
  concerto::firmware::semihosting_write_hex("CFSR ", reg(kCfsr));
  concerto::firmware::semihosting_write_hex("HFSR ", reg(kHfsr));
  concerto::firmware::semihosting_exit(3);
}

void hard_fault_handler() noexcept { fault("firmware: hard fault\n"); }
void mem_manage_handler() noexcept { fault("firmware: memory management fault\n"); }
void bus_fault_handler() noexcept { fault("firmware: bus fault\n"); }
void usage_fault_handler() noexcept { fault("firmware: usage fault\n"); }
void unexpected_handler() noexcept { fault("firmware: unexpected exception\n"); }

using Handler = void (*)();

}  // namespace

// The vector table the core reads at reset (VTOR = the start of flash): the initial main
// stack pointer, then the system exceptions. No peripheral interrupt is used.
extern "C" __attribute__((section(".isr_vector"), used)) const Handler concerto_vector_table[16] = {
    reinterpret_cast<Handler>(&__stack_top),
    Reset_Handler,
    unexpected_handler,  // NMI
    hard_fault_handler,
    mem_manage_handler,
    bus_fault_handler,
    usage_fault_handler,
    nullptr, nullptr, nullptr, nullptr,  // reserved
    unexpected_handler,  // SVCall
    unexpected_handler,  // debug monitor
    nullptr,             // reserved
    unexpected_handler,  // PendSV
    SysTick_Handler,
};

extern "C" [[noreturn]] void Reset_Handler() {
  // The FPU first: the compiler may use FP registers anywhere after this (hard-float ABI).
  reg(kCpacr) = reg(kCpacr) | (0xFu << 20);  // CP10 and CP11 full access
  asm volatile("dsb\n\tisb" ::: "memory");
  for (std::uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  // Static constructors (.init_array; newlib's __libc_init_array would also call _init of
  // the crti start file, which this image does not link).
  for (InitFunction* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  std::exit(concerto_firmware_main());
}
