// The dual-arm compressor assembly in simulation: the cell's controller against simulated
// servos, grippers, wrench sensors, a person pushing the iiwa and the housings' bores, in
// simulated time (1 kHz unless told). Shared by the demo, its integration test and the latency tool.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "apps/assembly_recorder.hpp"
#include "cell/dual_arm_cell.hpp"
#include "sim/assembly_arm.hpp"
#include "sim/human_push.hpp"
#include "sim/wrench_sensor.hpp"

namespace concerto::board {

struct AssemblyOptions {
  // s of simulated time at most (the run ends earlier when both arms finished); only
  // compared with the time, never turned into a count, so any value above 0 (+infinity:
  // no limit) takes the same memory.
  double duration = 120.0;
  bool disturbance = true;     // the two 25 N pushes on the iiwa during its pre-pick
  std::uint64_t seed = 1;      // of the sensors' noise
  double compute_budget_ns = 1e6;  // the controller's overrun budget: the 1 ms period
  // ns, the simulation's step: the clock that drives the cycle, so the controller's dt
  // (the servos, sensors and the tare step with it too).
  std::int64_t period_ns = 1'000'000;
};

class AssemblySimulation {
 public:
  explicit AssemblySimulation(const AssemblyOptions& options);  // not RT: allocates the controller

  // One cycle: sensors, the controller, servos, grippers, contacts. False once the run is
  // over (both arms finished, a latched fault for 1 s, or the duration reached).
  bool step() noexcept;

  [[nodiscard]] const TraceRecord& record() const noexcept { return recorder_.last(); }
  [[nodiscard]] const cell::Controller& controller() const noexcept { return *controller_; }
  [[nodiscard]] cell::Controller& controller() noexcept { return *controller_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] double dt() const noexcept { return dt_; }  // s, the simulation's step
  [[nodiscard]] std::uint64_t cycle() const noexcept { return cycle_; }
  // Each region's transitions of the last cycle (bit per arm).
  [[nodiscard]] std::uint64_t transitions() const noexcept { return controller_->report().transitions; }
  // The summary so far (statistics over the cycles run).
  [[nodiscard]] AssemblySummary summary() const { return recorder_.summary(*controller_); }  // not RT

 private:
  struct Arm {
    AssemblyArm world;
    WrenchSensor sensor;
    WrenchTare tare;  // 100 ms of resting readings (kTareTime, at the simulation's step)
  };

  template <int kArm>
  void sense(Arm& arm, std::int64_t now_ns) noexcept;
  template <int kArm>
  void actuate(Arm& arm) noexcept;

  AssemblyOptions options_;
  double dt_;  // s, options_.period_ns
  std::unique_ptr<cell::Controller> controller_;
  cell::CellIo io_;
  std::array<Arm, 2> arms_;
  PushProfile<2> push_;
  AssemblyRecorder recorder_;
  double t_ = 0.0;
  std::uint64_t cycle_ = 0;
  double fault_since_ = -1.0;
};

}  // namespace concerto::board
