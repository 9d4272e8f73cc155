#include "apps/assembly_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace concerto::board {
namespace {

using cell::kIiwaArm;
using cell::kLwrArm;

template <class Region>
double active_progress(const Region& region) {
  double s = 0.0;
  (void)region.visit_active([&](const auto& skill) {
    s = skill.progress();
    return true;
  });
  return s;
}

// The profile duration of the active state when it is a Cartesian motion (directly or as
// the primary of a weight scaling), else 0.
template <class Region>
double active_nominal_duration(const Region& region) {
  double d = 0.0;
  (void)region.visit_active([&](const auto& skill) {
    if constexpr (requires { skill.profile().duration(); })
      d = skill.profile().duration();
    else if constexpr (requires { skill.first.profile().duration(); })
      d = skill.first.profile().duration();
    return true;
  });
  return d;
}

}  // namespace

BinnedDistribution::BinnedDistribution(double per_unit, std::size_t bins) : per_unit_(per_unit), counts_(std::max<std::size_t>(bins, 2), 0) {}

void BinnedDistribution::add(double value) noexcept {
  const std::size_t open = counts_.size() - 1;
  const double scaled = value * per_unit_;
  std::size_t bin = open;  // NaN and the values above the resolved range
  if (scaled <= 0.0)
    bin = 0;
  else if (scaled < static_cast<double>(open) - 0.5)
    bin = static_cast<std::size_t>(scaled + 0.5);  // to the nearest, within [0, open)
  ++counts_[bin];
  if (count_ == 0 || value > max_) max_ = value;
  ++count_;
}

double BinnedDistribution::quantile(double p) const noexcept {
  if (count_ == 0) return 0.0;
  // The rank the sorted sample would be read at: floor(p n), at most n - 1.
  const double n = static_cast<double>(count_);
  const std::uint64_t rank = p <= 0.0 ? 0 : p >= 1.0 ? count_ - 1 : std::min(count_ - 1, static_cast<std::uint64_t>(std::floor(p * n)));
  std::uint64_t below = 0;
  for (std::size_t bin = 0; bin + 1 < counts_.size(); ++bin) {
    below += counts_[bin];
    if (below > rank) return static_cast<double>(bin) / per_unit_;
  }
  return std::numeric_limits<double>::infinity();
}

AssemblyRecorder::AssemblyRecorder(const PushProfile<2>& push, double dt) : push_(push), dt_(dt) {}

void AssemblyRecorder::released(int arm, double depth) noexcept {
  summary_.released[static_cast<std::size_t>(arm)] = true;
  summary_.insertion_depth[static_cast<std::size_t>(arm)] = depth;
  summary_.inserted[static_cast<std::size_t>(arm)] = depth > 0.0;
}

void AssemblyRecorder::contact(int arm, double force) noexcept {
  double& peak = summary_.peak_insertion_force[static_cast<std::size_t>(arm)];
  peak = std::max(peak, force);
}

void AssemblyRecorder::record(const cell::Controller& controller, double t, const std::array<double, 14>& q,
                              double push, double push_clock) noexcept {
  const auto& report = controller.report();
  const cell::Machine& m = controller.machine();
  const auto& iiwa_region = m.region<kIiwaArm>();
  const auto& lwr_region = m.region<kLwrArm>();
  TraceRecord& r = record_;
  r.t = t;
  r.state = {static_cast<std::int8_t>(iiwa_region.active()), static_cast<std::int8_t>(lwr_region.active())};
  r.progress = {active_progress(iiwa_region), active_progress(lwr_region)};
  const cell::IiwaPrePick& pre_pick = iiwa_region.skill<cell::PrePick>();
  const bool in_pre_pick = iiwa_region.is_active<cell::PrePick>();
  r.scaling = in_pre_pick ? pre_pick.w : 0.0;
  const double factor = iiwa_region.factors.task;
  r.motion_task_weight = in_pre_pick ? (1.0 - pre_pick.w) * pre_pick.first.weights.task * factor : 0.0;
  r.motion_progress_weight = in_pre_pick ? (1.0 - pre_pick.w) * pre_pick.first.weights.progress * factor : 0.0;
  r.admittance_weight = in_pre_pick ? pre_pick.w * pre_pick.second.weights.task * factor : 0.0;
  r.iiwa_force = controller.robot_control_state<kIiwaArm>().raw_wrench.force.norm();
  r.lwr_force = controller.robot_control_state<kLwrArm>().raw_wrench.force.norm();
  r.push = push;
  r.min_distance = m.always<0>().minimum_distance();
  r.coupled = m.coupling_active(0);
  const double master = lwr_region.skill<cell::PrePick>().progress();
  const double slave = iiwa_region.skill<cell::PreInsert>().progress();
  r.sync_error = r.coupled ? std::abs(slave - master) : 0.0;
  r.q = q;
  for (int j = 0; j < 7; ++j) {
    r.q_cmd[static_cast<std::size_t>(j)] = controller.robot_output<kIiwaArm>().command.position[static_cast<std::size_t>(j)];
    r.q_cmd[static_cast<std::size_t>(7 + j)] = controller.robot_output<kLwrArm>().command.position[static_cast<std::size_t>(j)];
  }
  r.qp_iterations = report.qp_iterations;
  r.compute_us = report.compute_ns * 1e-3;
  r.status = static_cast<std::uint8_t>(report.status);

  AssemblySummary& s = summary_;
  s.faults_seen |= report.faults;
  if (report.status == control::CycleStatus::kNotStarted) return;
  ++s.cycles;
  s.fallbacks = report.fallbacks;
  s.overruns = report.overruns;
  if (report.status == control::CycleStatus::kSafeStop) ++s.safe_stop_cycles;
  compute_us_.add(r.compute_us);
  iterations_.add(r.qp_iterations);
  s.min_distance = std::min(s.min_distance, r.min_distance);

  // Phases: the first started cycle enters the initial states; then every transition.
  const std::array<int, 2> states{iiwa_region.active(), lwr_region.active()};
  const std::array<double, 2> nominal{active_nominal_duration(iiwa_region), active_nominal_duration(lwr_region)};
  for (std::size_t a = 0; a < 2; ++a) {
    int& count = s.phase_count[a];
    const bool changed = (report.transitions >> a) & 1u;
    if (count == 0 || changed) {
      if (count > 0) s.phases[a][static_cast<std::size_t>(count - 1)].end = t;
      if (count < AssemblySummary::kMaxPhases) s.phases[a][static_cast<std::size_t>(count++)] = {states[a], t, -1.0, nominal[a]};
      if (states[a] == cell::IiwaRegion::index_of<cell::Finished> && !s.finished[a]) {
        s.finished[a] = true;
        s.finish_time[a] = t;
      }
    }
  }
  if (in_pre_pick && pre_pick_entered_ < 0.0) {
    pre_pick_entered_ = t;
    s.pre_pick_cruise_rate = pre_pick.first.profile().chidot_limit();
  }
  // The pushes: progress at each window's edges on the person's clock (the first cycle
  // within half a cycle of the edge or past it, so that a clock which does not tick with the
  // cycles misses no edge), and its rate 1.5 s after each one.
  if (pre_pick_entered_ >= 0.0 && in_pre_pick && push_clock >= 0.0) {
    const auto crossed = [&](double edge) {
      return last_push_clock_ < edge - 0.5 * dt_ && push_clock >= edge - 0.5 * dt_;
    };
    for (std::size_t w = 0; w < 2; ++w) {
      const PushWindow& window = push_.windows[w];
      if (crossed(window.start)) {
        s.push_began[w] = true;
        s.push_s_start[w] = pre_pick.progress();
        s.push_s_nominal_start[w] = pre_pick.first.profile().chi(t - pre_pick_entered_);  // the motion's own time
      }
      if (crossed(window.end)) {
        s.push_ended[w] = true;
        s.push_s_end[w] = pre_pick.progress();
        s.push_nominal_advance[w] = s.pre_pick_cruise_rate * (window.end - window.start);
      }
      if (crossed(window.end + 1.5)) {
        s.resume_measured[w] = true;
        s.resume_rate[w] = pre_pick.progress_rate();
      }
    }
  }
  last_push_clock_ = push_clock;
  // Synchronization.
  if (r.coupled) {
    if (s.sync_start < 0.0) s.sync_start = t;
    s.sync_end = t;
    s.sync_settled = r.sync_error < 0.02;
    s.max_sync_error = std::max(s.max_sync_error, r.sync_error);
    if (t - s.sync_start >= 1.0) s.max_sync_error_after_1s = std::max(s.max_sync_error_after_1s, r.sync_error);
    if (r.sync_error >= 0.02) s.sync_below_002 = t - s.sync_start;
    else if (s.sync_below_002 < 0.0) s.sync_below_002 = 0.0;
  }
}

AssemblySummary AssemblyRecorder::summary(const cell::Controller& controller) const {
  AssemblySummary s = summary_;
  s.compute_median_us = compute_us_.quantile(0.5);
  s.compute_p99_us = compute_us_.quantile(0.99);
  s.compute_max_us = compute_us_.max();
  // Iterations are counts: exact below the open bin, which no cycle of the cell reaches (its
  // two levels at QpSettings' default cap of 1,000 each: 2,000 at most); the median reads as
  // the open bin's start should one ever lie there.
  const double iterations_median = iterations_.quantile(0.5);
  s.iterations_median = static_cast<int>(std::min(iterations_median, static_cast<double>(AssemblySummary::kIterationBins - 1)));
  s.iterations_max = static_cast<int>(iterations_.max());
  // The iiwa's nominal time: its motions' profiles, the two gripper strokes, the guarded
  // approach's 5 cm at its speed and the insertion's depth at its nominal speed.
  double nominal = 0.0;
  for (int k = 0; k < s.phase_count[kIiwaArm]; ++k) nominal += s.phases[kIiwaArm][static_cast<std::size_t>(k)].nominal;
  const auto& region = controller.machine().region<kIiwaArm>();
  const auto& guarded = region.skill<cell::GuardedApproach>().parameters;
  const auto& insert = region.skill<cell::Insert>().parameters;
  s.iiwa_nominal_total = nominal + 2 * 0.3 + guarded.expected_distance / guarded.speed + insert.depth / insert.nominal_speed;
  return s;
}

}  // namespace concerto::board
