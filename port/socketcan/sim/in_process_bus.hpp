// An in-process CAN bus for protocol tests: a fixed number of ports, each with a fixed
// receive queue; a frame sent on one port reaches every other port, as on a real bus.
// Allocation-free, single-threaded; faults are injected: send failures (ENOBUFS-like, link
// down), error frames (bus-off) and arbitrary, also malformed, frames.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "socketcan/error_frame.hpp"
#include "socketcan/frame_transport.hpp"

namespace concerto::socketcan {

template <std::size_t kPorts, std::size_t kQueueCapacity>
class InProcessBus {
  static_assert(kPorts >= 2, "a bus connects at least two ports");
  static_assert(kQueueCapacity >= 1, "each port needs room for a frame");

 public:
  class Port final : public FrameTransport {
   public:
    [[nodiscard]] TransportStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept override {
      sent = 0;
      if (failing_sends_ > 0) {
        // An injected failure: the whole batch is lost, as the socket drops it on ENOBUFS.
        --failing_sends_;
        counters_.tx_dropped += frames.size();
        if (failure_ == TransportStatus::kTxQueueFull) ++counters_.tx_queue_full;
        if (failure_ == TransportStatus::kNetworkDown) ++counters_.network_down;
        return failure_;
      }
      TransportStatus status = TransportStatus::kOk;
      for (const CanFrame& f : frames) {
        if (f.len > kMaxDataLength) {
          ++counters_.tx_dropped;
          status = TransportStatus::kBadFrame;
          continue;
        }
        bus_->deliver(f, this);
        ++sent;
        ++counters_.frames_sent;
      }
      return status;
    }

    [[nodiscard]] TransportStatus receive(std::span<CanFrame> frames, std::size_t& received) noexcept override {
      received = 0;
      while (received < frames.size() && count_ > 0) {
        frames[received++] = queue_[head_];
        head_ = (head_ + 1) % kQueueCapacity;
        --count_;
        ++counters_.frames_received;
      }
      return TransportStatus::kOk;
    }

    [[nodiscard]] const TransportCounters& counters() const noexcept override { return counters_; }

    // The next `calls` send() calls fail with `failure` and drop their frames.
    void fail_sends(std::uint32_t calls, TransportStatus failure = TransportStatus::kTxQueueFull) noexcept {
      failing_sends_ = calls;
      failure_ = failure;
    }
    // Puts a frame into this port's receive queue only, bypassing send(): an error frame from
    // this node's own controller, or bytes no conforming node would send.
    void inject(const CanFrame& frame) noexcept { push(frame); }
    // An error frame from this port's controller reporting bus-off.
    void inject_bus_off() noexcept {
      CanFrame f;
      f.id = kErrorFlag | kErrBusOff;
      f.len = kErrorFrameLength;
      push(f);
    }
    [[nodiscard]] std::size_t queued() const noexcept { return count_; }

   private:
    friend class InProcessBus;
    void push(const CanFrame& frame) noexcept {
      if (count_ == kQueueCapacity) {  // a full queue drops the newest, as the kernel does
        ++counters_.rx_overflow;
        return;
      }
      queue_[(head_ + count_) % kQueueCapacity] = frame;
      queue_[(head_ + count_) % kQueueCapacity].stamp_ns = bus_->now_ns_;
      ++count_;
    }

    InProcessBus* bus_ = nullptr;
    std::array<CanFrame, kQueueCapacity> queue_{};
    std::size_t head_ = 0;
    std::size_t count_ = 0;
    std::uint32_t failing_sends_ = 0;
    TransportStatus failure_ = TransportStatus::kTxQueueFull;
    TransportCounters counters_{};
  };

  InProcessBus() noexcept {
    for (Port& p : ports_) p.bus_ = this;
  }
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;

  [[nodiscard]] Port& port(std::size_t index) noexcept { return ports_[index]; }
  // The time stamped on frames as they are queued (ns); tests advance it with their clock.
  void set_time(std::int64_t now_ns) noexcept { now_ns_ = now_ns; }
  // Every data frame that crossed the bus, for tests that count traffic (e.g. SYNCs).
  [[nodiscard]] std::uint64_t frames_on_bus() const noexcept { return frames_on_bus_; }

 private:
  void deliver(const CanFrame& frame, const Port* from) noexcept {
    ++frames_on_bus_;
    for (Port& p : ports_)
      if (&p != from) p.push(frame);
  }

  std::array<Port, kPorts> ports_{};
  std::int64_t now_ns_ = 0;
  std::uint64_t frames_on_bus_ = 0;
};

}  // namespace concerto::socketcan
