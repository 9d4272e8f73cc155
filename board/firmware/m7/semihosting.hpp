// ARM semihosting (the debugger's or QEMU's -semihosting console and exit) for the Cortex-M7
// firmware: the calls newlib's system-call stubs are built on (semihosting.cpp).
#pragma once

#include <cstdint>

namespace concerto::firmware {

void semihosting_write0(const char* text) noexcept;  // a NUL-terminated string to the console
void semihosting_write_hex(const char* label, std::uint32_t value) noexcept;  // "label 0x........\n"
[[noreturn]] void semihosting_exit(int code) noexcept;  // ends the session with the exit code

}  // namespace concerto::firmware
