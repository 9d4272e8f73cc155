// The dual-arm compressor assembly in simulation: the cell's controller against simulated
// servos, grippers, wrench sensors, a person pushing the iiwa and the housings' bores, at
// 1 kHz simulated time. Shared by the demo, its integration test and the latency tool.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cell/dual_arm_cell.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "sim/gripper.hpp"
#include "sim/human_push.hpp"
#include "sim/insertion_contact.hpp"
#include "sim/joint_servo.hpp"
#include "sim/wrench_sensor.hpp"

namespace concerto::board {

struct AssemblyOptions {
  double duration = 120.0;     // s of simulated time at most (the run ends earlier when both arms finished)
  bool disturbance = true;     // the two 25 N pushes on the iiwa during its pre-pick
  std::uint64_t seed = 1;      // of the sensors' noise
  double compute_budget_ns = 1e6;  // the controller's overrun budget: the 1 ms period
};

// One cycle of the run, for the CSV trace (trivially copyable: it travels through a ring).
struct TraceRecord {
  double t = 0.0;                           // s
  std::array<std::int8_t, 2> state{};       // active state index per arm (iiwa, LWR4)
  std::array<double, 2> progress{};         // the active state's progress s per arm
  double scaling = 0.0;                     // w of the iiwa's pre-pick weight scaling
  double motion_task_weight = 0.0;          // the pre-pick motion's scaled task weight (1 - w) w_t
  double motion_progress_weight = 0.0;      // its scaled progress weight (1 - w) w_p
  double admittance_weight = 0.0;           // the admittance's scaled weight w w_t
  double iiwa_force = 0.0;                  // |F| measured at the iiwa's flange after the tare, N
  double lwr_force = 0.0;                   // the same at the LWR4's, N
  double push = 0.0;                        // |F| of the person's push, N (truth)
  double min_distance = 0.0;                // between the arms' capsules, m
  double sync_error = 0.0;                  // |s_slave - s_master| while the coupling is active, else 0
  bool coupled = false;
  std::array<double, 14> q{};               // measured, rad (iiwa 0-6, LWR4 7-13)
  std::array<double, 14> q_cmd{};           // commanded, rad
  int qp_iterations = 0;
  double compute_us = 0.0;
  std::uint8_t status = 0;                  // control::CycleStatus
};

struct PhaseRecord {
  int state = -1;
  double start = 0.0;          // s
  double end = -1.0;           // s, -1 while active
  double nominal = 0.0;        // s: the motion's profile duration (Cartesian motions), else 0
};

// What the run measured.
struct AssemblySummary {
  static constexpr int kMaxPhases = 24;
  std::array<std::array<PhaseRecord, kMaxPhases>, 2> phases{};
  std::array<int, 2> phase_count{};
  std::array<bool, 2> finished{};            // reached "finished"
  std::array<double, 2> finish_time{};       // s
  std::array<bool, 2> inserted{};            // the rotor released at the depth reached
  std::array<double, 2> insertion_depth{};   // m below the bore's entry at the release
  std::array<double, 2> peak_insertion_force{};  // N, contact force during guarded approach and insertion (truth)
  double min_distance = 1e9;                 // m, over the run after the start
  double max_sync_error = 0.0;               // while coupled
  double max_sync_error_after_1s = 0.0;      // while coupled, from 1 s after the slave started
  double sync_start = -1.0;                  // s, the coupling's first cycle
  double sync_below_002 = -1.0;              // s after sync_start when the error was last >= 0.02 (0 if never)
  // The iiwa's pre-pick under the pushes: its progress at each window's start and end, and
  // the nominal advance over the window (cruise rate of its profile times the duration).
  std::array<double, 2> push_s_start{};
  std::array<double, 2> push_s_nominal_start{};  // the profile's s at each window's start (undisturbed)
  std::array<double, 2> push_s_end{};
  std::array<double, 2> push_nominal_advance{};
  std::array<double, 2> resume_rate{};       // its progress rate 1.5 s after each push ended, 1/s
  double pre_pick_cruise_rate = 0.0;          // 1/s
  double iiwa_nominal_total = 0.0;            // s: profile durations + gripper times + guarded and insertion at nominal speed
  std::uint64_t cycles = 0;
  std::uint64_t fallbacks = 0;
  std::uint64_t overruns = 0;
  std::uint64_t safe_stop_cycles = 0;
  std::uint32_t faults_seen = 0;              // FaultBit union over the run
  int iterations_median = 0;
  int iterations_max = 0;
  double compute_median_us = 0.0;
  double compute_p99_us = 0.0;
  double compute_max_us = 0.0;
};

class AssemblySimulation {
 public:
  static constexpr double kDt = 0.001;  // s
  static constexpr double kServoTimeConstant = 0.005;  // s
  static constexpr double kRotorWeight = 0.15 * 9.81;  // N
  static constexpr double kPushMagnitude = 25.0;       // N

  explicit AssemblySimulation(const AssemblyOptions& options);  // not RT: allocates the controller

  // One cycle: sensors, the controller, servos, grippers, contacts. False once the run is
  // over (both arms finished, a latched fault for 1 s, or the duration reached).
  bool step() noexcept;

  [[nodiscard]] const TraceRecord& record() const noexcept { return record_; }
  [[nodiscard]] const cell::Controller& controller() const noexcept { return *controller_; }
  [[nodiscard]] cell::Controller& controller() noexcept { return *controller_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] std::uint64_t cycle() const noexcept { return cycle_; }
  // Each region's transitions of the last cycle (bit per arm).
  [[nodiscard]] std::uint64_t transitions() const noexcept { return controller_->report().transitions; }
  // The summary so far (statistics over the cycles run).
  [[nodiscard]] AssemblySummary summary() const;  // not RT: sorts copies of the timings

 private:
  struct Arm {
    JointServo<7> servo;
    ChainKinematics<7> truth;  // the simulated world's kinematics of this arm
    WrenchSensor sensor;
    WrenchTare tare{100};      // 100 ms of resting readings
    Gripper gripper{0.3};
    InsertionContact bore;
    Eigen::Vector3d rotor_tip;  // where the rotor's tip is while it is not held (m, base)
    bool holding = false;
    bool released_in_bore = false;
    double previous_tip_z = 0.0;
    Eigen::Vector3d contact = Eigen::Vector3d::Zero();  // force of the bore on the rotor, N, base
  };

  template <int kArm>
  void sense(Arm& arm, std::int64_t now_ns) noexcept;
  template <int kArm>
  void actuate(Arm& arm) noexcept;
  void record_cycle() noexcept;
  [[nodiscard]] Eigen::Vector3d tip_of(const Arm& arm) const noexcept;

  AssemblyOptions options_;
  std::unique_ptr<cell::Controller> controller_;
  cell::CellIo io_;
  std::array<Arm, 2> arms_;
  PushProfile<2> push_;
  double pre_pick_entered_ = -1.0;  // s, when the iiwa entered its pre-pick
  double t_ = 0.0;
  std::uint64_t cycle_ = 0;
  double fault_since_ = -1.0;
  TraceRecord record_;
  AssemblySummary summary_;
  std::vector<double> compute_us_;  // reserved at construction for the whole run
  std::vector<int> iterations_;
};

}  // namespace concerto::board
