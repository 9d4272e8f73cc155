#include "apps/fri_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace concerto::board {
namespace {

using cell::kIiwaArm;
using cell::kLwrArm;
// rad per message: the sessions' step guard, the largest axis step both controllers (the
// simulated ones as configured; check a real controller's) accept between two commands.
constexpr double kMaxStep = 0.002;

// The joint-limit guard of both sessions: the chains' limits (rad).
template <int kSegments, class Limits>
void chain_limits(const SerialChain<kSegments>& chain, Limits& lower, Limits& upper) {
  std::size_t k = 0;
  for (int s = 0; s < chain.segment_count && k < lower.size(); ++s) {
    const auto& segment = chain.segments[static_cast<std::size_t>(s)];
    if (segment.type == JointType::kFixed) continue;
    lower[k] = segment.lower;
    upper[k] = segment.upper;
    ++k;
  }
}

template <std::size_t N>
std::array<double, N> to_array(const cell::Vector7& v) {
  std::array<double, N> a{};
  for (std::size_t k = 0; k < N; ++k) a[k] = v[static_cast<Eigen::Index>(k)];
  return a;
}

}  // namespace

FriArmWorld::FriArmWorld(const AssemblyArm& arm, Reports reports, std::uint64_t seed, ArmWorldTruth& truth)
    : arm_(arm), reports_(reports), truth_(truth),
      rng_state_(seed * 0x9E3779B97F4A7C15ull + 1) {
  torque_bias_ = {0.4, -0.3, 0.2, 0.5, -0.1, 0.05, 0.02};
}

// Box-Muller on splitmix64: allocation-free and the same on every platform.
double FriArmWorld::gaussian() noexcept {
  const auto next = [this] {
    std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  const double u1 = 1.0 - next();  // (0, 1]
  const double u2 = next();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

void FriArmWorld::step(const fri::SimulatedJointArray& commanded, std::uint16_t outputs, double dt,
                       fri::SimulatedArmSample& sample) noexcept {
  // The gripper's output: a new level is a new command.
  const bool close = ((outputs >> cell::kGripperCloseBit) & 1u) != 0;
  if (close != close_level_) {
    close_level_ = close;
    port_.command = close ? GripperCommand::kClose : GripperCommand::kOpen;
  }
  cell::Vector7 target;
  for (int j = 0; j < 7; ++j) target[j] = commanded[static_cast<std::size_t>(j)];
  if (arm_.actuate(target, port_, dt)) {
    truth_.release_depth.store(arm_.insertion_depth(), std::memory_order_relaxed);
    truth_.releases.fetch_add(1, std::memory_order_release);
  }
  const bool opened = !arm_.gripper_closed() && !arm_.gripper_moving();
  sample.inputs = static_cast<std::uint16_t>((arm_.gripper_closed() ? 1u << cell::kGripperClosedBit : 0u) |
                                             (opened ? 1u << cell::kGripperOpenedBit : 0u));

  if (person_started_ != nullptr && push_origin_ < 0.0 && person_started_->load(std::memory_order_acquire))
    push_origin_ = t_;
  const Eigen::Vector3d push = push_origin_ >= 0.0 ? push_.force(t_ - push_origin_) : Eigen::Vector3d::Zero();
  truth_.push.store(push.norm(), std::memory_order_relaxed);
  truth_.push_clock.store(push_origin_ >= 0.0 ? t_ - push_origin_ : -1.0, std::memory_order_relaxed);
  const AssemblyArm::Vector6 w = arm_.load(push, dt);  // flange coordinates
  if (arm_.contact().norm() > truth_.peak_contact.load(std::memory_order_relaxed))
    truth_.peak_contact.store(arm_.contact().norm(), std::memory_order_relaxed);
  t_ += dt;

  // What the controller reports: the joint torques the wrench causes, tau = J' [R F; R T]
  // (J at the flange origin, world coordinates), and for the KRC its own wrench estimate.
  const Frame& flange = arm_.kinematics().flange();
  Eigen::Matrix<double, 6, 1> w_world;
  w_world << flange.rotation * w.head<3>(), flange.rotation * w.tail<3>();
  const Eigen::Matrix<double, 7, 1> tau = arm_.kinematics().flange_jacobian().transpose() * w_world;
  for (std::size_t k = 0; k < 7; ++k) {
    sample.measured_position[k] = arm_.position()[static_cast<Eigen::Index>(k)];
    sample.external_torque[k] = tau[static_cast<Eigen::Index>(k)];
    if (reports_ == Reports::kExternalTorques) sample.external_torque[k] += torque_bias_[k] + torque_sigma_ * gaussian();
  }
  if (reports_ == Reports::kTcpWrench) {
    for (std::size_t k = 0; k < 6; ++k)
      sample.tcp_wrench[k] = w[static_cast<Eigen::Index>(k)] + (k < 3 ? force_sigma_ : moment_sigma_) * gaussian();
  }
}

FriAssembly::FriAssembly(const FriAssemblyOptions& options)
    : options_(options),
      period_ns_(static_cast<std::int64_t>(options.period_ms) * 1'000'000),
      recorder_(pre_pick_pushes(), static_cast<double>(options.period_ms) / 1e3) {
  // dt: the period of the clock that drives the cycle, the robot controllers' (step()
  // commands nothing until their messages told a period equal to this one).
  const double dt = static_cast<double>(period_ns_) / 1e9;
  control::ControllerParameters parameters;
  parameters.cycle_time = dt;
  parameters.compute_budget_ns = 1e9 * dt;
  parameters.max_sample_age_ns = options.max_sample_age_ns > 0 ? options.max_sample_age_ns : 3 * period_ns_;
  parameters.max_overrun_time_ns = options.max_overrun_time_ns;
  controller_ = std::make_unique<cell::Controller>(parameters, cell::make_machine());
  cell::configure(*controller_);
  // The sessions' step guard is a velocity limit: the controller plans within it (with 5 %
  // for rounding), so no command it gives is ever clamped on the way (the iiwa's wrist
  // joints are rated 2.36 rad/s, 2.36 mrad per 1 ms message, above the 2 mrad guard). A
  // robot answered on arrival (the LWR4; the iiwa too under the local timer) has half of
  // it: a reply may carry its command a period further, and the link holds it as overdue
  // when the next could step past the guard (DualArmLink), which then never happens
  // unless its message is late. The cell's LWR4 moves at 0.28 rad/s at most.
  const double clocked_velocity = 0.95 * kMaxStep / dt;
  const double on_arrival_velocity = 0.95 * kMaxStep / (2.0 * dt);
  const bool timer = options.clock == fri::CycleClock::kLocalTimer;
  for (int j = 0; j < 7; ++j) {
    double& iiwa_v = controller_->robot<kIiwaArm>().limits.velocity_max[j];
    double& lwr_v = controller_->robot<kLwrArm>().limits.velocity_max[j];
    iiwa_v = std::min(iiwa_v, timer ? on_arrival_velocity : clocked_velocity);
    lwr_v = std::min(lwr_v, on_arrival_velocity);
  }

  fri::DualArmLinkConfig link;
  if (options.real_controllers()) {
    link.iiwa_udp = {options.bind_address, options.iiwa_port, options.iiwa_controller, 0};
    link.lwr_udp = {options.bind_address, options.lwr_port, options.lwr_controller, 0};
  } else {
    link.iiwa_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
    link.lwr_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
    iiwa_world_ = std::make_unique<FriArmWorld>(AssemblyArm(robots::kKukaIiwa14, cell::iiwa_base(), cell::iiwa_home(), 1.4, cell::iiwa_task()),
                                                FriArmWorld::Reports::kExternalTorques, options.seed * 2 + 1,
                                                truth_[kIiwaArm]);
    if (options.disturbance) iiwa_world_->add_person(&pre_pick_started_);
    lwr_world_ = std::make_unique<FriArmWorld>(AssemblyArm(robots::kKukaLwr4, cell::lwr_base(), cell::lwr_home(), 1.9, cell::lwr_task()),
                                               FriArmWorld::Reports::kTcpWrench, options.seed * 2 + 2, truth_[kLwrArm]);
    sunrise_ = std::make_unique<fri::SimulatedSunrise>();
    krc_ = std::make_unique<fri::lwr4::SimulatedKrc>();
  }
  chain_limits(robots::kKukaIiwa14, link.iiwa.lower_limit, link.iiwa.upper_limit);
  chain_limits(robots::kKukaLwr4, link.lwr.lower_limit, link.lwr.upper_limit);
  link.iiwa.max_step = link.lwr.max_step = kMaxStep;
  link.iiwa.lost_after_ns = link.lwr.lost_after_ns = options.lost_after_ns > 0 ? options.lost_after_ns : 3 * period_ns_;
  link.iiwa.max_torque.fill(100.0);
  link.iiwa.boolean_outputs[cell::kGripperCloseBit] = cell::kGripperCloseOutput;
  link.iiwa.boolean_inputs[cell::kGripperClosedBit] = cell::kGripperClosedInput;
  link.iiwa.boolean_inputs[cell::kGripperOpenedBit] = cell::kGripperOpenedInput;
  link.clock = options.clock;
  // The cell waits for the iiwa's packets, its clock, through a silence shorter than the
  // age limit (the arms pause with it); the fallback timer starts when the silence becomes
  // the fault that stops both arms.
  link.fallback_after_ns = parameters.max_sample_age_ns;
  link.timer_period_ns = period_ns_;
  link_ = std::make_unique<fri::DualArmLink>(link);

  // The iiwa's wrench from its external joint torques, estimated by the controller with
  // its own kinematics of each cycle.
  FlangeWrenchEstimatorSettings estimator;
  estimator.sample_period_s = dt;
  estimator.tare_time_s = 0.1;  // 100 samples at 1 ms, at rest before anything is commanded
  estimator.cutoff_hz = 10.0;
  auto& iiwa = controller_->robot<kIiwaArm>();
  estimator_status_ = iiwa.torque_wrench.configure(estimator);
  iiwa.wrench_from_joint_torques = true;
}

FriAssembly::~FriAssembly() {
  if (sunrise_thread_.joinable() || krc_thread_.joinable()) finish();
}

bool FriAssembly::start(const char*& reason) {
  if (estimator_status_ != FlangeWrenchConfigStatus::kOk) {
    reason = to_string(estimator_status_);  // names the estimator's setting (a tare shorter than the period)
    return false;
  }
  link_status_ = link_->open();
  if (link_status_ != fri::DualArmLinkStatus::kOk) {
    reason = link_->config_reason(link_status_);
    return false;
  }
  if (options_.real_controllers()) return true;
  fri::SimulatedSunriseConfig sunrise;
  sunrise.client_port = link_->iiwa_endpoint().bound_port();
  sunrise.send_period_ms = options_.sunrise_send_period_ms > 0 ? options_.sunrise_send_period_ms : options_.period_ms;
  sunrise.receive_multiplier = options_.sunrise_receive_multiplier;
  sunrise.messages_per_state = {20, 20, 20, std::numeric_limits<int>::max(), 20};
  sunrise.start_position = to_array<7>(cell::iiwa_home());
  sunrise.faults = options_.iiwa_faults;
  sunrise.arm = iiwa_world_.get();
  sunrise.boolean_outputs[cell::kGripperCloseBit] = cell::kGripperCloseOutput;
  sunrise.boolean_inputs[cell::kGripperClosedBit] = cell::kGripperClosedInput;
  sunrise.boolean_inputs[cell::kGripperOpenedBit] = cell::kGripperOpenedInput;
  if (sunrise_->open(sunrise) != fri::UdpStatus::kOk) {
    reason = "the simulated Sunrise controller's socket did not open";
    return false;
  }
  fri::lwr4::SimulatedKrcConfig krc;
  krc.client_port = link_->lwr_endpoint().bound_port();
  krc.send_period_ms = options_.krc_period_ms > 0 ? options_.krc_period_ms : options_.period_ms;
  krc.command_messages = std::numeric_limits<int>::max();
  krc.max_messages = std::numeric_limits<int>::max();
  krc.start_position = to_array<7>(cell::lwr_home());
  krc.faults = options_.lwr_faults;
  krc.arm = lwr_world_.get();
  if (krc_->open(krc) != fri::UdpStatus::kOk) {
    reason = "the simulated KRC's socket did not open";
    return false;
  }
  link_->set_iiwa_controller_port(sunrise_->port());
  link_->set_lwr_controller_port(krc_->port());
  sunrise_thread_ = std::thread([this] {
    sunrise_report_ = sunrise_->run();
    sunrise_done_.store(true, std::memory_order_release);
  });
  krc_thread_ = std::thread([this] {
    krc_report_ = krc_->run();
    krc_done_.store(true, std::memory_order_release);
  });
  return true;
}

void FriAssembly::exchange_grippers_in() noexcept {
  bool closed = false;
  bool opened = false;
  // An input the last message did not carry reads as off: the gripper is not done.
  (void)link_->iiwa().boolean_input(cell::kGripperClosedBit, closed);
  (void)link_->iiwa().boolean_input(cell::kGripperOpenedBit, opened);
  gripper_signals_[kIiwaArm].read(closed, opened, io_.grippers[kIiwaArm]);
  const std::uint16_t flags = link_->lwr().krl_booleans();
  gripper_signals_[kLwrArm].read(((flags >> cell::kGripperClosedBit) & 1u) != 0,
                                 ((flags >> cell::kGripperOpenedBit) & 1u) != 0, io_.grippers[kLwrArm]);
}

void FriAssembly::exchange_grippers_out() noexcept {
  for (std::size_t a = 0; a < 2; ++a) gripper_signals_[a].write(io_.grippers[a]);
  // Refused while the Sunrise controller lists no such output (its FRI IO configuration
  // lacks it): counted by the session (refused_io_writes), the gripper then never closes and
  // the grasp's end switch never comes.
  (void)link_->set_iiwa_boolean_output(cell::kGripperCloseBit, gripper_signals_[kIiwaArm].close_output());
  link_->set_lwr_krl_booleans(
      static_cast<std::uint16_t>(gripper_signals_[kLwrArm].close_output() ? 1u << cell::kGripperCloseBit : 0u));
}

void FriAssembly::sense(const fri::CycleTick& tick) noexcept {
  auto& iiwa = controller_->robot<kIiwaArm>();
  auto& lwr = controller_->robot<kLwrArm>();
  iiwa.measured = link_->iiwa().joint_state();
  lwr.measured = link_->lwr().joint_state();
  // A robot whose controller does not take this cycle's command (Sunrise outside
  // COMMANDING_ACTIVE, in a safety stop or with a drive not active, or silent so that the
  // fallback timer drives the cycle and no reply goes out; the KRC in monitor mode or with a
  // drive unpowered; either overdue, its message so late that the next reply could step past
  // the guard) is held where it stands, and restarts from rest.
  iiwa.accepts_commands = iiwa_takes_commands(link_->iiwa(), tick);
  lwr.accepts_commands = lwr_takes_commands(link_->lwr(), tick);
  lwr.wrench = link_->lwr_wrench();
  // The iiwa's wrench: the controller estimates it from measured.external_torque, each new
  // sample once (RobotChannel::wrench_from_joint_torques, set at construction).
}

bool FriAssembly::step() noexcept {
  fri::CycleTick tick;
  link_status_ = link_->wait_cycle(tick);
  if (link_status_ != fri::DualArmLinkStatus::kOk) return false;
  last_cycle_ns_ = tick.now_ns;
  // A cell planned at another period than its robots interpolate at: refused before the
  // first command (the controller starts only once both robots spoke, so it never ran).
  period_check_ = link_->check_period(period_ns_);
  if (period_check_ == fri::PeriodCheck::kIiwaDisagrees || period_check_ == fri::PeriodCheck::kLwrDisagrees) return false;
  if (period_check_ == fri::PeriodCheck::kNotYetKnown) {
    link_->send(controller_->robot<kIiwaArm>().command, controller_->robot<kLwrArm>().command);  // nothing commanded yet
    ++cycle_;
    return true;
  }
  sense(tick);
  exchange_grippers_in();
  controller_->update(tick.now_ns, io_);
  exchange_grippers_out();
  link_->send(controller_->robot<kIiwaArm>().command, controller_->robot<kLwrArm>().command);

  const auto& report = controller_->report();
  if (report.status != control::CycleStatus::kNotStarted) {
    for (std::size_t a = 0; a < 2; ++a) {
      const std::uint32_t bit = 1u << a;
      if ((report.held & bit) == 0) continue;
      ++held_cycles_[a];
      if ((held_before_ & bit) == 0) ++holds_[a];
    }
    held_before_ = report.held;
    std::array<double, 14> q{};
    for (std::size_t j = 0; j < 7; ++j) {
      q[j] = controller_->robot<kIiwaArm>().measured.position[j];
      q[7 + j] = controller_->robot<kLwrArm>().measured.position[j];
    }
    for (int a = 0; a < 2; ++a) {
      const auto k = static_cast<std::size_t>(a);
      recorder_.contact(a, truth_[k].peak_contact.load(std::memory_order_relaxed));
      const std::uint32_t releases = truth_[k].releases.load(std::memory_order_acquire);
      if (releases != releases_seen_[k]) {
        releases_seen_[k] = releases;
        recorder_.released(a, truth_[k].release_depth.load(std::memory_order_relaxed));
      }
    }
    // The person's clock when there is one; else the pre-pick's windows on the controller's time.
    const double entered = recorder_.pre_pick_entered();
    const double push_clock = iiwa_world_ && options_.disturbance ? truth_[kIiwaArm].push_clock.load(std::memory_order_relaxed)
                              : entered >= 0.0    ? t_ - entered
                                                  : -1.0;
    recorder_.record(*controller_, t_, q, push_truth(), push_clock);
    if (recorder_.pre_pick_entered() >= 0.0) pre_pick_started_.store(true, std::memory_order_release);
    t_ += controller_->parameters().cycle_time;
  }
  ++cycle_;
  if (report.status == control::CycleStatus::kSafeStop) {
    if (fault_since_ < 0.0) fault_since_ = t_;
  } else {
    fault_since_ = -1.0;
  }
  const bool stuck = fault_since_ >= 0.0 && t_ - fault_since_ >= 1.0;
  return !recorder_.both_finished() && !stuck && t_ < options_.duration;
}

std::string FriAssembly::period_refusal() const {
  const auto ms = [](std::int64_t ns) {
    char text[32];
    std::snprintf(text, sizeof text, "%g ms", static_cast<double>(ns) / 1e6);
    return std::string(text);
  };
  const std::string configured = "the cell is configured for a period of " + ms(period_ns_);
  if (period_check_ == fri::PeriodCheck::kIiwaDisagrees) {
    const fri::iiwa::Session& s = link_->iiwa();
    return configured + " but the iiwa's controller runs at " + ms(s.reply_period_ns()) + " (sendPeriod " +
           std::to_string(s.send_period_ms()) + " ms x receiveMultiplier " + std::to_string(s.receive_multiplier()) +
           "): nothing commanded";
  }
  if (period_check_ == fri::PeriodCheck::kLwrDisagrees) {
    const fri::lwr4::Session& s = link_->lwr();
    return configured + " but the LWR4's controller runs at " + ms(s.measurement_period_ns()) +
           " (desiredMsrSampleTime; desiredCmdSampleTime " + ms(s.command_period_ns()) + "): nothing commanded";
  }
  return {};
}

void FriAssembly::finish() {
  if (!finished_) run_counters_ = link_->counters();
  finished_ = true;
  if (!sunrise_thread_.joinable() && !krc_thread_.joinable()) return;  // real controllers, or not started
  sunrise_->request_stop();
  krc_->request_stop();
  // Both walks end with messages that still want answers (the KRC's monitor mode): keep
  // the link running, with the last commands, until both threads are done.
  while (!sunrise_done_.load(std::memory_order_acquire) || !krc_done_.load(std::memory_order_acquire)) {
    fri::CycleTick tick;
    if (link_->wait_cycle(tick) != fri::DualArmLinkStatus::kOk) break;
    link_->send(controller_->robot<kIiwaArm>().command, controller_->robot<kLwrArm>().command);
  }
  if (sunrise_thread_.joinable()) sunrise_thread_.join();
  if (krc_thread_.joinable()) krc_thread_.join();
}

}  // namespace concerto::board
