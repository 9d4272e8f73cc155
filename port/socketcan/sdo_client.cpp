#include "socketcan/sdo_client.hpp"

#include "socketcan/cob_id.hpp"
#include "socketcan/sdo_abort.hpp"

namespace concerto::socketcan {

const char* to_string(SdoStatus status) noexcept {
  switch (status) {
    case SdoStatus::kIdle: return "idle";
    case SdoStatus::kBusy: return "transfer in progress";
    case SdoStatus::kDone: return "done";
    case SdoStatus::kAborted: return "aborted by the server";
    case SdoStatus::kTimeout: return "no answer before the SDO timeout";
    case SdoStatus::kBadResponse: return "answer does not match the request";
  }
  return "unknown";
}

void SdoClient::set_node(std::uint8_t node) noexcept {
  *this = SdoClient{};
  node_ = node;
}

bool SdoClient::download(std::uint16_t index, std::uint8_t sub, std::uint32_t value, unsigned bytes,
                         std::int64_t now_ns, std::int64_t timeout_ns) noexcept {
  if (status_ == SdoStatus::kBusy || bytes < 1 || bytes > 4) return false;
  // Only the bytes that are transferred are meaningful; the rest go out as zeros.
  const std::uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : ((1u << (8 * bytes)) - 1u);
  SdoFrame request{sdo_download_command(bytes), index, sub, value & mask};
  outbox_ = request.to_frame(cob_id(FunctionCode::kSdoRequest, node_));
  outgoing_ = true;
  status_ = SdoStatus::kBusy;
  is_upload_ = false;
  index_ = index;
  sub_ = sub;
  value_ = value & mask;
  value_bytes_ = bytes;
  abort_code_ = 0;
  deadline_ns_ = now_ns + timeout_ns;
  return true;
}

bool SdoClient::upload(std::uint16_t index, std::uint8_t sub, std::int64_t now_ns, std::int64_t timeout_ns) noexcept {
  if (status_ == SdoStatus::kBusy) return false;
  SdoFrame request{kSdoUploadRequest, index, sub, 0};
  outbox_ = request.to_frame(cob_id(FunctionCode::kSdoRequest, node_));
  outgoing_ = true;
  status_ = SdoStatus::kBusy;
  is_upload_ = true;
  index_ = index;
  sub_ = sub;
  value_ = 0;
  value_bytes_ = 0;
  abort_code_ = 0;
  deadline_ns_ = now_ns + timeout_ns;
  return true;
}

void SdoClient::finish(SdoStatus status, std::uint32_t abort_code, bool send_abort) noexcept {
  status_ = status;
  abort_code_ = abort_code;
  if (send_abort) {
    outbox_ = SdoFrame{kSdoAbort, index_, sub_, abort_code}.to_frame(cob_id(FunctionCode::kSdoRequest, node_));
    outgoing_ = true;
  }
}

void SdoClient::on_response(const CanFrame& frame) noexcept {
  SdoFrame r;
  if (status_ != SdoStatus::kBusy || !decode_sdo(frame, r)) {
    ++unexpected_;
    return;
  }
  if (r.command == kSdoAbort) {
    // The server's abort names the object it refuses; one for another object is stale.
    if (r.index != index_ || r.sub != sub_) {
      ++unexpected_;
      return;
    }
    finish(SdoStatus::kAborted, r.data, false);
    return;
  }
  if (r.index != index_ || r.sub != sub_) {
    finish(SdoStatus::kBadResponse, kAbortGeneral, true);
    return;
  }
  if (!is_upload_) {
    if (r.command == kSdoDownloadConfirm) finish(SdoStatus::kDone, 0, false);
    else finish(SdoStatus::kBadResponse, kAbortCommandSpecifier, true);
    return;
  }
  // Upload initiate response: scs = 2 in bits 5-7, e (expedited) bit 1, s (size given) bit 0,
  // n (unused bytes, when e and s) bits 2-3.
  if ((r.command & 0xE0) != 0x40) {
    finish(SdoStatus::kBadResponse, kAbortCommandSpecifier, true);
    return;
  }
  const bool expedited = (r.command & 0x02) != 0;
  const bool size_given = (r.command & 0x01) != 0;
  if (!expedited) {  // a segmented transfer: more than 4 bytes, which this client never asks for
    finish(SdoStatus::kBadResponse, kAbortCommandSpecifier, true);
    return;
  }
  const unsigned bytes = size_given ? 4u - ((r.command >> 2) & 0x03u) : 4u;
  value_bytes_ = bytes;
  value_ = bytes == 4 ? r.data : (r.data & ((1u << (8 * bytes)) - 1u));
  finish(SdoStatus::kDone, 0, false);
}

void SdoClient::poll(std::int64_t now_ns) noexcept {
  if (status_ == SdoStatus::kBusy && now_ns >= deadline_ns_) finish(SdoStatus::kTimeout, kAbortTimeout, true);
}

bool SdoClient::take_outgoing(CanFrame& frame) noexcept {
  if (!outgoing_) return false;
  frame = outbox_;
  outgoing_ = false;
  return true;
}

void SdoClient::acknowledge() noexcept {
  if (status_ != SdoStatus::kBusy) status_ = SdoStatus::kIdle;
}

}  // namespace concerto::socketcan
