# Cross toolchain for the bare-metal Cortex-M7 firmware (board/firmware): Debian's
# gcc-arm-none-eabi with libstdc++-arm-none-eabi-newlib, an STM32H743-class core with the
# double-precision FPU (fpv5-d16), hard-float ABI, no exceptions and no RTTI.
#   cmake -S board/firmware -B build/firmware-m7 -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
# No hosted executable can be linked without a linker script: try-compile a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(concerto_m7_arch "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
set(CMAKE_C_FLAGS_INIT "${concerto_m7_arch} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${concerto_m7_arch} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${concerto_m7_arch}")
# newlib-nano; the startup code is the project's own (board/firmware/m7/startup.cpp).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${concerto_m7_arch} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Headers and libraries of the target only; programs (cmake, python) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
