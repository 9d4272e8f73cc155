// Semihosting calls (ARM "Semihosting for AArch32 and AArch64", v2: BKPT 0xAB on M-profile
// with the operation in r0 and its argument in r1) and newlib's system-call stubs on them:
// stdout and stderr go to the host's console; exit() ends QEMU with the exit code; the
// heap is the linker script's fixed .heap section. Outside the cycle only (a BKPT stops the
// core until the host has served it).
#include "m7/semihosting.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <sys/stat.h>
#include <sys/time.h>

namespace concerto::firmware {
namespace {

constexpr std::uint32_t kSysOpen = 0x01;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysWrite = 0x05;
constexpr std::uint32_t kSysExitExtended = 0x20;  // takes an exit code on AArch32 (v2)
constexpr std::uint32_t kStoppedApplicationExit = 0x20026;

std::uint32_t call(std::uint32_t operation, const void* argument) noexcept {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

// The host's console as a semihosting handle: opened as the special file ":tt" in mode
// "w" (4) at the first write; the host need not pre-open the C streams' handles.
std::uint32_t console_handle() noexcept {
  static std::uint32_t handle = 0xFFFFFFFFu;
  if (handle == 0xFFFFFFFFu) {
    static const char kConsole[] = ":tt";
    const std::uint32_t block[3] = {reinterpret_cast<std::uint32_t>(kConsole), 4u, sizeof(kConsole) - 1u};
    handle = call(kSysOpen, block);
  }
  return handle;
}

}  // namespace

void semihosting_write0(const char* text) noexcept { call(kSysWrite0, text); }

void semihosting_write_hex(const char* label, std::uint32_t value) noexcept {
  char line[32];
  std::size_t n = 0;
  while (label[n] != '\0' && n < 16) {
    line[n] = label[n];
    ++n;
  }
  line[n++] = '0';
  line[n++] = 'x';
  for (int shift = 28; shift >= 0; shift -= 4) line[n++] = "0123456789abcdef"[(value >> shift) & 0xFu];
  line[n++] = '\n';
  line[n] = '\0';
  semihosting_write0(line);
}

void semihosting_exit(int code) noexcept {
  const std::uint32_t block[2] = {kStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  call(kSysExitExtended, block);
  for (;;) asm volatile("bkpt 0");  // no host: stop here
}

}  // namespace concerto::firmware

// newlib's system calls (libc_nano calls these by name).
extern "C" {
extern char __heap_start, __heap_end;

int _write(int file, const char* data, int length) {
  if (file != 1 && file != 2) {
    errno = EBADF;
    return -1;
  }
  // SYS_WRITE to the console; it returns the number of bytes NOT written.
  const std::uint32_t block[3] = {concerto::firmware::console_handle(), reinterpret_cast<std::uint32_t>(data),
                                  static_cast<std::uint32_t>(length)};
  const std::uint32_t left = concerto::firmware::call(concerto::firmware::kSysWrite, block);
  return length - static_cast<int>(left);
}
int _read(int, char*, int) { return 0; }
int _close(int) { return -1; }
int _lseek(int, int, int) { return 0; }
int _isatty(int file) { return file <= 2 ? 1 : 0; }
int _fstat(int, struct stat* st) {
  st->st_mode = S_IFCHR;  // a character device: newlib line-buffers it
  return 0;
}
int _getpid() { return 1; }
int _kill(int, int) {
  errno = EINVAL;
  return -1;
}
void* _sbrk(std::ptrdiff_t increment) {
  static char* brk = &__heap_start;
  if (increment > &__heap_end - brk) {
    errno = ENOMEM;
    return reinterpret_cast<void*>(-1);
  }
  char* previous = brk;
  brk += increment;
  return previous;
}
[[noreturn]] void _exit(int code) { concerto::firmware::semihosting_exit(code); }
}
