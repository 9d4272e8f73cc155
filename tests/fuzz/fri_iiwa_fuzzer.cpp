// libFuzzer target for the Sunrise FRI (iiwa) decoders: any input is decoded as a
// monitoring and as a command message under ASan+UBSan; what decodes must re-encode, and
// its encoding must decode and encode again to the same bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fri/iiwa_codec.hpp"

namespace {

template <typename Message, typename Decode, typename Encode>
void check_round_trip(const std::uint8_t* data, std::size_t size, Decode decode, Encode encode) {
  static Message first;  // static: the messages are large, the fuzzer's stack is not
  static Message second;
  if (decode(data, size, first) != concerto::fri::DecodeStatus::kOk) return;
  static std::array<std::uint8_t, concerto::fri::kMaxDatagramSize> a;
  static std::array<std::uint8_t, concerto::fri::kMaxDatagramSize> b;
  const concerto::fri::EncodeResult ra = encode(first, a.data(), a.size());
  // Unpacked output can outgrow a packed input past the datagram limit: that is refused.
  if (ra.status == concerto::fri::EncodeStatus::kOversized) return;
  if (!ra.ok()) __builtin_trap();
  if (decode(a.data(), ra.size, second) != concerto::fri::DecodeStatus::kOk) __builtin_trap();
  const concerto::fri::EncodeResult rb = encode(second, b.data(), b.size());
  if (!rb.ok() || rb.size != ra.size || std::memcmp(a.data(), b.data(), ra.size) != 0) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_round_trip<concerto::fri::MonitoringMessage>(data, size, concerto::fri::decode_monitoring,
                                                     concerto::fri::encode_monitoring);
  check_round_trip<concerto::fri::CommandMessage>(data, size, concerto::fri::decode_command,
                                                  concerto::fri::encode_command);
  return 0;
}
