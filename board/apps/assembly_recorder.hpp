// What a run of the dual-arm assembly measured, cycle by cycle and in summary: the state
// changes, the pushes' effect on the iiwa's pre-pick, the synchronization error, the
// distance between the arms, the controller's timing. Fed from the controller's report
// after each cycle, whatever drives the cell (the in-process simulation or the FRI link).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cell/dual_arm_cell.hpp"
#include "sim/human_push.hpp"

namespace concerto::board {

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

// Quantiles of a per-cycle value in memory fixed at construction, whatever the number of
// cycles: a histogram of `bins` bins, bin k holding the values that round to k / per_unit
// (so a quantile is exact to half a bin, 0.5 / per_unit), the last bin open above; the
// count and the largest value are exact. add() is O(1) and does not allocate.
class BinnedDistribution {
 public:
  BinnedDistribution(double per_unit, std::size_t bins);  // not RT: allocates the bins

  // Values at or below 0 count in bin 0; NaN and values from (bins - 1.5) / per_unit up in
  // the open last bin.
  void add(double value) noexcept;
  // The value of rank floor(p n) among the n added (0-based, as in the sorted sample; p in
  // [0, 1]), to the nearest 1 / per_unit; +infinity when it lies in the open last bin; 0
  // when nothing was added.
  [[nodiscard]] double quantile(double p) const noexcept;
  [[nodiscard]] double max() const noexcept { return max_; }  // 0 when nothing was added
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  // Values below this are resolved to 0.5 / per_unit; the open bin starts here.
  [[nodiscard]] double resolved_below() const noexcept {
    return (static_cast<double>(counts_.size()) - 1.5) / per_unit_;
  }

 private:
  double per_unit_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

// What the run measured.
struct AssemblySummary {
  static constexpr int kMaxPhases = 24;
  std::array<std::array<PhaseRecord, kMaxPhases>, 2> phases{};
  std::array<int, 2> phase_count{};
  std::array<bool, 2> finished{};            // reached "finished"
  std::array<double, 2> finish_time{};       // s
  std::array<bool, 2> released{};            // the gripper let go of the rotor
  std::array<bool, 2> inserted{};            // the rotor released at the depth reached
  std::array<double, 2> insertion_depth{};   // m below the bore's entry at the release
  std::array<double, 2> peak_insertion_force{};  // N, contact force during guarded approach and insertion (truth)
  double min_distance = 1e9;                 // m, over the run after the start
  double max_sync_error = 0.0;               // while coupled
  double max_sync_error_after_1s = 0.0;      // while coupled, from 1 s after the slave started
  double sync_start = -1.0;                  // s, the coupling's first cycle (< 0: it never became active)
  double sync_end = -1.0;                    // s, its last cycle so far
  double sync_below_002 = -1.0;              // s after sync_start when the error was last >= 0.02 (0 if never)
  bool sync_settled = false;                 // the error below 0.02 at the coupling's last cycle
  // The iiwa's pre-pick under the pushes: its progress at each window's start and end, and
  // the nominal advance over the window (cruise rate of its profile times the duration).
  // Each is set when the run reached that point (a short run may end before).
  std::array<bool, 2> push_began{};          // the window's start was reached in the pre-pick
  std::array<bool, 2> push_ended{};          // its end too
  std::array<bool, 2> resume_measured{};     // and 1.5 s after its end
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
  // Over the started cycles. The quantiles come from BinnedDistribution: the iterations
  // exact (one bin per count, to kIterationBins - 2), the compute time to the nearest
  // kComputeResolutionUs below kComputeResolvedBelowUs (+infinity above it: more than the
  // 1 ms cycle); the maxima exact.
  static constexpr std::size_t kIterationBins = 4097;
  static constexpr double kComputeResolutionUs = 0.1;
  static constexpr std::size_t kComputeBins = 10'001;
  static constexpr double kComputeResolvedBelowUs = (kComputeBins - 1.5) * kComputeResolutionUs;  // 999.95 us
  int iterations_median = 0;
  int iterations_max = 0;
  double compute_median_us = 0.0;
  double compute_p99_us = 0.0;
  double compute_max_us = 0.0;
};

// The scenario's person: two 25 N pushes against the iiwa's pre-pick motion, 3.4-6.2 s and
// 10.7-12.3 s after it began, ramped over 0.2 s.
[[nodiscard]] inline PushProfile<2> pre_pick_pushes() noexcept {
  PushProfile<2> push;
  push.windows = {{{3.4, 6.2}, {10.7, 12.3}}};
  push.magnitude = 25.0;
  push.ramp = 0.2;
  push.direction = (cell::iiwa_task().approach - cell::iiwa_task().grasp).normalized();
  return push;
}

class AssemblyRecorder {
 public:
  // push: the person's schedule, relative to the iiwa's entry into its pre-pick (its
  // windows are where the summary looks, pushed or not); dt (s): the cycle. Its memory is
  // fixed here, whatever the number of cycles recorded (record() does not allocate).
  AssemblyRecorder(const PushProfile<2>& push, double dt);  // not RT

  // After the controller's cycle at time t (s): q the measured positions (rad, iiwa 0-6,
  // LWR4 7-13), push the magnitude of the person's force on the iiwa now (N), push_clock
  // the person's schedule time now (s since its origin, < 0 before it began), on which the
  // windows are: in the in-process simulation the controller's time since the pre-pick's
  // entry; over FRI the simulated Sunrise's messages since the person began, which do not
  // wait for a client that missed some (so the windows stay on the real push).
  void record(const cell::Controller& controller, double t, const std::array<double, 14>& q, double push,
              double push_clock) noexcept;
  // The rotor of an arm was released at this depth (m below the bore's entry).
  void released(int arm, double depth) noexcept;
  // The largest contact force between a rotor and its bore so far (N, truth).
  void contact(int arm, double force) noexcept;

  [[nodiscard]] const TraceRecord& last() const noexcept { return record_; }
  // s, when the iiwa entered its pre-pick; < 0 before.
  [[nodiscard]] double pre_pick_entered() const noexcept { return pre_pick_entered_; }
  [[nodiscard]] bool both_finished() const noexcept { return summary_.finished[0] && summary_.finished[1]; }
  [[nodiscard]] AssemblySummary summary(const cell::Controller& controller) const;

 private:
  PushProfile<2> push_;
  double dt_;
  double pre_pick_entered_ = -1.0;
  double last_push_clock_ = -1.0;  // s, push_clock at the last record()
  TraceRecord record_;
  AssemblySummary summary_;
  BinnedDistribution compute_us_{1.0 / AssemblySummary::kComputeResolutionUs, AssemblySummary::kComputeBins};
  BinnedDistribution iterations_{1.0, AssemblySummary::kIterationBins};
};

}  // namespace concerto::board
