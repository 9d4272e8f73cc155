// The dual-arm compressor assembly over KUKA FRI (concerto-demo --port fri): the same cell
// and controller as the in-process simulation, but each arm behind its own simulated robot
// controller on loopback UDP (a Sunrise controller for the iiwa, a KRC for the LWR4), the
// control cycle clocked by the iiwa's packets (or a local timer) through fri::DualArmLink,
// in real time. The simulated world of each arm (servo, gripper, rotor, bore, the person's
// pushes on the iiwa) runs in its controller's thread: what the arm feels reaches the
// client only as the controller reports it, external joint torques for the iiwa (turned
// into a flange wrench by FlangeWrenchEstimator) and the KRC's wrench estimate for the LWR4.
// The grippers are on the controllers' digital I/O, through FRI as well (cell/gripper_signals.hpp):
// the iiwa's as boolean IOs of its FRI IO configuration, the LWR4's as KRL flags.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "apps/assembly_recorder.hpp"
#include "cell/dual_arm_cell.hpp"
#include "cell/gripper_signals.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/sensing/flange_wrench_estimator.hpp"
#include "sim/assembly_arm.hpp"
#include "fri/dual_arm_link.hpp"
#include "fri/sim/simulated_krc.hpp"
#include "fri/sim/simulated_sunrise.hpp"

namespace concerto::board {

struct FriAssemblyOptions {
  double duration = 120.0;         // s of cycles at most (the run ends earlier when both arms finished)
  bool disturbance = true;         // the person's two pushes on the iiwa during its pre-pick
  std::uint64_t seed = 1;          // of the simulated torque and wrench noise
  // The cell's period (the controller's dt, the local timer's), and the simulated
  // controllers' send period. The robot controllers must run at it (checked against what
  // their messages tell before anything is commanded: period_check()).
  std::uint32_t period_ms = 1;
  fri::CycleClock clock = fri::CycleClock::kIiwaPackets;
  // ns, the controller's age check (the LWR4's latest sample); 0: three periods.
  std::int64_t max_sample_age_ns = 0;
  // ns of silence after which either session declares its robot controller lost (and the
  // link releases its pin: fri::iiwa / lwr4::SessionConfig::lost_after_ns); 0: three periods.
  std::int64_t lost_after_ns = 0;
  // ns of cycles over the period's compute budget in a row that latch a fault (3 periods at 1 kHz).
  std::int64_t max_overrun_time_ns = 3'000'000;
  // The simulated controllers' periods where they are to differ from period_ms (0: period_ms),
  // as a misconfigured robot controller would: the Sunrise's sendPeriod (ms) and
  // receiveMultiplier, the KRC's desiredMsrSampleTime = desiredCmdSampleTime (ms).
  std::uint32_t sunrise_send_period_ms = 0;
  std::uint32_t sunrise_receive_multiplier = 1;
  std::uint32_t krc_period_ms = 0;
  fri::NetworkFaults iiwa_faults;              // on the Sunrise -> client path
  fri::lwr4::SimulatedKrcFaults lwr_faults;    // on the KRC -> client path
  // Real robot controllers instead of the simulated ones: both addresses set (dotted IPv4;
  // datagrams from any other address are dropped). The client binds bind_address on the
  // FRI ports (0: an ephemeral port, for tests). The grippers then need the IO of
  // cell/gripper_signals.hpp on both controllers.
  const char* iiwa_controller = nullptr;
  const char* lwr_controller = nullptr;
  const char* bind_address = "0.0.0.0";
  std::uint16_t iiwa_port = fri::iiwa::kDefaultPort;
  std::uint16_t lwr_port = fri::lwr4::kDefaultPort;

  [[nodiscard]] bool real_controllers() const noexcept { return iiwa_controller != nullptr && lwr_controller != nullptr; }
};

// What each arm's world publishes for the run's record (truth the client cannot measure).
struct ArmWorldTruth {
  std::atomic<double> peak_contact{0.0};     // N, rotor on bore
  std::atomic<double> release_depth{0.0};    // m below the bore's entry at the last release
  std::atomic<std::uint32_t> releases{0};
  std::atomic<double> push{0.0};             // N, the person's force on the arm now
  std::atomic<double> push_clock{-1.0};      // s, the person's schedule time now (< 0 before it began)
};

// One arm's world behind its simulated controller (runs in that controller's thread).
class FriArmWorld final : public fri::SimulatedArm {
 public:
  enum class Reports : std::uint8_t { kExternalTorques, kTcpWrench };  // iiwa (Sunrise), LWR4 (KRC)

  // arm: the simulated arm, placed and tooled (AssemblyArm's constructor).
  FriArmWorld(const AssemblyArm& arm, Reports reports, std::uint64_t seed, ArmWorldTruth& truth);

  // The person pushes (pre_pick_pushes()) from when `started` is first seen set: the client
  // raises it when the iiwa enters its pre-pick, as the person sees the arm move off.
  void add_person(const std::atomic<bool>* started) noexcept { person_started_ = started; }

  // outputs: the gripper's close level at cell::kGripperCloseBit; the sample's inputs: its
  // end switches at kGripperClosedBit and kGripperOpenedBit.
  void step(const fri::SimulatedJointArray& commanded, std::uint16_t outputs, double dt,
            fri::SimulatedArmSample& sample) noexcept override;

 private:
  AssemblyArm arm_;
  Reports reports_;
  ArmWorldTruth& truth_;
  GripperPort port_;
  bool close_level_ = false;
  const std::atomic<bool>* person_started_ = nullptr;
  PushProfile<2> push_ = pre_pick_pushes();
  double t_ = 0.0;               // s, the world's time (the controller's messages x period)
  double push_origin_ = -1.0;    // s, when the person started
  std::uint64_t rng_state_;
  // The robot's own model error in its external torques (N m, removed by the client's
  // tare) and the noise on them (N m) or on the KRC's wrench (N, N m).
  std::array<double, 7> torque_bias_{};
  double torque_sigma_ = 0.1;
  double force_sigma_ = 0.5;
  double moment_sigma_ = 0.02;
  [[nodiscard]] double gaussian() noexcept;
};

// Whether a robot takes this cycle's command (RobotChannel::accepts_commands; held where it
// stands otherwise, and restarted from rest): its controller executes commands now (the
// session's accepts_commands(): the iiwa in COMMANDING_ACTIVE with safety NORMAL and every
// drive ACTIVE, the LWR4 in command mode with every drive powered) and this cycle's reply
// reaches it in time (the iiwa's packet clocked the cycle, not the fallback timer; neither
// overdue).
[[nodiscard]] inline bool iiwa_takes_commands(const fri::iiwa::Session& session, const fri::CycleTick& tick) noexcept {
  return session.accepts_commands() && !tick.timer_driven && !tick.iiwa_overdue;
}
[[nodiscard]] inline bool lwr_takes_commands(const fri::lwr4::Session& session, const fri::CycleTick& tick) noexcept {
  return session.accepts_commands() && !tick.lwr_overdue;
}

class FriAssembly {
 public:
  explicit FriAssembly(const FriAssemblyOptions& options);  // not RT
  ~FriAssembly();
  FriAssembly(const FriAssembly&) = delete;
  FriAssembly& operator=(const FriAssembly&) = delete;

  // Opens the client's endpoints and, unless options.real_controllers(), both simulated
  // controllers on 127.0.0.1 and their threads. False with a reason (a static string)
  // when something would not open.
  [[nodiscard]] bool start(const char*& reason);  // not RT

  // One cycle: waits for the clock, senses both arms, runs the controller, sends both
  // commands. False once the run is over (both arms finished, a latched fault for 1 s, the
  // duration reached, or the link failed).
  bool step() noexcept;

  // Ends both controllers' walks (Sunrise to IDLE, the KRC to monitor mode), answers them
  // until their threads end, and joins them (not RT).
  void finish();

  [[nodiscard]] const TraceRecord& record() const noexcept { return recorder_.last(); }
  [[nodiscard]] const cell::Controller& controller() const noexcept { return *controller_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  // CLOCK_MONOTONIC of the last cycle (ns).
  [[nodiscard]] std::int64_t last_cycle_ns() const noexcept { return last_cycle_ns_; }
  [[nodiscard]] std::uint64_t cycle() const noexcept { return cycle_; }
  [[nodiscard]] std::uint64_t transitions() const noexcept { return controller_->report().transitions; }
  [[nodiscard]] AssemblySummary summary() const { return recorder_.summary(*controller_); }  // not RT
  [[nodiscard]] const AssemblyRecorder& recorder() const noexcept { return recorder_; }
  [[nodiscard]] const fri::DualArmLink& link() const noexcept { return *link_; }
  // The link's counters over the run: as finish() found them (its own wind-down excluded).
  [[nodiscard]] const fri::DualArmLinkCounters& run_counters() const noexcept {
    return finished_ ? run_counters_ : link_->counters();
  }
  [[nodiscard]] fri::DualArmLinkStatus link_status() const noexcept { return link_status_; }
  // The robot controllers' periods against options.period_ms at the last cycle: the run
  // ends, nothing commanded, at the first cycle they disagree (kNotYetKnown: not commanded yet).
  [[nodiscard]] fri::PeriodCheck period_check() const noexcept { return period_check_; }
  // Both periods named when period_check() disagrees, else empty (not RT).
  [[nodiscard]] std::string period_refusal() const;
  // Valid after finish().
  [[nodiscard]] const fri::SimulatedSunriseReport& sunrise_report() const noexcept { return sunrise_report_; }
  [[nodiscard]] const fri::lwr4::SimulatedKrcReport& krc_report() const noexcept { return krc_report_; }
  // The iiwa's flange wrench estimate of the last cycle (flange coordinates).
  [[nodiscard]] const Wrench& iiwa_wrench() const noexcept { return controller_->robot<cell::kIiwaArm>().wrench; }
  // The person's force on the iiwa (truth, N) at the last cycle.
  [[nodiscard]] double push_truth() const noexcept { return truth_[cell::kIiwaArm].push.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t trace_drops() const noexcept { return trace_drops_; }
  // Cycles each arm was held (its controller not taking that cycle's command), and how
  // many times a hold began.
  [[nodiscard]] const std::array<std::uint64_t, 2>& held_cycles() const noexcept { return held_cycles_; }
  [[nodiscard]] const std::array<std::uint64_t, 2>& holds() const noexcept { return holds_; }
  void count_trace_drop() noexcept { ++trace_drops_; }

 private:
  void sense(const fri::CycleTick& tick) noexcept;
  void exchange_grippers_in() noexcept;
  void exchange_grippers_out() noexcept;

  FriAssemblyOptions options_;
  std::unique_ptr<cell::Controller> controller_;
  cell::CellIo io_;
  std::array<cell::GripperSignals, 2> gripper_signals_;
  std::array<ArmWorldTruth, 2> truth_;
  std::atomic<bool> pre_pick_started_{false};
  std::unique_ptr<FriArmWorld> iiwa_world_;
  std::unique_ptr<FriArmWorld> lwr_world_;
  std::unique_ptr<fri::SimulatedSunrise> sunrise_;
  std::unique_ptr<fri::lwr4::SimulatedKrc> krc_;
  std::unique_ptr<fri::DualArmLink> link_;
  std::thread sunrise_thread_;
  std::thread krc_thread_;
  std::atomic<bool> sunrise_done_{false};
  std::atomic<bool> krc_done_{false};
  fri::SimulatedSunriseReport sunrise_report_;
  fri::lwr4::SimulatedKrcReport krc_report_;
  fri::DualArmLinkStatus link_status_ = fri::DualArmLinkStatus::kOk;
  FlangeWrenchConfigStatus estimator_status_ = FlangeWrenchConfigStatus::kOk;  // start() refuses a bad one
  std::int64_t period_ns_;  // options_.period_ms: the controller's dt, which the robots' periods must equal
  fri::PeriodCheck period_check_ = fri::PeriodCheck::kNotYetKnown;
  std::array<std::uint32_t, 2> releases_seen_{};
  AssemblyRecorder recorder_;
  double t_ = 0.0;
  std::int64_t last_cycle_ns_ = 0;
  std::uint64_t cycle_ = 0;
  double fault_since_ = -1.0;
  std::uint64_t trace_drops_ = 0;
  std::array<std::uint64_t, 2> held_cycles_{};
  std::array<std::uint64_t, 2> holds_{};
  std::uint32_t held_before_ = 0;
  fri::DualArmLinkCounters run_counters_;
  bool finished_ = false;
};

}  // namespace concerto::board
