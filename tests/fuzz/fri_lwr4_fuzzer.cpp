// libFuzzer target for the FRI 1.0 (LWR4) decoders: any input under ASan+UBSan; what
// decodes re-encodes to the same bytes (the fill after the KRL booleans excepted: the
// encoder writes it as zero).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fri/lwr4_codec.hpp"

namespace {

using namespace concerto::fri::lwr4;

bool same_except_fill(const std::uint8_t* a, const std::uint8_t* b, std::size_t size) {
  constexpr std::size_t kFill = 138;  // u16 after the KRL booleans
  return std::memcmp(a, b, kFill) == 0 && std::memcmp(a + kFill + 2, b + kFill + 2, size - kFill - 2) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Measurement m;
  static std::array<std::uint8_t, kMeasurementSize> measurement_bytes;
  if (decode_measurement(data, size, m) == CodecStatus::kOk) {
    if (encode_measurement(m, measurement_bytes.data(), measurement_bytes.size()) != CodecStatus::kOk) __builtin_trap();
    if (!same_except_fill(data, measurement_bytes.data(), kMeasurementSize)) __builtin_trap();
  }
  static Command c;
  static std::array<std::uint8_t, kCommandSize> command_bytes;
  if (decode_command(data, size, c) == CodecStatus::kOk) {
    if (encode_command(c, command_bytes.data(), command_bytes.size()) != CodecStatus::kOk) __builtin_trap();
    if (!same_except_fill(data, command_bytes.data(), kCommandSize)) __builtin_trap();
  }
  return 0;
}
