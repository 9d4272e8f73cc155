// Bus time of CAN frames (classic, 11-bit identifiers) for the configuration's bus-load
// check: how many bits one cycle's frames occupy, nominally and with worst-case stuffing.
#pragma once

#include <cstdint>

namespace concerto::socketcan {

// A standard data frame with n data bytes: SOF 1, identifier 11, RTR 1, IDE 1, r0 1, DLC 4,
// data 8n, CRC 15, CRC delimiter 1, ACK 2, EOF 7, intermission 3 = 47 + 8n bits.
[[nodiscard]] constexpr unsigned frame_bits_nominal(unsigned data_bytes) noexcept { return 47u + 8u * data_bytes; }
// Worst case: the 34 + 8n bits from SOF through the CRC are stuffed, at most one stuff bit
// per 4 after the first: 8 bytes -> 135 bits, SYNC (0 bytes) -> 55 (CANOPEN.md).
[[nodiscard]] constexpr unsigned frame_bits_worst(unsigned data_bytes) noexcept {
  return frame_bits_nominal(data_bytes) + (34u + 8u * data_bytes - 1u) / 4u;
}

static_assert(frame_bits_nominal(8) == 111 && frame_bits_worst(8) == 135);
static_assert(frame_bits_nominal(0) == 47 && frame_bits_worst(0) == 55);

struct BusLoad {
  double nominal_bits = 0;  // per cycle; heartbeats counted at their average rate
  double worst_bits = 0;
  double worst_us = 0;      // worst_bits at the bit rate, microseconds
  double cycle_us = 0;
  double load = 0;          // worst_us / cycle_us
};

}  // namespace concerto::socketcan
