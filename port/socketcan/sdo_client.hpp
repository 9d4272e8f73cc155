// The master's SDO client for one node (CiA 301 expedited transfers, up to 4 bytes): one
// read or write at a time, a deadline, the server's abort code kept. Non-blocking: requests
// and aborts wait in a one-frame outbox the master sends with its cycle's batch.
#pragma once

#include <cstdint>

#include "socketcan/can_frame.hpp"
#include "socketcan/sdo_frame.hpp"

namespace concerto::socketcan {

enum class SdoStatus : std::uint8_t {
  kIdle,
  kBusy,         // request sent (or waiting in the outbox), no answer yet
  kDone,         // confirmed write, or read value in value()
  kAborted,      // the server aborted: abort_code() says why
  kTimeout,      // no answer before the deadline; the client sent abort 0x05040000
  kBadResponse,  // an answer that does not fit the request (other object, segmented, unknown command)
};

[[nodiscard]] const char* to_string(SdoStatus status) noexcept;

class SdoClient {
 public:
  void set_node(std::uint8_t node) noexcept;
  [[nodiscard]] std::uint8_t node() const noexcept { return node_; }

  // Starts an expedited write of `bytes` (1..4) bytes of value (little endian). False (and
  // nothing starts) while a transfer is in progress or for a size outside 1..4.
  [[nodiscard]] bool download(std::uint16_t index, std::uint8_t sub, std::uint32_t value, unsigned bytes,
                              std::int64_t now_ns, std::int64_t timeout_ns) noexcept;
  // Starts an expedited read. False while a transfer is in progress.
  [[nodiscard]] bool upload(std::uint16_t index, std::uint8_t sub, std::int64_t now_ns, std::int64_t timeout_ns) noexcept;

  // A frame received on 0x580 + node. Ignored (and counted) when no transfer waits for it.
  void on_response(const CanFrame& frame) noexcept;
  // Expires the deadline: kBusy becomes kTimeout and an abort goes to the outbox.
  void poll(std::int64_t now_ns) noexcept;
  // The frame to send this cycle, if any (a request, or an abort). Clears the outbox.
  [[nodiscard]] bool take_outgoing(CanFrame& frame) noexcept;
  // Back to kIdle after a finished transfer (kDone, kAborted, kTimeout, kBadResponse).
  void acknowledge() noexcept;

  [[nodiscard]] SdoStatus status() const noexcept { return status_; }
  [[nodiscard]] std::uint32_t abort_code() const noexcept { return abort_code_; }
  [[nodiscard]] std::uint32_t value() const noexcept { return value_; }     // a read's value, zero-extended
  [[nodiscard]] unsigned value_bytes() const noexcept { return value_bytes_; }  // 1..4 for a read
  [[nodiscard]] std::uint16_t index() const noexcept { return index_; }
  [[nodiscard]] std::uint8_t sub() const noexcept { return sub_; }
  [[nodiscard]] std::uint32_t unexpected_responses() const noexcept { return unexpected_; }

 private:
  void finish(SdoStatus status, std::uint32_t abort_code, bool send_abort) noexcept;

  std::uint8_t node_ = 0;
  SdoStatus status_ = SdoStatus::kIdle;
  bool is_upload_ = false;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::uint32_t value_ = 0;
  unsigned value_bytes_ = 0;
  std::uint32_t abort_code_ = 0;
  std::int64_t deadline_ns_ = 0;
  bool outgoing_ = false;
  CanFrame outbox_{};
  std::uint32_t unexpected_ = 0;
};

}  // namespace concerto::socketcan
