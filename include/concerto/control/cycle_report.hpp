// The report of one controller cycle: its status and faults, the QP's status and effort,
// each region's active state and transitions, compute time, and per named constraint its
// residual and whether it binds. Fixed capacity, filled in place every cycle.
#pragma once

#include <array>
#include <cstdint>

#include "concerto/control/cycle_status.hpp"
#include "concerto/qp/qp_status.hpp"

namespace concerto::control {

// One named block of the cycle's QP rows (a region's active state, the always-active
// skills, the joint-limit recovery rows, a flange speed limit).
struct ConstraintReport {
  const char* name = "";
  int rows = 0;
  // Largest distance of a row's J x from its interval [lo, hi] at the solution, in the
  // row's own units (m/s, rad/s or 1/s, scaled as the skill writes it); 0 when met.
  double residual = 0.0;
  // An inequality row of the block held at one of its bounds (within 1e-9 of its scale):
  // the constraint shapes the motion this cycle. Equality rows never count.
  bool binding = false;
};

template <int kRegions, int kBlocks>
struct CycleReport {
  CycleStatus status = CycleStatus::kNotStarted;
  std::uint32_t faults = 0;      // FaultBit bits raised this cycle (latched ones repeat while latched)
  qp::QpStatus qp_status = qp::QpStatus::kInvalidInput;
  int qp_iterations = 0;
  std::array<int, kRegions> state{};               // active state index per region
  std::array<const char*, kRegions> state_name{};  // its name
  std::uint64_t transitions = 0;                   // bit r: region r changed state at the end of this cycle
  std::array<const char*, kRegions> event{};       // the event that changed it ("" where none did)
  double compute_ns = 0.0;                         // the cycle's own time, steady clock
  double solve_ns = 0.0;                           // of which the QP solve (0 when none ran)
  bool overrun = false;                            // compute_ns above the configured budget
  std::uint32_t held = 0;                          // bit i: robot i did not accept commands and was held
  int constraint_count = 0;
  std::array<ConstraintReport, kBlocks> constraints{};
  // Totals since start.
  std::uint64_t cycles = 0;
  std::uint64_t fallbacks = 0;
  std::uint64_t overruns = 0;
};

}  // namespace concerto::control
