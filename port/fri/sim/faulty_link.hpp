// The network side of a simulated FRI controller (Sunrise or KRC), for tests and the demo:
// a UDP endpoint on 127.0.0.1 that sends to one client and hears only from it, a stranger's
// socket, a seedable random source, and the faults it puts on the controller -> client
// path (loss, bursts, garbling, reordering, duplicates, a stranger's datagrams), with their
// counts. The protocol (what is sent, how it is garbled, what a reply must be) stays with
// the controller. Not RT: it blocks on the socket; it does not allocate.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "fri/udp_endpoint.hpp"

namespace concerto::fri {

// Faults on the controller -> client path; each message draws them in this order: loss,
// garbling, reordering, duplicate, stranger (a controller may add its own draws between).
struct NetworkFaults {
  double loss = 0.0;       // probability a message is not sent
  int burst_every = 0;     // every this many messages (0: never) a burst of lost ones...
  int burst_length = 0;    // ...this long, on top of the random loss
  double duplicate = 0.0;  // probability it is sent twice
  double reorder = 0.0;    // probability it is held back and sent after the next one
  double corrupt = 0.0;    // probability its bytes are garbled so that it no longer decodes
  double foreign = 0.0;    // probability a stranger (another socket) sends a valid-looking
                           // message to the client as well
  std::uint64_t seed = 1;
};

// What the faults did, counted by the link; the controllers' reports carry these fields.
struct NetworkCounters {
  std::uint32_t sent = 0;  // datagrams put on the wire, duplicates included
  std::uint32_t lost = 0;  // messages not sent (random loss and bursts)
  std::uint32_t duplicated = 0;
  std::uint32_t reordered = 0;
  std::uint32_t corrupted = 0;
  std::uint32_t foreign = 0;  // stranger datagrams sent to the client
  std::uint32_t bursts = 0;
  // Monotonic clock (ns) of the last message sent before each burst and of the first after it.
  static constexpr std::size_t kMaxBursts = 32;
  std::array<std::int64_t, kMaxBursts> burst_begin_ns{};
  std::array<std::int64_t, kMaxBursts> burst_end_ns{};
};

// Counts a contract violation and, if it is the first, describes it in `first` as
// "reply to <replied_to> <sequence>: <what>" (NUL-terminated).
void record_violation(std::uint32_t& counter, std::array<char, 200>& first, const char* replied_to,
                      unsigned sequence, const char* what) noexcept;

class FaultyLink {
 public:
  // The largest datagram the link holds back or receives, bytes.
  static constexpr std::size_t kCapacity = 2048;

  // The monotonic clock, ns.
  [[nodiscard]] static std::int64_t now_ns() noexcept;

  // Binds a socket on 127.0.0.1 (an ephemeral port) for the controller and one for the
  // stranger; datagrams are accepted from client_address:client_port only, and those larger
  // than receive_capacity (at most kCapacity) count as truncated.
  [[nodiscard]] UdpStatus open(const char* client_address, std::uint16_t client_port,
                               std::size_t receive_capacity) noexcept;
  [[nodiscard]] std::uint16_t port() const noexcept { return endpoint_.bound_port(); }

  // Starts a walk: the counters cleared, nothing held, the random source seeded, start_ns
  // taken as the time of the last message sent before a first burst.
  void reset(const NetworkFaults& faults, std::int64_t start_ns) noexcept;
  [[nodiscard]] const NetworkCounters& counters() const noexcept { return counters_; }

  // A uniform draw in [0, 1) (splitmix64: the same sequence on every platform), and whether
  // one falls below p.
  [[nodiscard]] double uniform() noexcept;
  [[nodiscard]] bool chance(double p) noexcept { return uniform() < p; }

  // Whether the message at `index` of the walk is lost (a burst starts every burst_every
  // messages, else a random loss), counted if so.
  [[nodiscard]] bool lose(std::int64_t index) noexcept;
  // A message (not lost) left at sent_ns: the end of a pending burst.
  void mark_sent(std::int64_t sent_ns) noexcept;
  // Whether the message about to be sent is to be garbled (counted if so); the controller
  // garbles it, as its protocol needs, before send().
  [[nodiscard]] bool corrupts() noexcept;
  // Sends a message: held back for reordering, or sent (and perhaps duplicated); a message
  // held back before goes after it.
  void send(const std::uint8_t* data, std::size_t size) noexcept;
  // Sends a stranger's datagram from the other socket, counted if it left.
  void send_foreign(const std::uint8_t* data, std::size_t size) noexcept;
  // Sends the message held back, if any (at the end of a walk).
  void flush() noexcept;

  // Receives the client's datagrams until until_ns, calling on_datagram(data, size, now_ns)
  // for each; for one larger than the receive capacity data is nullptr. Returns at until_ns
  // or on a socket error.
  template <class OnDatagram>
  void drain(std::int64_t until_ns, OnDatagram&& on_datagram) noexcept {
    for (;;) {
      const std::int64_t now = now_ns();
      if (now >= until_ns) return;
      // To the nanosecond: a millisecond poll would oversleep the next send by up to 1 ms.
      const UdpStatus ready = endpoint_.wait_readable(until_ns - now);
      if (ready == UdpStatus::kTimeout) continue;
      if (ready != UdpStatus::kOk) return;
      std::size_t size = 0;
      const UdpStatus status = endpoint_.receive(received_.data(), receive_capacity_, size, 0);
      if (status == UdpStatus::kOk) {
        on_datagram(static_cast<const std::uint8_t*>(received_.data()), size, now_ns());
      } else if (status == UdpStatus::kTruncated) {
        on_datagram(static_cast<const std::uint8_t*>(nullptr), std::size_t{0}, now_ns());
      } else if (status != UdpStatus::kTimeout) {
        return;
      }
    }
  }

 private:
  void put(const std::uint8_t* data, std::size_t size) noexcept;

  UdpEndpoint endpoint_;
  UdpEndpoint stranger_;
  NetworkFaults faults_;
  NetworkCounters counters_;
  std::uint64_t rng_state_ = 0;
  std::array<std::uint8_t, kCapacity> held_{};  // a datagram held back for reordering
  std::size_t held_size_ = 0;
  std::array<std::uint8_t, kCapacity> received_{};
  std::size_t receive_capacity_ = kCapacity;
  int burst_left_ = 0;
  bool burst_end_pending_ = false;
  std::int64_t last_sent_ns_ = 0;
};

}  // namespace concerto::fri
