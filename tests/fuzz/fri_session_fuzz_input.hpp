// The input format of fri_iiwa_session_fuzzer, shared with the seed generator: a run of
// records, each one monitoring datagram and the controller's command for its reply.
//   record := u16 little-endian datagram length | u8 command | u8 value | datagram bytes
// command bits 0-1: CommandMode (kNone, kPosition, kVelocity, kTorque); bit 6: an infinity
// in joint 3, bit 7: a NaN in joint 5. value: the command's offset from the last position
// sent, (value - 128) * 1 mrad * (joint + 1), and its torque, (value - 128) Nm.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace concerto::fuzz {

inline constexpr std::size_t kSessionRecordHeader = 4;  // bytes before the datagram

inline void append_session_record(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& datagram,
                                   std::uint8_t command, std::uint8_t value) {
  out.push_back(static_cast<std::uint8_t>(datagram.size() & 0xFFu));
  out.push_back(static_cast<std::uint8_t>(datagram.size() >> 8));
  out.push_back(command);
  out.push_back(value);
  out.insert(out.end(), datagram.begin(), datagram.end());
}

}  // namespace concerto::fuzz
