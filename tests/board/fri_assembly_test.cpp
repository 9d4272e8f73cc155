// The dual-arm assembly over KUKA FRI in real time: both arms behind simulated controllers
// on loopback UDP, one cycle clocked by the iiwa's packets (or a local timer), the LWR4's
// latest sample age-checked, the iiwa's flange wrench estimated from its external joint
// torques. Each run is bounded (seconds of real time), so each test covers one stretch of
// the scenario; the whole assembly runs in `concerto-demo --port fri`.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

#include "apps/fri_assembly.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

using board::AssemblySummary;
using board::FriAssembly;
using board::FriAssemblyOptions;
namespace cell = board::cell;

// This host's threads can be stalled for tens of milliseconds (a shared machine: 12.7 ms
// wake-up lateness under SCHED_FIFO measured by concerto-latency --paced, 35 ms gaps seen);
// the simulated controllers share its CPUs, so the age limit of the runs that must not
// fault is well above that. The test of the age check itself silences the KRC for longer.
constexpr std::int64_t kTolerantAgeNs = 100'000'000;
// Likewise the compute budget (the 1 ms period): a cycle preempted by the simulated
// controllers' threads, or slowed tenfold under ASan, overruns it now and then, and 3 ms of
// them in a row would latch a fault that says nothing about FRI. Overruns are still counted.
constexpr std::int64_t kTolerantOverrunTimeNs = 1'000'000'000'000;  // 1000 s

const board::PhaseRecord* phase(const AssemblySummary& s, int arm, int state) {
  for (int k = 0; k < s.phase_count[static_cast<std::size_t>(arm)]; ++k)
    if (s.phases[static_cast<std::size_t>(arm)][static_cast<std::size_t>(k)].state == state)
      return &s.phases[static_cast<std::size_t>(arm)][static_cast<std::size_t>(k)];
  return nullptr;
}

TEST(DualArmLink, RejectsBadConfigurationsWithAReason) {
  fri::DualArmLinkConfig config;
  config.iiwa_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
  config.lwr_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
  config.iiwa.lower_limit.fill(-1.0);
  config.iiwa.upper_limit.fill(1.0);
  config.iiwa.max_torque.fill(10.0);
  config.timer_period_ns = 50'000;  // 20 kHz
  EXPECT_EQ(fri::DualArmLink(config).open(), fri::DualArmLinkStatus::kBadPeriod);
  config.timer_period_ns = 1'000'000;
  config.iiwa.max_step = 0.0;
  EXPECT_EQ(fri::DualArmLink(config).open(), fri::DualArmLinkStatus::kBadIiwaConfig);
  config.iiwa.max_step = 0.002;
  config.lwr_udp.bind_address = "not an address";
  EXPECT_EQ(fri::DualArmLink(config).open(), fri::DualArmLinkStatus::kLwrSocket);
  EXPECT_STRNE(fri::to_string(fri::DualArmLinkStatus::kLwrSocket), "?");
  config.lwr_udp.bind_address = "127.0.0.1";
  EXPECT_EQ(fri::DualArmLink(config).open(), fri::DualArmLinkStatus::kOk);
}

// A time limit that makes no sense at the cell's period is refused at start, before any
// controller is started, the reason naming the setting: a connection-loss limit of 3 ms
// (the sessions' own default, three periods at 1 ms) against --period-ms 4.
TEST(FriAssembly, RefusesALossLimitShorterThanThePeriodNamingIt) {
  FriAssemblyOptions options;
  options.period_ms = 4;
  options.lost_after_ns = 3'000'000;
  FriAssembly run(options);
  const char* reason = "";
  EXPECT_FALSE(run.start(reason));
  EXPECT_EQ(run.link_status(), fri::DualArmLinkStatus::kIiwaLossBelowPeriod);
  EXPECT_NE(std::string(reason).find("iiwa.lost_after_ns"), std::string::npos) << reason;
}

// The iiwa's approach and its pre-pick through the first push, over FRI: the timing of the
// in-process simulation, the push absorbed by the admittance through the estimated wrench,
// every reply within both controllers' contracts, no allocation in the cycle.
TEST(FriAssembly, PrePickUnderAPushOverFri) {
  FriAssemblyOptions options;
  options.duration = 20.0;  // at most; the loop ends 1.5 s after the first push (pre-pick 3.4-6.2 s)
  options.max_sample_age_ns = kTolerantAgeNs;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;
  std::uint64_t allocations = 0;
  double force_sum = 0.0;
  int force_samples = 0;
  double force_max = 0.0;
  // When the iiwa falls silent (here: its simulated controller's thread stalled by this
  // host) the controller holds it and its motion restarts from rest afterwards, which
  // costs that motion time: the times each hold began, to allow for them below.
  std::array<double, 512> holds{};
  std::size_t hold_count = 0;
  bool held = false;
  // The first cycles outside the count: the simulated controllers' threads must be running
  // (under ASan a new thread's start-up allocates, in the thread, whenever it first runs).
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(run.step());
  {
    CountingScope scope;
    const double resume_after = board::pre_pick_pushes().windows[0].end + 1.5 + 0.01;  // s into the pre-pick
    while (run.step()) {
      const double pre_pick_entered = run.recorder().pre_pick_entered();
      if (pre_pick_entered >= 0.0 && run.time() > pre_pick_entered + resume_after) break;
      const bool iiwa_held = (run.controller().report().held & (1u << cell::kIiwaArm)) != 0;
      if (iiwa_held && !held && hold_count < holds.size()) holds[hold_count++] = run.time();
      held = iiwa_held;
      // The push's plateau, 0.3 s after it reached 25 N (the estimate's 10 Hz low-pass and
      // the admittance settle): the estimated force against the truth.
      const board::TraceRecord& r = run.record();
      if (r.push > 24.99) {
        force_max = std::fmax(force_max, r.iiwa_force);
        force_sum += r.iiwa_force;
        ++force_samples;
      }
    }
    allocations = scope.allocations();
  }
  run.finish();
  const AssemblySummary s = run.summary();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(run.link_status(), fri::DualArmLinkStatus::kOk);

  // Both controllers saw a conforming client all along.
  EXPECT_EQ(run.sunrise_report().violations(), 0u) << run.sunrise_report().first_violation.data();
  EXPECT_EQ(run.sunrise_report().observations(), 0u) << run.sunrise_report().first_observation.data();
  EXPECT_EQ(run.krc_report().violations(), 0u) << run.krc_report().first_violation.data();
  EXPECT_EQ(run.krc_report().observations(), 0u) << run.krc_report().first_observation.data();
  EXPECT_LE(run.sunrise_report().max_active_delta, 0.002 + 1e-12);
  // The controller planned within the sessions' step guard: no command was clamped.
  EXPECT_EQ(run.link().iiwa().faults(), 0u);
  EXPECT_EQ(run.link().lwr().faults(), 0u);
  EXPECT_GT(run.sunrise_report().active_replies, 11'000u);
  EXPECT_GT(run.krc_report().command_replies, 11'000u);

  // The approach took its profile's time and the pre-pick began, as in the simulation; a
  // hold stops the arm and its motion's progress re-accelerates from rest, which loses at
  // most v / 2a of the profile (0.5 s at the cell's 0.1 m/s and 0.1 m/s^2) per hold.
  const board::PhaseRecord* approach = phase(s, cell::kIiwaArm, cell::IiwaRegion::index_of<cell::Approach>);
  ASSERT_NE(approach, nullptr);
  const auto holds_between = [&](double from, double to) {
    int n = 0;
    for (std::size_t k = 0; k < hold_count; ++k) n += holds[k] >= from && holds[k] < to ? 1 : 0;
    return n;
  };
  const int approach_holds = holds_between(approach->start, approach->end);
  const auto& limits = run.controller().machine().region<cell::kIiwaArm>().skill<cell::Approach>().parameters.limits;
  const double loss_per_hold = limits.v_max / (2.0 * limits.a_max);
  EXPECT_GE(approach->end - approach->start, approach->nominal - 0.1);
  EXPECT_LE(approach->end - approach->start, approach->nominal + 0.1 + loss_per_hold * approach_holds);
  ASSERT_NE(phase(s, cell::kIiwaArm, cell::IiwaRegion::index_of<cell::PrePick>), nullptr)
      << "faults seen: " << control::fault_name(s.faults_seen) << " (0x" << std::hex << s.faults_seen << ")";
  EXPECT_EQ(s.safe_stop_cycles, 0u);
  EXPECT_EQ(s.fallbacks, 0u);
  EXPECT_EQ(s.faults_seen, 0u) << control::fault_name(s.faults_seen);
  EXPECT_GE(s.min_distance, 0.05 - 0.002);

  // The push: the weight scaling gave way (the simulation: 1.0 % of the nominal advance)
  // and the motion resumed at its cruise rate afterwards.
  ASSERT_GT(s.push_nominal_advance[0], 0.1);
  EXPECT_LT((s.push_s_end[0] - s.push_s_start[0]) / s.push_nominal_advance[0], 0.05);
  // The rate 1.5 s after the push, unless a hold in the 0.5 s before that instant slowed it.
  const board::PhaseRecord* pre_pick = phase(s, cell::kIiwaArm, cell::IiwaRegion::index_of<cell::PrePick>);
  ASSERT_NE(pre_pick, nullptr);
  const double resume_at = pre_pick->start + board::pre_pick_pushes().windows[0].end + 1.5;
  if (holds_between(resume_at - 0.5, resume_at + 0.01) == 0)
    EXPECT_NEAR(s.resume_rate[0], s.pre_pick_cruise_rate, 0.05 * s.pre_pick_cruise_rate);
  else
    std::printf("resume rate not checked: the iiwa was held within 0.5 s before it\n");
  // The estimated flange force during the push's plateau: 25 N through tau = J'W, the
  // damped inverse and the tare (the admittance yields, so the push stays at 25 N).
  std::printf("push 1 over FRI: advance %.1f %% of nominal, resume rate %.4f /s (cruise %.4f), estimated |F| mean %.2f N "
              "max %.2f N over %d cycles at 25 N, approach %.3f s (profile %.3f s, %d holds in it), %zu holds in all, "
              "%llu overruns\n",
              100.0 * (s.push_s_end[0] - s.push_s_start[0]) / s.push_nominal_advance[0], s.resume_rate[0],
              s.pre_pick_cruise_rate, force_sum / force_samples, force_max, force_samples, approach->end - approach->start,
              approach->nominal, approach_holds, hold_count, static_cast<unsigned long long>(s.overruns));
  ASSERT_GT(force_samples, 1000);
  EXPECT_NEAR(force_sum / force_samples, 25.0, 2.5);
  EXPECT_LT(force_max, 30.0);
}

// The LWR4 falls silent (its KRC's messages lost for 0.4 s): the controller keeps its
// cycle on the iiwa's packets, finds the LWR4's latest sample too old once it passes the
// age limit, latches the fault and brings both arms to a standstill without a jump.
TEST(FriAssembly, ASilentLwr4IsAFaultAtTheAgeLimit) {
  FriAssemblyOptions options;
  options.duration = 6.0;
  options.max_sample_age_ns = 50'000'000;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  options.lwr_faults.network.burst_every = 2'500;  // from the KRC's 2,500th message (2.5 s) on
  options.lwr_faults.network.burst_length = 400;
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;
  double age_at_fault = -1.0;
  double age_before = -1.0;  // the LWR4 sample's age at the cycle before the fault
  double age = 0.0;
  std::uint32_t faults = 0;
  while (run.step()) {
    const auto& report = run.controller().report();
    const double previous = age;
    age = 1e-9 * static_cast<double>(run.last_cycle_ns() - run.controller().robot<cell::kLwrArm>().measured.stamp_ns);
    if (report.status == control::CycleStatus::kSafeStop && age_at_fault < 0.0) {
      faults = report.faults;
      age_at_fault = age;
      age_before = previous;
    }
  }
  run.finish();
  ASSERT_GE(age_at_fault, 0.0) << "no fault";
  std::printf("LWR4 sample age at the fault %.2f ms, at the cycle before %.2f ms\n", 1e3 * age_at_fault, 1e3 * age_before);
  EXPECT_NE(faults & control::kJointStateInvalid, 0u) << control::fault_name(faults);
  // The first cycle past the limit faulted, not one before it (the iiwa's cycles go on at
  // 1 kHz, so that is 50 ms plus at most a period, unless this host stalled the loop).
  EXPECT_GT(age_at_fault, 0.050);
  EXPECT_LE(age_before, 0.050);
  // The iiwa was answered all along, never with a jump; the KRC saw no contract breach
  // (its lost messages were answered by nobody, as they must be).
  EXPECT_EQ(run.sunrise_report().violations(), 0u) << run.sunrise_report().first_violation.data();
  EXPECT_EQ(run.sunrise_report().observations(), 0u) << run.sunrise_report().first_observation.data();
  EXPECT_EQ(run.krc_report().violations(), 0u) << run.krc_report().first_violation.data();
  EXPECT_EQ(run.krc_report().observations(), 0u) << run.krc_report().first_observation.data();
  EXPECT_LE(run.sunrise_report().max_active_delta, 0.002 + 1e-12);
  EXPECT_GE(run.krc_report().lost, 400u);
  // Standstill at the end: the last commanded velocities are zero.
  EXPECT_LT(run.controller().robot<cell::kIiwaArm>().qdot.norm(), 1e-9);
  EXPECT_LT(run.controller().robot<cell::kLwrArm>().qdot.norm(), 1e-9);
}

// The KRC sends a measurement 30 ms late now and then (as when its thread stalls: the late
// one still in command mode; the measurements it then sends in a hurry to catch up find
// their replies missing, so it leaves command mode for a while after each). Meanwhile the
// iiwa's packets clock 30 cycles; had the controller gone on advancing the LWR4's command,
// the reply to that late message would step about 5 mrad (0.17 rad/s on its approach) and
// the session would clamp it (16 clamps in this run without the hold). The link finds the
// LWR4 overdue once one more cycle could step its reply past the guard, the controller
// holds it, and it restarts from rest when answered.
TEST(FriAssembly, ALateLwr4IsHeldNotClamped) {
  FriAssemblyOptions options;
  options.duration = 4.0;
  options.max_sample_age_ns = kTolerantAgeNs;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  options.lwr_faults.delay = 0.0015;  // about one measurement in 700
  options.lwr_faults.delay_ms = 30;
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;
  while (run.step()) {
  }
  run.finish();
  const AssemblySummary s = run.summary();
  const auto& c = run.run_counters();
  std::printf("%u late measurements, LWR4 overdue %llu cycles, held %llu cycles in %llu holds, largest step %.3f mrad\n",
              run.krc_report().delayed, static_cast<unsigned long long>(c.lwr_overdue_cycles),
              static_cast<unsigned long long>(run.held_cycles()[cell::kLwrArm]),
              static_cast<unsigned long long>(run.holds()[cell::kLwrArm]), 1e3 * run.krc_report().max_command_delta);
  ASSERT_GE(run.krc_report().delayed, 4u);
  EXPECT_EQ(run.link().lwr().faults(), 0u);       // no reply clamped
  EXPECT_EQ(run.link().iiwa().faults(), 0u);
  // Overdue at least once (a delay that falls where the KRC is out of command mode, after a
  // host stall, holds the LWR4 anyway: 70-ish overdue cycles on a quiet host, 19 on a busy one).
  EXPECT_GE(c.lwr_overdue_cycles, 1u);
  EXPECT_GE(run.holds()[cell::kLwrArm], 4u);
  EXPECT_EQ(c.iiwa_overdue_cycles, 0u);  // the clock is never overdue
  EXPECT_EQ(run.krc_report().violations(), 0u) << run.krc_report().first_violation.data();
  EXPECT_EQ(run.krc_report().observations(), 0u) << run.krc_report().first_observation.data();
  EXPECT_EQ(run.sunrise_report().violations(), 0u) << run.sunrise_report().first_violation.data();
  EXPECT_EQ(run.sunrise_report().observations(), 0u) << run.sunrise_report().first_observation.data();
  EXPECT_LE(run.krc_report().max_command_delta, 0.002 + fri::lwr4::SimulatedKrc::kWireQuantization);
  EXPECT_EQ(s.faults_seen, 0u) << control::fault_name(s.faults_seen);
  EXPECT_EQ(s.fallbacks, 0u);
}

// The iiwa, the clock, falls silent (its controller's messages lost for 0.4 s): the cell
// waits through a silence shorter than the age limit, then the fallback timer drives the
// cycle, the controller finds the iiwa's sample too old, latches the fault and brings the
// LWR4, still answered, to a standstill within the KRC's contract.
TEST(FriAssembly, ASilentIiwaStopsBothArmsOnTheFallbackTimer) {
  FriAssemblyOptions options;
  options.duration = 6.0;
  options.max_sample_age_ns = 50'000'000;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  options.iiwa_faults.burst_every = 2'500;  // from the Sunrise's 2,500th message (2.5 s) on
  options.iiwa_faults.burst_length = 400;
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;
  double age_at_fault = -1.0;
  double age_before = -1.0;
  double age = 0.0;
  std::uint32_t faults = 0;
  std::uint64_t timer_cycles_at_fault = 0;
  while (run.step()) {
    const auto& report = run.controller().report();
    const double previous = age;
    age = 1e-9 * static_cast<double>(run.last_cycle_ns() - run.controller().robot<cell::kIiwaArm>().measured.stamp_ns);
    if (report.status == control::CycleStatus::kSafeStop && age_at_fault < 0.0) {
      faults = report.faults;
      age_at_fault = age;
      age_before = previous;
      timer_cycles_at_fault = run.link().counters().timer_cycles;
    }
  }
  run.finish();
  ASSERT_GE(age_at_fault, 0.0) << "no fault";
  std::printf("iiwa sample age at the fault %.2f ms, at the cycle before %.2f ms, %llu fallback cycles by then\n",
              1e3 * age_at_fault, 1e3 * age_before, static_cast<unsigned long long>(timer_cycles_at_fault));
  EXPECT_NE(faults & control::kJointStateInvalid, 0u) << control::fault_name(faults);
  EXPECT_GT(age_at_fault, 0.050);
  EXPECT_LE(age_before, 0.050);
  EXPECT_GE(timer_cycles_at_fault, 1u) << "the fault came on the fallback timer";
  EXPECT_EQ(run.sunrise_report().violations(), 0u) << run.sunrise_report().first_violation.data();
  EXPECT_EQ(run.sunrise_report().observations(), 0u) << run.sunrise_report().first_observation.data();
  EXPECT_EQ(run.krc_report().violations(), 0u) << run.krc_report().first_violation.data();
  EXPECT_EQ(run.krc_report().observations(), 0u) << run.krc_report().first_observation.data();
  EXPECT_LE(run.krc_report().max_command_delta, 0.002 + fri::lwr4::SimulatedKrc::kWireQuantization);
  EXPECT_GE(run.sunrise_report().lost, 400u);
  EXPECT_LT(run.controller().robot<cell::kIiwaArm>().qdot.norm(), 1e-9);
  EXPECT_LT(run.controller().robot<cell::kLwrArm>().qdot.norm(), 1e-9);
}

// A local timer clocks the cycle instead: both robots are answered as their messages
// arrive, the controller runs once per timer period. A stranger on another port of
// 127.0.0.1 sends after every message of both simulated controllers: counted, ignored.
TEST(FriAssembly, ALocalTimerClocksBothArms) {
  FriAssemblyOptions options;
  options.duration = 2.0;
  options.clock = fri::CycleClock::kLocalTimer;
  options.iiwa_faults.foreign = 1.0;
  options.lwr_faults.network.foreign = 1.0;
  options.max_sample_age_ns = kTolerantAgeNs;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;
  while (run.step()) {
  }
  const std::uint64_t cycles = run.link().counters().cycles;
  run.finish();
  const AssemblySummary s = run.summary();
  EXPECT_EQ(run.link_status(), fri::DualArmLinkStatus::kOk);
  EXPECT_EQ(run.sunrise_report().violations(), 0u) << run.sunrise_report().first_violation.data();
  EXPECT_EQ(run.sunrise_report().observations(), 0u) << run.sunrise_report().first_observation.data();
  EXPECT_EQ(run.krc_report().violations(), 0u) << run.krc_report().first_violation.data();
  EXPECT_EQ(run.krc_report().observations(), 0u) << run.krc_report().first_observation.data();
  EXPECT_EQ(run.link().counters().timer_cycles, 0u);  // under kLocalTimer every cycle is the timer's, none a fallback
  EXPECT_GT(cycles, 2'000u);
  EXPECT_GT(run.sunrise_report().active_replies, 1'500u);
  EXPECT_GT(run.krc_report().command_replies, 1'500u);
  EXPECT_EQ(s.faults_seen, 0u) << control::fault_name(s.faults_seen);
  // The approach moved on: 2 s of its 4.04 s profile.
  EXPECT_GT(run.record().progress[cell::kIiwaArm], 0.2);
  EXPECT_GT(run.sunrise_report().foreign, 2'000u);
  EXPECT_LE(run.link().iiwa_endpoint().foreign_datagrams(), run.sunrise_report().foreign);
  EXPECT_GE(run.link().iiwa_endpoint().foreign_datagrams() + 200, run.sunrise_report().foreign);
  EXPECT_LE(run.link().lwr_endpoint().foreign_datagrams(), run.krc_report().foreign);
  EXPECT_GE(run.link().lwr_endpoint().foreign_datagrams() + 200, run.krc_report().foreign);
  EXPECT_EQ(run.link().iiwa().resynchronizations(), 0u);
}

// Real controllers instead of the simulated ones in-process: the client binds its own
// endpoints and takes datagrams from the configured controller addresses, here two
// simulated controllers started separately (perfect servos, no grippers: the approach only).
// Any source port of those addresses until the first valid message pins it: a stranger on
// another port of 127.0.0.1 sends a datagram with a counter far off after every message of
// both controllers (the drill that, before the pin, moved the replies to the stranger and
// safe-stopped the cell); every one is counted and ignored.
TEST(FriAssembly, RunsAgainstControllersItDidNotStart) {
  FriAssemblyOptions options;
  options.duration = 2.5;
  options.max_sample_age_ns = kTolerantAgeNs;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  options.iiwa_controller = "127.0.0.1";
  options.lwr_controller = "127.0.0.1";
  options.bind_address = "127.0.0.1";
  options.iiwa_port = 0;  // ephemeral, told to the controllers below
  options.lwr_port = 0;
  ASSERT_TRUE(options.real_controllers());
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;

  fri::SimulatedSunrise sunrise;
  fri::SimulatedSunriseConfig sc;
  sc.client_port = run.link().iiwa_endpoint().bound_port();
  sc.send_period_ms = 1;
  sc.messages_per_state = {20, 20, 20, 10'000, 20};  // longer than the run: stopped after it
  // The controller's FRI IO configuration must have the gripper's IOs (board/README.md).
  sc.boolean_outputs[cell::kGripperCloseBit] = cell::kGripperCloseOutput;
  sc.boolean_inputs[cell::kGripperClosedBit] = cell::kGripperClosedInput;
  sc.boolean_inputs[cell::kGripperOpenedBit] = cell::kGripperOpenedInput;
  for (std::size_t k = 0; k < 7; ++k) sc.start_position[k] = cell::iiwa_home()[static_cast<Eigen::Index>(k)];
  sc.faults.foreign = 1.0;
  ASSERT_EQ(sunrise.open(sc), fri::UdpStatus::kOk);
  fri::lwr4::SimulatedKrc krc;
  fri::lwr4::SimulatedKrcConfig kc;
  kc.client_port = run.link().lwr_endpoint().bound_port();
  kc.send_period_ms = 1;
  kc.command_messages = 10'000;
  kc.max_messages = 20'000;
  for (std::size_t k = 0; k < 7; ++k) kc.start_position[k] = cell::lwr_home()[static_cast<Eigen::Index>(k)];
  kc.faults.network.foreign = 1.0;
  ASSERT_EQ(krc.open(kc), fri::UdpStatus::kOk);
  fri::SimulatedSunriseReport sunrise_report;
  fri::lwr4::SimulatedKrcReport krc_report;
  std::thread sunrise_thread([&] { sunrise_report = sunrise.run(); });
  std::thread krc_thread([&] { krc_report = krc.run(); });
  while (run.step()) {
  }
  run.finish();  // nothing of its own to stop
  sunrise.request_stop();
  krc.request_stop();
  sunrise_thread.join();
  krc_thread.join();

  EXPECT_EQ(sunrise_report.violations(), 0u) << sunrise_report.first_violation.data();

  EXPECT_EQ(sunrise_report.observations(), 0u) << sunrise_report.first_observation.data();
  EXPECT_EQ(krc_report.violations(), 0u) << krc_report.first_violation.data();
  EXPECT_EQ(krc_report.observations(), 0u) << krc_report.first_observation.data();
  EXPECT_GT(sunrise_report.active_replies, 2'000u);
  EXPECT_GT(krc_report.command_replies, 2'000u);
  EXPECT_EQ(run.summary().faults_seen, 0u) << control::fault_name(run.summary().faults_seen);
  // Every stranger's datagram dropped at the socket once the controllers were pinned (the
  // ones sent after the run ended were never read).
  EXPECT_GT(sunrise_report.foreign, 2'000u);
  EXPECT_GT(krc_report.foreign, 2'000u);
  EXPECT_LE(run.link().iiwa_endpoint().foreign_datagrams(), sunrise_report.foreign);
  EXPECT_GE(run.link().iiwa_endpoint().foreign_datagrams() + 200, sunrise_report.foreign);
  EXPECT_LE(run.link().lwr_endpoint().foreign_datagrams(), krc_report.foreign);
  EXPECT_GE(run.link().lwr_endpoint().foreign_datagrams() + 200, krc_report.foreign);
  // Never the stranger: its counters are 100,000 (iiwa) and 20,000 (LWR4) ahead, and
  // following them would have been a resynchronization, or stale controller messages.
  EXPECT_GE(run.link().iiwa_endpoint().pins(), 1u);
  EXPECT_GE(run.link().lwr_endpoint().pins(), 1u);
  EXPECT_EQ(run.link().iiwa().resynchronizations(), 0u);
  EXPECT_EQ(run.link().iiwa().stale_messages(), 0u);
  EXPECT_EQ(run.link().lwr().stale_measurements(), 0u);
  // Both arms were moved along their approach by the controller's commands.
  double iiwa_moved = 0.0, lwr_moved = 0.0;
  for (std::size_t k = 0; k < 7; ++k) {
    iiwa_moved = std::fmax(iiwa_moved, std::abs(sunrise_report.final_position[k] - sc.start_position[k]));
    lwr_moved = std::fmax(lwr_moved, std::abs(krc_report.final_position[k] - kc.start_position[k]));
  }
  EXPECT_GT(iiwa_moved, 0.05);
  EXPECT_GT(lwr_moved, 0.05);
}

// --port fri --period-ms 2: the cell's dt is the robot controllers' period, told by their
// messages (the Sunrise's sendPeriod x receiveMultiplier, here 2 x 1 and 1 x 2 ms, the KRC's
// sample times 2 ms), and the assembly runs at it: through the approach into the pre-pick,
// the approach on its planned time within 1 % (plus what holds cost), every reply within
// both controllers' contracts, no command clamped, no fault.
struct SunrisePeriod {
  std::uint32_t send_period_ms;
  std::uint32_t receive_multiplier;
};
class FriAssemblyAtTwoMilliseconds : public ::testing::TestWithParam<SunrisePeriod> {};

TEST_P(FriAssemblyAtTwoMilliseconds, RunsTheAssemblyWithTheControllersPeriod) {
  FriAssemblyOptions options;
  options.period_ms = 2;
  options.sunrise_send_period_ms = GetParam().send_period_ms;
  options.sunrise_receive_multiplier = GetParam().receive_multiplier;
  options.duration = 12.0;  // at most; the loop ends 1 s into the pre-pick (about 4.5 s)
  options.max_sample_age_ns = kTolerantAgeNs;
  options.max_overrun_time_ns = kTolerantOverrunTimeNs;
  FriAssembly run(options);
  const char* reason = "";
  ASSERT_TRUE(run.start(reason)) << reason;
  std::array<double, 512> holds{};
  std::size_t hold_count = 0;
  bool held = false;
  while (run.step()) {
    const double pre_pick_entered = run.recorder().pre_pick_entered();
    if (pre_pick_entered >= 0.0 && run.time() > pre_pick_entered + 1.0) break;
    const bool iiwa_held = (run.controller().report().held & (1u << cell::kIiwaArm)) != 0;
    if (iiwa_held && !held && hold_count < holds.size()) holds[hold_count++] = run.time();
    held = iiwa_held;
  }
  run.finish();
  const AssemblySummary s = run.summary();
  EXPECT_EQ(run.link_status(), fri::DualArmLinkStatus::kOk);
  EXPECT_EQ(run.period_check(), fri::PeriodCheck::kAgrees) << run.period_refusal();
  EXPECT_EQ(run.link().iiwa().reply_period_ns(), 2'000'000);
  EXPECT_EQ(run.link().lwr().command_period_ns(), 2'000'000);
  EXPECT_EQ(run.controller().parameters().cycle_time, 0.002);
  EXPECT_EQ(run.controller().context().cycle_time(), 0.002);
  EXPECT_EQ(run.sunrise_report().violations(), 0u) << run.sunrise_report().first_violation.data();
  EXPECT_EQ(run.krc_report().violations(), 0u) << run.krc_report().first_violation.data();
  EXPECT_LE(run.sunrise_report().max_active_delta, 0.002 + 1e-12);
  EXPECT_EQ(run.link().iiwa().faults(), 0u);
  EXPECT_EQ(run.link().lwr().faults(), 0u);
  EXPECT_GT(run.sunrise_report().active_replies, 1'000u);
  EXPECT_EQ(s.safe_stop_cycles, 0u);
  EXPECT_EQ(s.fallbacks, 0u);
  EXPECT_EQ(s.faults_seen, 0u) << control::fault_name(s.faults_seen);

  const board::PhaseRecord* approach = phase(s, cell::kIiwaArm, cell::IiwaRegion::index_of<cell::Approach>);
  ASSERT_NE(approach, nullptr);
  ASSERT_NE(phase(s, cell::kIiwaArm, cell::IiwaRegion::index_of<cell::PrePick>), nullptr);
  int approach_holds = 0;
  for (std::size_t k = 0; k < hold_count; ++k) approach_holds += holds[k] >= approach->start && holds[k] < approach->end;
  const auto& limits = run.controller().machine().region<cell::kIiwaArm>().skill<cell::Approach>().parameters.limits;
  const double loss_per_hold = limits.v_max / (2.0 * limits.a_max);  // a hold re-accelerates from rest
  const double took = approach->end - approach->start;
  std::printf("approach at 2 ms (Sunrise %u ms x %u): %.3f s, profile %.3f s, %d holds in it\n", GetParam().send_period_ms,
              GetParam().receive_multiplier, took, approach->nominal, approach_holds);
  EXPECT_GE(took, 0.99 * approach->nominal);
  EXPECT_LE(took, 1.01 * approach->nominal + loss_per_hold * approach_holds);
}

INSTANTIATE_TEST_SUITE_P(SendPeriodTimesMultiplier, FriAssemblyAtTwoMilliseconds,
                         ::testing::Values(SunrisePeriod{2, 1}, SunrisePeriod{1, 2}),
                         [](const ::testing::TestParamInfo<SunrisePeriod>& period) {
                           return std::to_string(period.param.send_period_ms) + "msX" +
                                  std::to_string(period.param.receive_multiplier);
                         });

// A robot controller whose period is not the configured one (the Sunrise's sendPeriod 1 ms
// x receiveMultiplier 2 against --period-ms 1; the KRC's 2 ms sample times against 1 ms) is
// refused at its first message: the run ends, the controller never ran, nothing was
// commanded, and the refusal names both periods.
TEST(FriAssembly, RefusesARobotControllerAtAnotherPeriod) {
  struct Case {
    std::uint32_t receive_multiplier;
    std::uint32_t krc_period_ms;
    fri::PeriodCheck expected;
    const char* robot_period;
  };
  for (const Case& c : {Case{2, 0, fri::PeriodCheck::kIiwaDisagrees, "runs at 2 ms (sendPeriod 1 ms x receiveMultiplier 2)"},
                        Case{1, 2, fri::PeriodCheck::kLwrDisagrees, "runs at 2 ms (desiredMsrSampleTime"}}) {
    FriAssemblyOptions options;
    options.period_ms = 1;
    options.sunrise_receive_multiplier = c.receive_multiplier;
    options.krc_period_ms = c.krc_period_ms;
    options.max_sample_age_ns = kTolerantAgeNs;
    FriAssembly run(options);
    const char* reason = "";
    ASSERT_TRUE(run.start(reason)) << reason;
    int steps = 0;
    while (run.step() && steps < 5'000) ++steps;  // a few ms: the first messages tell the periods
    run.finish();
    EXPECT_LT(steps, 5'000) << "never refused";
    EXPECT_EQ(run.period_check(), c.expected) << fri::to_string(run.period_check());
    EXPECT_EQ(run.controller().report().cycles, 0u) << "the controller ran";
    EXPECT_EQ(run.sunrise_report().active_replies, 0u);
    EXPECT_EQ(run.krc_report().command_replies, 0u);
    const std::string refusal = run.period_refusal();
    EXPECT_NE(refusal.find("configured for a period of 1 ms"), std::string::npos) << refusal;
    EXPECT_NE(refusal.find(c.robot_period), std::string::npos) << refusal;
    EXPECT_STRNE(fri::to_string(c.expected), "?");
  }
}

}  // namespace
}  // namespace concerto::test
