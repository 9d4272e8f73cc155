#include "fri/sim/faulty_link.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace concerto::fri {

void record_violation(std::uint32_t& counter, std::array<char, 200>& first, const char* replied_to,
                      unsigned sequence, const char* what) noexcept {
  ++counter;
  if (first[0] == '\0') std::snprintf(first.data(), first.size(), "reply to %s %u: %s", replied_to, sequence, what);
}

std::int64_t FaultyLink::now_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

UdpStatus FaultyLink::open(const char* client_address, std::uint16_t client_port,
                           std::size_t receive_capacity) noexcept {
  receive_capacity_ = std::min(receive_capacity, kCapacity);
  UdpConfig udp;
  udp.bind_address = "127.0.0.1";
  udp.bind_port = 0;
  udp.controller_address = client_address;  // datagrams are accepted from the client only
  udp.controller_port = client_port;
  if (const UdpStatus status = endpoint_.open(udp); status != UdpStatus::kOk) return status;
  return stranger_.open(udp);
}

void FaultyLink::reset(const NetworkFaults& faults, std::int64_t start_ns) noexcept {
  faults_ = faults;
  counters_ = NetworkCounters{};
  rng_state_ = faults.seed;
  held_size_ = 0;
  burst_left_ = 0;
  burst_end_pending_ = false;
  last_sent_ns_ = start_ns;
}

double FaultyLink::uniform() noexcept {
  // splitmix64: small, seedable, the same sequence on every platform.
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

bool FaultyLink::lose(std::int64_t index) noexcept {
  if (faults_.burst_every > 0 && index > 0 && index % faults_.burst_every == 0 && faults_.burst_length > 0) {
    burst_left_ = faults_.burst_length;
    if (counters_.bursts < NetworkCounters::kMaxBursts) counters_.burst_begin_ns[counters_.bursts] = last_sent_ns_;
    ++counters_.bursts;
    burst_end_pending_ = true;
  }
  if (burst_left_ > 0 || uniform() < faults_.loss) {
    if (burst_left_ > 0) --burst_left_;
    ++counters_.lost;
    return true;
  }
  return false;
}

void FaultyLink::mark_sent(std::int64_t sent_ns) noexcept {
  last_sent_ns_ = sent_ns;
  if (burst_end_pending_ && burst_left_ == 0) {
    if (counters_.bursts <= NetworkCounters::kMaxBursts) counters_.burst_end_ns[counters_.bursts - 1] = sent_ns;
    burst_end_pending_ = false;
  }
}

bool FaultyLink::corrupts() noexcept {
  if (uniform() >= faults_.corrupt) return false;
  ++counters_.corrupted;
  return true;
}

void FaultyLink::put(const std::uint8_t* data, std::size_t size) noexcept {
  if (endpoint_.send_to_controller(data, size) == UdpStatus::kOk) ++counters_.sent;
}

void FaultyLink::send(const std::uint8_t* data, std::size_t size) noexcept {
  const bool had_held = held_size_ > 0;
  if (!had_held && size <= held_.size() && uniform() < faults_.reorder) {
    ++counters_.reordered;
    std::memcpy(held_.data(), data, size);
    held_size_ = size;
  } else {
    put(data, size);
    if (uniform() < faults_.duplicate) {
      ++counters_.duplicated;
      put(data, size);
    }
  }
  if (had_held) flush();
}

void FaultyLink::send_foreign(const std::uint8_t* data, std::size_t size) noexcept {
  if (stranger_.send_to_controller(data, size) == UdpStatus::kOk) ++counters_.foreign;
}

void FaultyLink::flush() noexcept {
  if (held_size_ == 0) return;
  put(held_.data(), held_size_);
  held_size_ = 0;
}

}  // namespace concerto::fri
