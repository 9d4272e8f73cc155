// The master's heartbeat consumer for one node (CiA 301): a first heartbeat (boot-up
// included) within a boot timeout, then each within the consumer time of the previous.
// Monitoring starts only at the first heartbeat, so a node that never appears is caught by
// the boot timeout, not by the consumer time.
#pragma once

#include <cstdint>

#include "socketcan/nmt.hpp"

namespace concerto::socketcan {

enum class HeartbeatStatus : std::uint8_t {
  kIdle,         // not armed
  kWaiting,      // armed, no heartbeat yet
  kAlive,        // the last heartbeat is within the consumer time
  kBootTimeout,  // nothing arrived within the boot timeout
  kLost,         // the consumer time passed since the last heartbeat
};

[[nodiscard]] constexpr const char* to_string(HeartbeatStatus s) noexcept {
  switch (s) {
    case HeartbeatStatus::kIdle: return "not monitored";
    case HeartbeatStatus::kWaiting: return "waiting for the first heartbeat";
    case HeartbeatStatus::kAlive: return "alive";
    case HeartbeatStatus::kBootTimeout: return "no heartbeat or boot-up within the boot timeout";
    case HeartbeatStatus::kLost: return "heartbeat lost";
  }
  return "unknown";
}

class HeartbeatConsumer {
 public:
  // Starts (or restarts) monitoring at now_ns. consumer_timeout_ns 0: presence only (a
  // drive whose producer time is not configured yet sends its boot-up and then nothing).
  void arm(std::int64_t now_ns, std::int64_t boot_timeout_ns, std::int64_t consumer_timeout_ns) noexcept {
    status_ = HeartbeatStatus::kWaiting;
    deadline_ns_ = now_ns + boot_timeout_ns;
    consumer_timeout_ns_ = consumer_timeout_ns;
    boot_ups_since_arm_ = 0;
  }
  void disarm() noexcept { status_ = HeartbeatStatus::kIdle; }

  void on_heartbeat(NmtState state, std::int64_t now_ns) noexcept {
    state_ = state;
    last_ns_ = now_ns;
    ++heartbeats_;
    if (state == NmtState::kBootUp) ++boot_ups_since_arm_;
    // A lost or never-seen node stays reported until the master re-arms: the fault latches.
    if (status_ == HeartbeatStatus::kWaiting || status_ == HeartbeatStatus::kAlive) {
      status_ = HeartbeatStatus::kAlive;
      deadline_ns_ = now_ns + consumer_timeout_ns_;
    }
  }

  [[nodiscard]] HeartbeatStatus poll(std::int64_t now_ns) noexcept {
    if (status_ == HeartbeatStatus::kWaiting && now_ns > deadline_ns_) status_ = HeartbeatStatus::kBootTimeout;
    if (status_ == HeartbeatStatus::kAlive && consumer_timeout_ns_ > 0 && now_ns > deadline_ns_)
      status_ = HeartbeatStatus::kLost;
    return status_;
  }

  [[nodiscard]] HeartbeatStatus status() const noexcept { return status_; }
  [[nodiscard]] NmtState state() const noexcept { return state_; }  // the last reported NMT state
  [[nodiscard]] std::int64_t last_ns() const noexcept { return last_ns_; }
  [[nodiscard]] std::uint32_t boot_ups_since_arm() const noexcept { return boot_ups_since_arm_; }
  [[nodiscard]] std::uint64_t heartbeats() const noexcept { return heartbeats_; }

 private:
  HeartbeatStatus status_ = HeartbeatStatus::kIdle;
  NmtState state_ = NmtState::kBootUp;
  std::int64_t deadline_ns_ = 0;
  std::int64_t consumer_timeout_ns_ = 0;
  std::int64_t last_ns_ = 0;
  std::uint32_t boot_ups_since_arm_ = 0;
  std::uint64_t heartbeats_ = 0;
};

}  // namespace concerto::socketcan
