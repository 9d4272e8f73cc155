// Why a sample from a port (joint state, wrench) may not be used by the controller:
// the one status every port datum is checked against before it can become a command.
#pragma once

#include <cstdint>

namespace concerto {

enum class SampleStatus : std::uint8_t {
  kOk,
  kInvalid,    // the port flagged it invalid (never received, malformed, device fault)
  kNotFinite,  // a NaN or an infinity in a field that is used
  kStale,      // older than the allowed age, or stamped in the future
};

[[nodiscard]] constexpr const char* to_string(SampleStatus s) noexcept {
  switch (s) {
    case SampleStatus::kOk: return "ok";
    case SampleStatus::kInvalid: return "flagged invalid by the port";
    case SampleStatus::kNotFinite: return "holds a NaN or an infinity";
    case SampleStatus::kStale: return "stale or stamped in the future";
  }
  return "unknown";
}

// Age check shared by all samples: `stamp_ns` and `now_ns` on one monotonic clock (ns); a
// sample stamped in the future is not fresh, nor is any sample when max_age_ns < 0. The age
// is taken in unsigned arithmetic: for stamp <= now it is exact over the whole int64 range
// (a signed now - stamp overflows for a stamp such as INT64_MIN and wrapped to "fresh").
[[nodiscard]] constexpr bool is_fresh(std::int64_t stamp_ns, std::int64_t now_ns, std::int64_t max_age_ns) noexcept {
  if (stamp_ns > now_ns || max_age_ns < 0) return false;
  const std::uint64_t age = static_cast<std::uint64_t>(now_ns) - static_cast<std::uint64_t>(stamp_ns);
  return age <= static_cast<std::uint64_t>(max_age_ns);
}

}  // namespace concerto
