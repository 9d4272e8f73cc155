// The controller: one cycle from the ports' measurements to joint commands (DESIGN.md
// section 4) for the robots of a cell, driven by a compile-time state machine. No heap, no
// exceptions, no locks, no I/O in update().
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>
#include <utility>

#include <Eigen/Core>

#include "concerto/control/configuration_check.hpp"
#include "concerto/control/configuration_rules.hpp"
#include "concerto/control/control_point_rule.hpp"
#include "concerto/control/controlled_robot.hpp"
#include "concerto/control/controller_parameters.hpp"
#include "concerto/control/cycle_report.hpp"
#include "concerto/control/cycle_status.hpp"
#include "concerto/core/parameter_handoff.hpp"
#include "concerto/control/provided_inputs.hpp"
#include "concerto/control/robot_configuration.hpp"
#include "concerto/control/robot_control_state.hpp"
#include "concerto/control/robot_inputs.hpp"
#include "concerto/control/robot_output.hpp"
#include "concerto/control/safe_stop.hpp"
#include "concerto/expr/eval_context.hpp"
#include "concerto/expr/variable_space.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/sensing/flange_wrench_estimator.hpp"
#include "concerto/skill/skill_protocol.hpp"
#include "concerto/task/qp_assembly.hpp"
#include "concerto/task/task_row_writer.hpp"

namespace concerto::control {

// Machine: an fsm::Machine; Context: the expr::EvalContext of the cell's variable space
// (robots and feature groups; every group gets QP columns in storage order); kTaskRows the
// QP's task-row capacity; kLevels its priority levels; Robots: control::Robot<G, slot>...
//
// One update(now, io):
//  0. configuration: until the parameters, the QP settings and every robot's joint limits
//     pass their checks, and every skill's control point is the point its robot's wrench is
//     about, nothing is commanded (kNotStarted, kConfigurationInvalid; check_configuration()
//     says which).
//  1. inputs: every joint state (and the wrench of a robot whose skills read one) checked
//     for validity, finiteness and age; a force above max_force or a torque above
//     max_torque is a spike; a reading that moved further since the last one than its joint
//     can (v_max (stamp difference + max_sample_delay) + reading_margin) is a measurement
//     fault. Any of these latches a fault.
//  2. kinematics on the measured joint positions, once per robot (EvalContext::set_values);
//     the wrench into the context: compensated (RobotConfiguration::wrench_compensation: bias
//     and payload weight removed) at the TCP, in base (cell) coordinates, with this cycle's frames.
//  3. hard rows: joint velocity bounds (position, velocity, acceleration limits; a joint
//     beyond its hard threshold latches a fault) and each flange's linear speed:
//     u' J_v qdot <= v_max with u the direction of the last commanded flange velocity, the
//     tangent plane of |v| <= v_max where the velocity is (from rest |v| grows by at most
//     |J_v| a_max dt per cycle, so |v| <= sqrt(v_max^2 + (|J_v| a_max dt)^2) always).
//  4. soft rows: recovery rows of joints outside their range (level 1), the machine's rows.
//  5. the solve; a failure is a fallback (the previous qdot decelerated within the hard
//     bounds), counted, and a fault event; fallbacks in a row for max_fallback_time_ns latch.
//  6. integration: feature variables chi += chidot dt; q_cmd += qdot dt kept within
//     max_tracking_error of the measured position, and no command step beyond the joint's
//     velocity limit times dt (the tracking clamp is rate-limited too: a port's step guard
//     set at v_max dt is never reached).
//  7. the skills' step, the machine's transitions (faults as events), the report.
// While a fault is latched: the commands ramp to standstill and hold (never a NaN, never a
// jump), the machine is still stepped and dispatched (so it enters its safe states), until
// a fault_reset value different from the last one arrives through the hand-off. Commanding
// starts, and restarts after a reset, from the position the robot's own controller
// commands (JointState::commanded_position where the port reports it, else the reading),
// at rest: taking over is no step for the robot, however far it drifted meanwhile.
// Memory: the QP (kTaskRows x columns), one solver per level, the machine; all inside the
// object (allocate it once at configuration, e.g. static or make_unique).
template <class Machine, class Context, int kTaskRows, int kLevels, class... Robots>
class Controller {
  // The skill protocol first, read from the machine's template arguments: a skill missing a
  // member is reported before the machine (kRowsNeeded below) instantiates anything.
  static_assert(skill::ProtocolOfEach<typename fsm::MachineSkills<Machine>::type>::value);
  using Space = typename Context::SpaceType;

 public:
  template <int I>
  using RobotAt = std::tuple_element_t<static_cast<std::size_t>(I), std::tuple<Robots...>>;
  static constexpr int kRobots = static_cast<int>(sizeof...(Robots));
  static constexpr int kColumns = Space::kSize;
  static constexpr int kJoints = (0 + ... + Robots::kDof);
  // The machine's rows (each region's largest state, couplings, always-active skills) and
  // one recovery row per joint.
  static constexpr int kRowsNeeded = Machine::kRows + kJoints;
  static_assert(kRobots > 0, "concerto: a controller drives at least one robot");
  static_assert(kRowsNeeded <= kTaskRows,
                "concerto: the QP capacity is too small for the state machine (the sum over regions of each "
                "region's largest state, plus couplings and always-active skills, plus one recovery row per joint)");
  // configuration_rules.hpp: each fails with the rule, naming the robots or the skill and group.
  static_assert(RobotsInSpace<Space, Robots...>::value);
  static_assert(RobotsOnDistinctGroups<Robots...>::value);
  static_assert(WrenchSlotsFit<Context::kInputs, Robots...>::value);
  static_assert(WrenchSlotsDisjoint<Robots...>::value);
  static_assert(MachineGroupsInSpace<Machine, Space>::value);
  // A skill reading a sensor no robot provides would read zeros unchecked (a guarded motion
  // pressing on): provided_inputs.hpp fails with the rule, naming skill, slot and robots.
  static_assert(MachineReadsProvidedInputs<Machine, Robots...>::value);
  static constexpr int kBlocks = Machine::kRegions + 2 + kRobots;  // regions, always, recovery, speed limits

  using Problem = qp::HierarchicalProblem<kColumns, kRobots, kTaskRows>;
  using Solver = qp::HierarchicalSolver<kColumns, kRobots, kTaskRows, kLevels>;
  using Layout = expr::ColumnLayout<Space>;
  using Writer = task::TaskRowWriter<Problem, Layout>;
  using Report = CycleReport<Machine::kRegions, kBlocks>;

  // Parameters that fail their check are not used (the defaults stand in) and nothing is
  // commanded until a valid set arrives through the hand-off.
  explicit Controller(const ControllerParameters& parameters = {}, const Machine& machine = Machine{}) noexcept
      : machine_(machine), handoff_(parameters), parameters_valid_(parameters.check() == ParametersCheck::kOk) {
    if (parameters_valid_) parameters_ = parameters;
    place_columns(std::make_index_sequence<Space::kGroupCount>{});
  }

  // Configuration (not RT).
  template <int I, int kMaxSegments>
  [[nodiscard]] ChainStatus set_chain(const SerialChain<kMaxSegments>& chain) noexcept {
    return ctx_.template set_chain<typename RobotAt<I>::Group>(chain);
  }
  // Configuration (not RT): robot I's base pose in the cell frame, its TCP in its flange frame.
  template <int I>
  [[nodiscard]] ChainStatus set_base(const Frame& base_in_cell) noexcept {
    return ctx_.template set_base<typename RobotAt<I>::Group>(base_in_cell);
  }
  template <int I>
  [[nodiscard]] ChainStatus set_tool(const Frame& tool_in_flange) noexcept {
    return ctx_.template set_tool<typename RobotAt<I>::Group>(tool_in_flange);
  }
  // Robot I's data in its four parts (controlled_robot.hpp), each open to its one writer:
  // the configuration to the application (not RT: before the first update() or between
  // runs), the inputs to the port (before update()); the output (the port reads it after
  // update()) and the controller's own state are const, so nothing outside the controller
  // writes a command or q_cmd.
  template <int I>
  [[nodiscard]] RobotConfiguration<RobotAt<I>>& robot_configuration() noexcept {
    return parts<I>().configuration;
  }
  template <int I>
  [[nodiscard]] const RobotConfiguration<RobotAt<I>>& robot_configuration() const noexcept {
    return parts<I>().configuration;
  }
  template <int I>
  [[nodiscard]] RobotInputs<RobotAt<I>>& robot_inputs() noexcept {
    return parts<I>().inputs;
  }
  template <int I>
  [[nodiscard]] const RobotInputs<RobotAt<I>>& robot_inputs() const noexcept {
    return parts<I>().inputs;
  }
  template <int I>
  [[nodiscard]] const RobotOutput<RobotAt<I>>& robot_output() const noexcept {
    return parts<I>().output;
  }
  template <int I>
  [[nodiscard]] const RobotControlState<RobotAt<I>>& robot_control_state() const noexcept {
    return parts<I>().state;
  }
  // Configuration (not RT): robot I reports external joint torques but no wrench (the iiwa
  // over Sunrise FRI); from now on the controller estimates its raw wrench from them with
  // these settings (RobotControlState::torque_wrench: a fresh tare over the first samples,
  // robot at rest), and RobotInputs::wrench is ignored. Settings that fail their check
  // leave the robot estimating with an unconfigured estimator, so nothing is commanded
  // (before start a configuration fault, kConfigurationInvalid with check_configuration()
  // kInvalidTorqueWrenchSettings; after it the estimator's
  // invalid wrench, kWrenchInvalid), never a silent fall back to the port's wrench.
  template <int I>
  [[nodiscard]] FlangeWrenchConfigStatus set_wrench_from_joint_torques(const FlangeWrenchEstimatorSettings& settings) noexcept {
    static_assert(RobotAt<I>::kWrench != kNoWrench,
                  "concerto: a robot without a wrench slot has no wrench to estimate from its joint torques");
    RobotControlState<RobotAt<I>>& state = parts<I>().state;
    state.wrench_from_joint_torques = true;
    state.last_torque_stamp_ns = -1;
    return state.torque_wrench.configure(settings);
  }
  [[nodiscard]] Machine& machine() noexcept { return machine_; }
  [[nodiscard]] const Machine& machine() const noexcept { return machine_; }
  [[nodiscard]] Context& context() noexcept { return ctx_; }
  [[nodiscard]] const Context& context() const noexcept { return ctx_; }
  [[nodiscard]] const Layout& layout() const noexcept { return layout_; }
  [[nodiscard]] qp::QpSettings& qp_settings() noexcept { return settings_; }
  // The last cycle's QP (e.g. to write it in the solver's text format) and its solution.
  [[nodiscard]] const Problem& problem() const noexcept { return problem_; }
  [[nodiscard]] const Solver& solver() const noexcept { return solver_; }
  // Configuration (not RT): what keeps the controller from starting, kOk when nothing does.
  // Every cycle before the start checks it; once started, the configuration is not re-read.
  [[nodiscard]] ConfigurationCheck check_configuration() const noexcept {
    if (!parameters_valid_) return ConfigurationCheck::kInvalidParameters;
    if (settings_.check() != qp::QpSettingsCheck::kOk) return ConfigurationCheck::kInvalidQpSettings;
    bool limits_ok = true;
    bool torque_wrench_ok = true;
    std::array<WrenchReference, kRobots> about{};
    for_each_robot([&]<int I>(const auto& r) {
      limits_ok = limits_ok && r.configuration.limits.check() == task::JointLimitsCheck::kOk;
      // An estimator whose settings failed their check (set_wrench_from_joint_torques).
      torque_wrench_ok = torque_wrench_ok && (!r.state.wrench_from_joint_torques || r.state.torque_wrench.configured());
      about[static_cast<std::size_t>(I)] = r.configuration.wrench_compensation.settings().about;
    });
    if (!limits_ok) return ConfigurationCheck::kInvalidJointLimits;
    if (!torque_wrench_ok) return ConfigurationCheck::kInvalidTorqueWrenchSettings;
    if (!machine_control_points_agree<Robots...>(machine_, about))
      return ConfigurationCheck::kControlPointDiffersFromWrenchReference;
    return ConfigurationCheck::kOk;
  }
  // The next solve starts cold (no working set kept): for the latency tool's worst case.
  void reset_warm_start() noexcept { solver_.reset(); }
  // Parameters: published by a non-RT thread, taken at the start of a cycle.
  [[nodiscard]] ParameterHandoff<ControllerParameters>& parameter_handoff() noexcept { return handoff_; }
  [[nodiscard]] const ControllerParameters& parameters() const noexcept { return parameters_; }
  [[nodiscard]] std::uint32_t latched_faults() const noexcept { return latched_; }
  [[nodiscard]] const Report& report() const noexcept { return report_; }

  // One cycle at now_ns (the monotonic clock the samples are stamped with). Io: the
  // application's devices, handed to the machine's events and entry actions.
  template <class Io>
  const Report& update(std::int64_t now_ns, Io& io) noexcept {
    const auto started_at = Clock::now();
    take_parameters();
    report_.constraint_count = 0;
    report_.qp_iterations = 0;
    report_.transitions = 0;
    report_.qp_status = qp::QpStatus::kInvalidInput;
    report_.solve_ns = 0.0;
    ++report_.cycles;
    take_wrenches();
    std::uint32_t cycle_faults = validate_inputs(now_ns);
    // dt is the driving clock's period: the context carries it to the skills, profiles and
    // compositions, so that everything planned one cycle ahead plans with this cycle's dt.
    const double dt = parameters_.cycle_time;
    ctx_.set_cycle_time(dt);

    if (!started_) {
      if (!configuration_valid()) cycle_faults |= kConfigurationInvalid;
      if ((cycle_faults & (kJointStateInvalid | kWrenchInvalid | kMeasurementJump | kConfigurationInvalid)) != 0) {
        for_each_robot([&]<int I>(auto& r) { r.output.command.mode = CommandMode::kNone; });
        report_.status = CycleStatus::kNotStarted;
        report_.faults = cycle_faults;
        return finish(started_at, io, 0);
      }
      start(io);
    }
    latched_ |= cycle_faults & kLatchedFaults;

    if (latched_ == 0 && restart_pending_) {  // the first clean cycle after a reset
      for_each_robot([&]<int I>(auto& r) { restart_from_robot(r); });
      restart_pending_ = false;
    }
    if (latched_ == 0) {
      load_measurements();
      cycle_faults |= compute_bounds(dt);
      latched_ |= cycle_faults & kLatchedFaults;
    }
    if (latched_ == 0) {
      if (!assemble()) latched_ |= kCapacity;
    }
    bool commanded = false;  // this cycle's qdot is set (solved or fallback)
    if (latched_ == 0) {
      commanded = true;
      const auto solve_started = Clock::now();
      report_.qp_status = solver_.solve(problem_, settings_);
      report_.solve_ns = std::chrono::duration<double, std::nano>(Clock::now() - solve_started).count();
      report_.qp_iterations = solver_.iterations();
      if (report_.qp_status == qp::QpStatus::kOptimal && solver_.x().allFinite()) {
        fallback_time_ns_ = 0;
        apply_solution(dt);
        report_.status = CycleStatus::kOk;
      } else {
        cycle_faults |= kSolveFailed;
        ++report_.fallbacks;
        fallback_time_ns_ = add_period(fallback_time_ns_);
        if (fallback_time_ns_ >= parameters_.max_fallback_time_ns) latched_ |= kFallbackLimit;
        fallback(dt);
        report_.status = CycleStatus::kFallback;
      }
    }
    if (latched_ != 0) {
      if (!commanded) safe_stop(dt);  // a fallback that latched has decelerated already
      report_.status = CycleStatus::kSafeStop;
    }
    write_commands(now_ns, latched_ == 0);
    machine_.step(ctx_, dt);
    report_.faults = cycle_faults | latched_;
    return finish(started_at, io, report_.faults);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  template <class S>
  struct GroupsOf;
  template <class... G>
  struct GroupsOf<expr::VariableSpace<G...>> {
    using type = std::tuple<G...>;
  };
  template <std::size_t I>
  using GroupAt = std::tuple_element_t<I, typename GroupsOf<Space>::type>;

  // One robot's four parts, in the controller's storage.
  template <class R>
  struct RobotParts {
    static constexpr int kDof = R::kDof;
    RobotConfiguration<R> configuration;
    RobotInputs<R> inputs;
    RobotOutput<R> output;
    RobotControlState<R> state;
  };
  using AllRobotParts = std::tuple<RobotParts<Robots>...>;

  template <int I>
  [[nodiscard]] RobotParts<RobotAt<I>>& parts() noexcept {
    return std::get<static_cast<std::size_t>(I)>(robots_);
  }
  template <int I>
  [[nodiscard]] const RobotParts<RobotAt<I>>& parts() const noexcept {
    return std::get<static_cast<std::size_t>(I)>(robots_);
  }

  template <class F>
  void for_each_robot(F&& f) noexcept {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f.template operator()<static_cast<int>(I)>(std::get<I>(robots_)), ...);
    }(std::index_sequence_for<Robots...>{});
  }
  template <class F>
  void for_each_robot(F&& f) const noexcept {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f.template operator()<static_cast<int>(I)>(std::get<I>(robots_)), ...);
    }(std::index_sequence_for<Robots...>{});
  }

  // Every group of the space gets its columns in storage order: robots' joints and
  // feature variables alike.
  template <std::size_t... I>
  void place_columns(std::index_sequence<I...>) noexcept {
    (layout_.template place<GroupAt<I>>(Space::template storage_offset<GroupAt<I>>()), ...);
  }

  void take_parameters() noexcept {
    if (!handoff_.take()) return;
    const ControllerParameters& p = handoff_.current();
    if (p.check() != ParametersCheck::kOk) return;  // an invalid set is ignored, the old one stays
    if (p.fault_reset != parameters_.fault_reset) {
      restart_pending_ = restart_pending_ || latched_ != 0;
      latched_ = 0;
      fallback_time_ns_ = 0;
      overrun_time_ns_ = 0;
    }
    parameters_ = p;
    parameters_valid_ = true;
  }

  [[nodiscard]] bool configuration_valid() const noexcept { return check_configuration() == ConfigurationCheck::kOk; }

  // Input validation: a fault bit per kind of bad input (none when all are usable).
  std::uint32_t validate_inputs(std::int64_t now_ns) noexcept {
    std::uint32_t faults = 0;
    for_each_robot([&]<int I>(auto& r) {
      const JointState<RobotAt<I>::kDof>& measured = r.inputs.measured;
      if (measured.check(now_ns, parameters_.max_sample_age_ns) != SampleStatus::kOk) {
        faults |= kJointStateInvalid;
      } else {
        if (r.state.has_last_reading && !reading_within_reach(r)) faults |= kMeasurementJump;
        for (int j = 0; j < RobotAt<I>::kDof; ++j) r.state.last_reading[j] = measured.position[static_cast<std::size_t>(j)];
        r.state.last_reading_stamp_ns = measured.stamp_ns;
        r.state.has_last_reading = true;
      }
      if constexpr (RobotAt<I>::kWrench != kNoWrench) {
        const Wrench& wrench = r.state.raw_wrench;
        if (wrench.check(now_ns, parameters_.max_sample_age_ns) != SampleStatus::kOk)
          faults |= kWrenchInvalid;
        else if (!(wrench.force.norm() <= parameters_.max_force) || !(wrench.torque.norm() <= parameters_.max_torque))
          faults |= kWrenchLimit;  // an overflowing norm is infinite: above any finite limit
      }
    });
    return faults;
  }

  // The reading moved at most v_max (stamp difference + max_sample_delay) + reading_margin
  // per joint since the last one (a stamp that went back counts as no time).
  template <class P>
  [[nodiscard]] bool reading_within_reach(const P& r) const noexcept {
    const std::int64_t stamp = r.inputs.measured.stamp_ns;
    const std::int64_t last = r.state.last_reading_stamp_ns;
    const double between_ns =
        stamp > last ? static_cast<double>(static_cast<std::uint64_t>(stamp) - static_cast<std::uint64_t>(last)) : 0.0;
    const double window = 1e-9 * (between_ns + static_cast<double>(parameters_.max_sample_delay_ns));
    for (int j = 0; j < P::kDof; ++j) {
      const double moved = std::abs(r.inputs.measured.position[static_cast<std::size_t>(j)] - r.state.last_reading[j]);
      if (!(moved <= r.configuration.limits.velocity_max[j] * window + parameters_.reading_margin)) return false;
    }
    return true;
  }

  // The first cycle with valid inputs: commands start where the robot's own controller
  // commands it, at rest.
  template <class Io>
  void start(Io& io) noexcept {
    for_each_robot([&]<int I>(auto& r) { restart_from_robot(r); });
    load_measurements();
    machine_.start(ctx_, io);
    started_ = true;
  }

  // q_cmd from the robot's own commanded position when its port reports one (else the
  // reading), at rest: no step for the robot when commanding (re)starts.
  template <class P>
  static void restart_from_robot(P& r) noexcept {
    const auto& measured = r.inputs.measured;
    const bool own = measured.has(kJointCommandedPosition);
    for (int j = 0; j < P::kDof; ++j) {
      const auto k = static_cast<std::size_t>(j);
      r.state.q_cmd[j] = own ? measured.commanded_position[k] : measured.position[k];
    }
    r.state.qdot.setZero();
    r.state.flange_velocity.setZero();
  }

  // The robot's kinematics on its measured position (EvalContext::set_values), once per cycle.
  template <int I, class P>
  void load_kinematics(const P& r) noexcept {
    using G = typename RobotAt<I>::Group;
    Eigen::Matrix<double, G::size, 1> q;
    for (int j = 0; j < G::size; ++j) q[j] = r.inputs.measured.position[static_cast<std::size_t>(j)];
    ctx_.template set_values<G>(q);
    kinematics_loaded_[static_cast<std::size_t>(I)] = true;
  }

  // Each robot's raw wrench of this cycle (RobotControlState::raw_wrench), before the input
  // checks, which see it: the port's, or, for a robot whose wrench comes from its joint
  // torques, each new valid sample through the estimator with this cycle's kinematics
  // (computed here, so load_measurements() does not compute it again; between samples the
  // last estimate stands).
  void take_wrenches() noexcept {
    kinematics_loaded_.fill(false);
    for_each_robot([&]<int I>(auto& r) {
      if constexpr (RobotAt<I>::kWrench != kNoWrench) {
        RobotControlState<RobotAt<I>>& state = r.state;
        const JointState<RobotAt<I>::kDof>& measured = r.inputs.measured;
        if (!state.wrench_from_joint_torques) {
          state.raw_wrench = r.inputs.wrench;
          return;
        }
        if (!measured.valid || measured.stamp_ns == state.last_torque_stamp_ns) return;
        state.last_torque_stamp_ns = measured.stamp_ns;
        load_kinematics<I>(r);
        const auto& frames = ctx_.template kinematics<typename RobotAt<I>::Group>();
        state.raw_wrench = state.torque_wrench
                               .update(measured.external_torque, frames.flange_jacobian(), frames.flange().rotation,
                                       measured.stamp_ns)
                               .wrench;
      }
    });
  }

  void load_measurements() noexcept {
    for_each_robot([&]<int I>(auto& r) {
      using G = typename RobotAt<I>::Group;
      if (!kinematics_loaded_[static_cast<std::size_t>(I)]) load_kinematics<I>(r);
      if constexpr (RobotAt<I>::kWrench != kNoWrench) {
        // This cycle's frames: the payload's weight and the bias out, at the TCP in cell
        // coordinates. A raw wrench that is invalid or not finite latched a fault in
        // validate_inputs(); the skills then read zero, never the bad values.
        const CompensatedWrench compensated =
            r.configuration.wrench_compensation.compute(r.state.raw_wrench, ctx_.template kinematics<G>());
        const Wrench& base = compensated.wrench;
        double* in = ctx_.inputs() + RobotAt<I>::kWrench;
        for (int k = 0; k < 3; ++k) {
          in[k] = base.force[k];
          in[3 + k] = base.torque[k];
        }
      }
    });
  }

  std::uint32_t compute_bounds(double dt) noexcept {
    std::uint32_t faults = 0;
    for_each_robot([&]<int I>(auto& r) {
      Eigen::Matrix<double, RobotAt<I>::kDof, 1> q;
      for (int j = 0; j < RobotAt<I>::kDof; ++j) q[j] = r.inputs.measured.position[static_cast<std::size_t>(j)];
      auto& bounds = r.state.bounds;
      const task::JointLimitStatus s = task::joint_velocity_bounds(r.configuration.limits, q, r.state.qdot, dt, bounds);
      if (s == task::JointLimitStatus::kBeyondHardLimit) faults |= kBeyondHardLimit;
      else if (s != task::JointLimitStatus::kOk) faults |= kJointStateInvalid;
      if (!r.inputs.accepts_commands) {  // held: standing still, nothing to recover toward
        bounds.lower.setZero();
        bounds.upper.setZero();
        bounds.recovery_velocity.setZero();
        bounds.outside_count = 0;
      }
    });
    return faults;
  }

  // The QP of this cycle; false when the rows do not fit.
  bool assemble() noexcept {
    int outside = 0;
    for_each_robot([&]<int I>(auto& r) { outside += r.state.bounds.outside_count; });
    if (!problem_.resize(kColumns, kRobots, Machine::kRows + outside)) return false;
    problem_.hard.lb.setConstant(-parameters_.feature_rate_limit);
    problem_.hard.ub.setConstant(parameters_.feature_rate_limit);
    problem_.hard.A.setZero();
    for_each_robot([&]<int I>(auto& r) {
      using G = typename RobotAt<I>::Group;
      task::set_joint_bounds<G>(layout_, r.state.bounds, problem_);
      // The flange speed row: u' J_v qdot <= v_max.
      const auto& jac = ctx_.template kinematics<G>().flange_jacobian();
      const Eigen::Vector3d v = jac.template topRows<3>() * r.state.qdot;
      const double speed = v.norm();
      if (speed > kDirectionFloor) {
        const Eigen::Vector3d u = v / speed;
        problem_.hard.A.row(I).template segment<G::size>(layout_.template offset<G>()) = u.transpose() * jac.template topRows<3>();
      }
      problem_.hard.lA[I] = -kInfinity;
      problem_.hard.uA[I] = parameters_.flange_speed_limit;
    });
    Writer writer(problem_, layout_);
    bool ok = true;
    const int recovery_first = writer.rows_written();
    for_each_robot([&]<int I>(auto& r) {
      ok = ok && task::write_recovery_rows<typename RobotAt<I>::Group>(writer, r.state.bounds, 1.0);
    });
    add_block("joint recovery", recovery_first, writer.rows_written());
    ok = ok && machine_.write_rows(ctx_, writer, [&](const char* name, int first, int end) { add_block(name, first, end); });
    if (!ok) return false;
    // The machine may have written fewer rows than its capacity: drop the unused tail (one
    // free row stays when nothing was written, the problem's minimum).
    return problem_.shrink_task_rows(std::max(1, writer.rows_written()));
  }

  void add_block(const char* name, int first, int end) noexcept {
    if (report_.constraint_count >= kBlocks) return;
    ConstraintReport& c = report_.constraints[static_cast<std::size_t>(report_.constraint_count++)];
    c.name = name;
    c.rows = end - first;
    first_row_[static_cast<std::size_t>(report_.constraint_count - 1)] = first;
    c.residual = 0.0;
    c.binding = false;
  }

  void apply_solution(double dt) noexcept {
    const auto& x = solver_.x();
    for_each_robot([&]<int I>(auto& r) {
      using G = typename RobotAt<I>::Group;
      r.state.qdot = x.template segment<G::size>(layout_.template offset<G>());
    });
    integrate_features(x, dt);
    score_blocks(x);
  }

  // Residual and binding of each reported block at the solution x (task rows only; the
  // speed limits are reported from the hard rows).
  template <class X>
  void score_blocks(const X& x) noexcept {
    const int task_blocks = report_.constraint_count;
    for (int b = 0; b < task_blocks; ++b) {
      ConstraintReport& c = report_.constraints[static_cast<std::size_t>(b)];
      const int first = first_row_[static_cast<std::size_t>(b)];
      for (int i = first; i < first + c.rows; ++i) {
        const double v = problem_.J.row(i).dot(x);
        const double lo = problem_.lo[i];
        const double hi = problem_.hi[i];
        c.residual = std::max({c.residual, lo - v, v - hi});
        if (lo != hi) {
          const double tol = 1e-9 * std::max(1.0, std::abs(v));
          c.binding = c.binding || (std::isfinite(lo) && v <= lo + tol) || (std::isfinite(hi) && v >= hi - tol);
        }
      }
    }
    for_each_robot([&]<int I>(auto& r) {
      if (report_.constraint_count >= kBlocks) return;
      ConstraintReport& c = report_.constraints[static_cast<std::size_t>(report_.constraint_count++)];
      const double v = problem_.hard.A.row(I).dot(x);
      c.name = r.configuration.speed_limit_name;
      c.rows = 1;
      c.residual = std::max(0.0, v - parameters_.flange_speed_limit);
      c.binding = v >= parameters_.flange_speed_limit * (1.0 - 1e-9);
    });
  }

  template <class X>
  void integrate_features(const X& x, double dt) noexcept {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (integrate_group<GroupAt<I>>(x, dt), ...);
    }(std::make_index_sequence<Space::kGroupCount>{});
  }
  template <class G, class X>
  void integrate_group(const X& x, double dt) noexcept {
    if constexpr (!G::kIsRobot) {
      using Values = Eigen::Matrix<double, G::size, 1>;
      const Values now = Eigen::Map<const Values>(ctx_.template values<G>()) +
                         dt * x.template segment<G::size>(layout_.template offset<G>());
      ctx_.template set_values<G>(now);
    }
  }

  void fallback(double dt) noexcept {
    for_each_robot([&]<int I>(auto& r) {
      decelerate_within(r.state.qdot, r.configuration.limits.acceleration_max, r.state.bounds.lower,
                        r.state.bounds.upper, dt);
    });
  }
  void safe_stop(double dt) noexcept {
    for_each_robot([&]<int I>(auto& r) { ramp_to_standstill(r.state.qdot, r.configuration.limits.acceleration_max, dt); });
  }

  // q_cmd += qdot dt, within max_tracking_error of the measurement when it is trusted (not
  // in a safe stop: a corrupt reading must not pull the command), never more than the
  // joint's v_max dt from the last command (so a reading that moved does not drag the
  // command in one step), the flange velocity for the next cycle's speed row, and the
  // port's command. A held robot (accepts_commands
  // false) stands: qdot 0 whatever the solve or the ramp gave, so its command stays where
  // its robot holds it (the last one it took), within the tracking bound as always.
  void write_commands(std::int64_t now_ns, bool measurement_trusted) noexcept {
    const double dt = parameters_.cycle_time;
    const double delta = parameters_.max_tracking_error;
    report_.held = 0;
    for_each_robot([&]<int I>(auto& r) {
      using G = typename RobotAt<I>::Group;
      RobotControlState<RobotAt<I>>& state = r.state;
      JointCommand<RobotAt<I>::kDof>& command = r.output.command;
      const bool held = !r.inputs.accepts_commands;
      if (held) {
        state.qdot.setZero();
        report_.held |= 1u << I;
      }
      for (int j = 0; j < G::size; ++j) {
        double q = state.q_cmd[j] + state.qdot[j] * dt;
        const double measured = r.inputs.measured.position[static_cast<std::size_t>(j)];
        if (measurement_trusted) q = std::clamp(q, measured - delta, measured + delta);
        const double step = r.configuration.limits.velocity_max[j] * dt;  // > 0: the limits passed their check
        q = std::clamp(q, state.q_cmd[j] - step, state.q_cmd[j] + step);
        state.q_cmd[j] = q;
        command.position[static_cast<std::size_t>(j)] = q;
        command.velocity[static_cast<std::size_t>(j)] = state.qdot[j];
        command.torque[static_cast<std::size_t>(j)] = 0.0;
      }
      state.flange_velocity = ctx_.template kinematics<G>().flange_jacobian().template topRows<3>() * state.qdot;
      command.mode = CommandMode::kPosition;
      command.stamp_ns = now_ns;
    });
  }

  template <class Io>
  const Report& finish(Clock::time_point started_at, Io& io, std::uint32_t faults) noexcept {
    if (started_) report_.transitions = machine_.dispatch(ctx_, io, faults);
    for (int r = 0; r < Machine::kRegions; ++r) {
      report_.state[static_cast<std::size_t>(r)] = machine_.active_state(r);
      report_.state_name[static_cast<std::size_t>(r)] = machine_.active_name(r);
      report_.event[static_cast<std::size_t>(r)] = started_ ? machine_.fired_event(r) : "";
    }
    ctx_.set_time(ctx_.time() + parameters_.cycle_time);
    report_.compute_ns = std::chrono::duration<double, std::nano>(Clock::now() - started_at).count();
    report_.overrun = report_.compute_ns > parameters_.compute_budget_ns;
    if (report_.overrun) {
      ++report_.overruns;
      overrun_time_ns_ = add_period(overrun_time_ns_);
      if (overrun_time_ns_ >= parameters_.max_overrun_time_ns) latched_ |= kOverrunLimit;
    } else {
      overrun_time_ns_ = 0;
    }
    return report_;
  }

  // A run of cycles (overruns, fallbacks in a row) one period longer, in ns, saturating.
  [[nodiscard]] std::int64_t add_period(std::int64_t run_ns) const noexcept {
    const std::int64_t period = parameters_.cycle_period_ns();
    return run_ns > std::numeric_limits<std::int64_t>::max() - period ? std::numeric_limits<std::int64_t>::max()
                                                                       : run_ns + period;
  }

  static constexpr double kDirectionFloor = 1e-9;  // m/s: below it the flange is at rest, no speed row

  Context ctx_;
  Layout layout_;
  Machine machine_;
  AllRobotParts robots_;
  Problem problem_;
  Solver solver_;
  qp::QpSettings settings_{};
  ParameterHandoff<ControllerParameters> handoff_;
  ControllerParameters parameters_;
  Report report_;
  std::array<int, kBlocks> first_row_{};
  std::uint32_t latched_ = 0;
  std::int64_t fallback_time_ns_ = 0;  // the periods of the failed solves in a row
  std::int64_t overrun_time_ns_ = 0;   // the periods of the overrun cycles in a row
  bool parameters_valid_ = true;  // the parameters in use passed their check (false: constructed with invalid ones)
  bool restart_pending_ = false;  // a reset cleared a latched fault: restart the commands from the robots
  bool started_ = false;
  std::array<bool, static_cast<std::size_t>(kRobots)> kinematics_loaded_{};  // this cycle's, per robot
};

}  // namespace concerto::control
