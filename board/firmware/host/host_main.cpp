// The firmware scenario on the host: the same application source as the Cortex-M7 image,
// its cycles run back to back (no clock: the scenario is stepped by cycle count), its
// printout the reference CI compares the image's with.
#include <cstdio>

#include "firmware/arm_application.hpp"

int main() {
  if (!concerto::board::firmware::configure_application()) {
    std::printf("configuration FAILED\n");
    return 2;
  }
  while (concerto_firmware_cycle()) {
  }
  return concerto::board::firmware::report_application() == 0 ? 0 : 1;
}
