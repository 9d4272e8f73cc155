// The simulated cell around the dual-arm controller: what each cycle senses, how the
// simulated world answers the commands, and what the run measures.
#include "apps/assembly_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace concerto::board {
namespace {

using cell::kIiwaArm;
using cell::kLwrArm;
constexpr std::int64_t kPeriodNs = 1'000'000;
constexpr double kGraspReach = 0.01;  // m: the fingers close around the rotor when the tip is this near it

Eigen::Vector3d tool_tip(const Frame& flange) {
  return flange.origin + flange.rotation * Eigen::Vector3d(0.0, 0.0, cell::kToolLength);
}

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

double percentile(std::vector<double> v, double p) {  // not RT
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::floor(p * static_cast<double>(v.size()))));
  return v[k];
}

}  // namespace

AssemblySimulation::AssemblySimulation(const AssemblyOptions& options)
    : options_(options),
      arms_{Arm{JointServo<7>(cell::iiwa_home(), Eigen::Matrix<double, 7, 1>::Constant(1.4), kServoTimeConstant), {},
                WrenchSensor(options.seed * 2 + 1, (Vector6() << 0.8, -0.5, 1.1, 0.02, -0.03, 0.01).finished(), 0.5, 0.02),
                WrenchTare(100), Gripper(0.3), InsertionContact{}, Eigen::Vector3d::Zero()},
            Arm{JointServo<7>(cell::lwr_home(), Eigen::Matrix<double, 7, 1>::Constant(1.9), kServoTimeConstant), {},
                WrenchSensor(options.seed * 2 + 2, (Vector6() << -0.6, 0.9, -0.7, -0.01, 0.02, 0.03).finished(), 0.5, 0.02),
                WrenchTare(100), Gripper(0.3), InsertionContact{}, Eigen::Vector3d::Zero()}} {
  control::ControllerParameters parameters;
  parameters.cycle_time = kDt;
  parameters.compute_budget_ns = options.compute_budget_ns;
  // Simulated time: an overrun of the host's compute time moves no robot, so overruns are
  // counted here, never a fault (the latency tool measures them against real time).
  parameters.max_overruns_in_row = std::numeric_limits<int>::max();
  controller_ = std::make_unique<cell::Controller>(parameters, cell::make_machine());
  cell::configure(*controller_);
  (void)arms_[kIiwaArm].truth.configure(robots::kKukaIiwa14);
  (void)arms_[kLwrArm].truth.configure(cell::lwr4_in_world());
  const cell::ArmTask tasks[2] = {cell::iiwa_task(), cell::lwr_task()};
  for (int a = 0; a < 2; ++a) {
    Arm& arm = arms_[static_cast<std::size_t>(a)];
    arm.truth.update(arm.servo.position().data());
    arm.bore.entry = tasks[a].bore_entry;
    arm.rotor_tip = tasks[a].grasp - Eigen::Vector3d(0.0, 0.0, cell::kToolLength);  // the rotor waits under the grasp pose
    arm.previous_tip_z = tool_tip(arm.truth.flange()).z();
  }
  // The pushes act against the pre-pick's motion, 3.4-6.2 s and 10.7-12.3 s into it.
  push_.windows = {{{3.4, 6.2}, {10.7, 12.3}}};
  push_.magnitude = kPushMagnitude;
  push_.ramp = 0.2;
  push_.direction = (cell::iiwa_task().approach - cell::iiwa_task().grasp).normalized();
  const auto cycles = static_cast<std::size_t>(options.duration / kDt) + 16;
  compute_us_.reserve(cycles);
  iterations_.reserve(cycles);
}

Eigen::Vector3d AssemblySimulation::tip_of(const Arm& arm) const noexcept { return tool_tip(arm.truth.flange()); }

template <int kArm>
void AssemblySimulation::sense(Arm& arm, std::int64_t now_ns) noexcept {
  auto& channel = controller_->robot<kArm>();
  const auto& q = arm.servo.position();
  const auto& v = arm.servo.velocity();
  for (int j = 0; j < 7; ++j) {
    channel.measured.position[static_cast<std::size_t>(j)] = q[j];
    channel.measured.velocity[static_cast<std::size_t>(j)] = v[j];
  }
  channel.measured.fields = kJointPosition | kJointVelocity;
  channel.measured.valid = true;
  channel.measured.stamp_ns = now_ns;

  // The true wrench on the robot: the bore and the rotor's weight at the tool tip, the
  // person's push at the flange; base coordinates, then flange coordinates for the sensor.
  arm.truth.update(q.data());
  const Frame& flange = arm.truth.flange();
  const Eigen::Vector3d tip = tool_tip(flange);
  Eigen::Vector3d at_tip = Eigen::Vector3d::Zero();
  arm.contact.setZero();
  if (arm.holding) {
    const double downward_speed = (arm.previous_tip_z - tip.z()) / kDt;
    arm.contact = arm.bore.force(tip, downward_speed);
    at_tip = arm.contact + Eigen::Vector3d(0.0, 0.0, -kRotorWeight);
  }
  arm.previous_tip_z = tip.z();
  Eigen::Vector3d at_flange = Eigen::Vector3d::Zero();
  if (kArm == kIiwaArm && options_.disturbance && pre_pick_entered_ >= 0.0) at_flange = push_.force(t_ - pre_pick_entered_);
  const Eigen::Vector3d force = at_tip + at_flange;
  const Eigen::Vector3d torque = (tip - flange.origin).cross(at_tip);
  Vector6 truth;
  truth << flange.rotation.transpose() * force, flange.rotation.transpose() * torque;
  bool ready = false;
  const Vector6 tared = arm.tare.apply(arm.sensor.read(truth), ready);
  channel.wrench.force = tared.head<3>();
  channel.wrench.torque = tared.tail<3>();
  channel.wrench.valid = ready;
  channel.wrench.stamp_ns = now_ns;
  const int r = kArm;
  summary_.peak_insertion_force[static_cast<std::size_t>(r)] =
      std::max(summary_.peak_insertion_force[static_cast<std::size_t>(r)], arm.contact.norm());
}

template <int kArm>
void AssemblySimulation::actuate(Arm& arm) noexcept {
  const auto& command = controller_->robot<kArm>().command;
  Eigen::Matrix<double, 7, 1> target = arm.servo.position();
  if (command.mode == CommandMode::kPosition)
    for (int j = 0; j < 7; ++j) target[j] = command.position[static_cast<std::size_t>(j)];
  arm.servo.step(target, kDt);
  GripperPort& port = io_.grippers[static_cast<std::size_t>(kArm)];
  arm.gripper.step(port, kDt);
  const Eigen::Vector3d tip = tip_of(arm);
  if (arm.gripper.closed() && !arm.holding && !arm.released_in_bore && (tip - arm.rotor_tip).norm() < kGraspReach)
    arm.holding = true;
  if (arm.holding && !arm.gripper.closed()) {
    arm.holding = false;
    arm.rotor_tip = tip;
    arm.released_in_bore = arm.bore.depth(tip) > 0.0;
    summary_.insertion_depth[static_cast<std::size_t>(kArm)] = arm.bore.depth(tip);
    summary_.inserted[static_cast<std::size_t>(kArm)] = arm.released_in_bore;
  }
}

bool AssemblySimulation::step() noexcept {
  const auto now_ns = static_cast<std::int64_t>(cycle_) * kPeriodNs;
  sense<kIiwaArm>(arms_[kIiwaArm], now_ns);
  sense<kLwrArm>(arms_[kLwrArm], now_ns);
  controller_->update(now_ns, io_);
  actuate<kIiwaArm>(arms_[kIiwaArm]);
  actuate<kLwrArm>(arms_[kLwrArm]);
  record_cycle();
  ++cycle_;
  t_ = static_cast<double>(cycle_) * kDt;
  const auto& report = controller_->report();
  if (report.status == control::CycleStatus::kSafeStop) {
    if (fault_since_ < 0.0) fault_since_ = t_;
  } else {
    fault_since_ = -1.0;
  }
  const bool done = summary_.finished[0] && summary_.finished[1];
  const bool stuck = fault_since_ >= 0.0 && t_ - fault_since_ >= 1.0;
  return !done && !stuck && t_ < options_.duration;
}

void AssemblySimulation::record_cycle() noexcept {
  const auto& report = controller_->report();
  const cell::Machine& m = controller_->machine();
  const auto& iiwa_region = m.region<kIiwaArm>();
  const auto& lwr_region = m.region<kLwrArm>();
  TraceRecord& r = record_;
  r.t = t_;
  r.state = {static_cast<std::int8_t>(iiwa_region.active()), static_cast<std::int8_t>(lwr_region.active())};
  r.progress = {active_progress(iiwa_region), active_progress(lwr_region)};
  const cell::IiwaPrePick& pre_pick = iiwa_region.skill<cell::PrePick>();
  const bool in_pre_pick = iiwa_region.is_active<cell::PrePick>();
  r.scaling = in_pre_pick ? pre_pick.w : 0.0;
  const double factor = iiwa_region.factors.task;
  r.motion_task_weight = in_pre_pick ? (1.0 - pre_pick.w) * pre_pick.first.weights.task * factor : 0.0;
  r.motion_progress_weight = in_pre_pick ? (1.0 - pre_pick.w) * pre_pick.first.weights.progress * factor : 0.0;
  r.admittance_weight = in_pre_pick ? pre_pick.w * pre_pick.second.weights.task * factor : 0.0;
  r.iiwa_force = controller_->robot<kIiwaArm>().wrench.force.norm();
  r.lwr_force = controller_->robot<kLwrArm>().wrench.force.norm();
  r.push = options_.disturbance && pre_pick_entered_ >= 0.0 ? push_.force(t_ - pre_pick_entered_).norm() : 0.0;
  r.min_distance = m.always<0>().minimum_distance();
  r.coupled = m.coupling_active(0);
  const double master = lwr_region.skill<cell::PrePick>().progress();
  const double slave = iiwa_region.skill<cell::PreInsert>().progress();
  r.sync_error = r.coupled ? std::abs(slave - master) : 0.0;
  for (int j = 0; j < 7; ++j) {
    r.q[static_cast<std::size_t>(j)] = arms_[kIiwaArm].servo.position()[j];
    r.q[static_cast<std::size_t>(7 + j)] = arms_[kLwrArm].servo.position()[j];
    r.q_cmd[static_cast<std::size_t>(j)] = controller_->robot<kIiwaArm>().command.position[static_cast<std::size_t>(j)];
    r.q_cmd[static_cast<std::size_t>(7 + j)] = controller_->robot<kLwrArm>().command.position[static_cast<std::size_t>(j)];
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
  if (compute_us_.size() < compute_us_.capacity()) {
    compute_us_.push_back(r.compute_us);
    iterations_.push_back(r.qp_iterations);
  }
  s.min_distance = std::min(s.min_distance, r.min_distance);

  // Phases: the first started cycle enters the initial states; then every transition.
  const std::array<int, 2> states{iiwa_region.active(), lwr_region.active()};
  const std::array<double, 2> nominal{active_nominal_duration(iiwa_region), active_nominal_duration(lwr_region)};
  for (std::size_t a = 0; a < 2; ++a) {
    int& count = s.phase_count[a];
    const bool changed = (report.transitions >> a) & 1u;
    if (count == 0 || changed) {
      if (count > 0) s.phases[a][static_cast<std::size_t>(count - 1)].end = t_;
      if (count < AssemblySummary::kMaxPhases) s.phases[a][static_cast<std::size_t>(count++)] = {states[a], t_, -1.0, nominal[a]};
      if (states[a] == cell::IiwaRegion::index_of<cell::Finished> && !s.finished[a]) {
        s.finished[a] = true;
        s.finish_time[a] = t_;
      }
    }
  }
  if (in_pre_pick && pre_pick_entered_ < 0.0) {
    pre_pick_entered_ = t_;
    s.pre_pick_cruise_rate = pre_pick.first.profile().chidot_limit();
  }
  // The pushes: progress at each window's edges, and its rate 1.5 s after each one.
  if (pre_pick_entered_ >= 0.0 && in_pre_pick) {
    const double rel = t_ - pre_pick_entered_;
    for (std::size_t w = 0; w < 2; ++w) {
      const PushWindow& window = push_.windows[w];
      if (std::abs(rel - window.start) < 0.5 * kDt) {
        s.push_s_start[w] = pre_pick.progress();
        s.push_s_nominal_start[w] = pre_pick.first.profile().chi(rel);
      }
      if (std::abs(rel - window.end) < 0.5 * kDt) {
        s.push_s_end[w] = pre_pick.progress();
        s.push_nominal_advance[w] = s.pre_pick_cruise_rate * (window.end - window.start);
      }
      if (std::abs(rel - window.end - 1.5) < 0.5 * kDt) s.resume_rate[w] = pre_pick.progress_rate();
    }
  }
  // Synchronization.
  if (r.coupled) {
    if (s.sync_start < 0.0) s.sync_start = t_;
    s.max_sync_error = std::max(s.max_sync_error, r.sync_error);
    if (t_ - s.sync_start >= 1.0) s.max_sync_error_after_1s = std::max(s.max_sync_error_after_1s, r.sync_error);
    if (r.sync_error >= 0.02) s.sync_below_002 = t_ - s.sync_start;
    else if (s.sync_below_002 < 0.0) s.sync_below_002 = 0.0;
  }
}

AssemblySummary AssemblySimulation::summary() const {
  AssemblySummary s = summary_;
  s.compute_median_us = percentile(compute_us_, 0.5);
  s.compute_p99_us = percentile(compute_us_, 0.99);
  s.compute_max_us = compute_us_.empty() ? 0.0 : *std::max_element(compute_us_.begin(), compute_us_.end());
  std::vector<double> iterations(iterations_.begin(), iterations_.end());
  s.iterations_median = static_cast<int>(percentile(iterations, 0.5));
  s.iterations_max = iterations_.empty() ? 0 : *std::max_element(iterations_.begin(), iterations_.end());
  // The iiwa's nominal time: its motions' profiles, the two gripper strokes, the guarded
  // approach's 5 cm at its speed and the insertion's depth at its nominal speed.
  double nominal = 0.0;
  for (int k = 0; k < s.phase_count[kIiwaArm]; ++k) nominal += s.phases[kIiwaArm][static_cast<std::size_t>(k)].nominal;
  const auto& region = controller_->machine().region<kIiwaArm>();
  const auto& guarded = region.skill<cell::GuardedApproach>().parameters;
  const auto& insert = region.skill<cell::Insert>().parameters;
  s.iiwa_nominal_total = nominal + 2 * 0.3 + guarded.expected_distance / guarded.speed + insert.depth / insert.nominal_speed;
  return s;
}

}  // namespace concerto::board
