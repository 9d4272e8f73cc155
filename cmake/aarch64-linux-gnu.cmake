# Cross toolchain for an aarch64 embedded-Linux board: Debian's g++-aarch64-linux-gnu (its
# glibc and libstdc++ under /usr/aarch64-linux-gnu). Binaries run on the host under
# qemu-aarch64 (qemu-user-static), which CMAKE_CROSSCOMPILING_EMULATOR names for CTest.
#   cmake -S tests/firmware/aarch64 -B build/firmware-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
find_program(CONCERTO_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(CONCERTO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${CONCERTO_QEMU_AARCH64} -L /usr/aarch64-linux-gnu)
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
