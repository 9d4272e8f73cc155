// Uses the installed FRI port and its simulation: a Sunrise FRI client (UdpEndpoint +
// iiwa::Session) on its own thread against the simulated Sunrise on loopback, commanding
// joint 0 a 0.05 rad step that the session turns into steps of at most 2 mrad. The walk
// (5 messages per state, 60 in COMMANDING_ACTIVE, 5 ms apart: 0.4 s) must see no contract
// violation and end with joint 0 at the target, the others where they started.
#include <time.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <thread>

#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_session.hpp"
#include "fri/sim/simulated_sunrise.hpp"
#include "fri/udp_endpoint.hpp"

namespace {

using namespace concerto;
using namespace concerto::fri;

constexpr double kMaxStep = 0.002;  // rad per reply
constexpr double kStep = 0.05;      // rad asked of joint 0: 25 replies at kMaxStep

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// The client loop: each message due a reply gets one; while commanding, the target is the
// position commanding started from with joint 0 moved by kStep.
void serve(UdpEndpoint& endpoint, iiwa::Session& session, const std::atomic<bool>& stop) {
  std::array<std::uint8_t, kMaxDatagramSize> in{};
  std::array<std::uint8_t, kMaxDatagramSize> out{};
  auto reply = std::make_unique<CommandMessage>();
  iiwa::JointArray start{};
  bool started = false;
  while (!stop.load()) {
    std::size_t size = 0;
    if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
    if (session.on_datagram(in.data(), size, monotonic_ns()) != iiwa::MessageNote::kReplyDue) continue;
    const bool active = session.session_state() == SessionState::kCommandingActive;
    if (active && !started) start = session.ipo_position();
    started = active;
    JointCommand<iiwa::kJoints> target;
    target.mode = CommandMode::kPosition;
    target.position = start;
    target.position[0] += kStep;
    (void)session.make_reply(target, *reply);
    const EncodeResult e = encode_command(*reply, out.data(), out.size());
    if (e.ok()) (void)endpoint.reply(out.data(), e.size);
  }
}

}  // namespace

int main() {
  const iiwa::JointArray start = {0.1, -0.4, 0.2, 1.2, -0.3, 0.5, 0.0};
  UdpEndpoint endpoint;
  UdpConfig u;
  u.bind_address = "127.0.0.1";
  u.controller_address = "127.0.0.1";
  if (endpoint.open(u) != UdpStatus::kOk) return 1;

  SimulatedSunriseConfig c;
  c.client_port = endpoint.bound_port();
  c.send_period_ms = 5;
  c.messages_per_state = {5, 5, 5, 60, 5};
  c.start_position = start;
  c.max_axis_delta = kMaxStep;
  auto sim = std::make_unique<SimulatedSunrise>();  // a few kB of history: off the stack
  if (sim->open(c) != UdpStatus::kOk) return 1;
  endpoint.set_controller_port(sim->port());

  iiwa::SessionConfig sc;
  sc.lower_limit.fill(-2.9);
  sc.upper_limit.fill(2.9);
  sc.max_step = kMaxStep;
  sc.max_torque.fill(20.0);
  sc.lost_after_ns = 15'000'000;  // three of the controller's 5 ms periods (a time, ns)
  auto session = std::make_unique<iiwa::Session>(sc);
  if (validate(sc) != iiwa::ConfigStatus::kOk) return 1;

  std::atomic<bool> stop{false};
  std::thread client([&] { serve(endpoint, *session, stop); });
  const SimulatedSunriseReport r = sim->run();
  stop.store(true);
  client.join();

  bool ok = r.violations() == 0 && r.active_replies > 0 && r.max_active_delta <= kMaxStep;
  for (std::size_t k = 0; k < start.size(); ++k) {
    const double expected = start[k] + (k == 0 ? kStep : 0.0);
    ok = ok && std::abs(r.final_position[k] - expected) < 1e-9;
  }
  std::printf("consumer: %u messages, %u active replies, %u violations (%s), joint 0 %.6f -> %.6f rad\n", r.messages,
              r.active_replies, r.violations(), r.first_violation.data(), start[0], r.final_position[0]);
  return ok ? 0 : 1;
}
