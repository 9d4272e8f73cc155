// One arm's firmware application (an iiwa14: a Cartesian motion past a spherical obstacle,
// faded into admittance by a push, then hold) and its scripted scenario, shared by the
// Cortex-M7 image and the host build that CI compares it with.
#pragma once

#include <cstdint>

namespace concerto::board::firmware {

// The scenario: kScenarioCycles cycles of 1 ms; a fixed wrench profile as input; the robot
// an ideal servo (measured position = last command). Every kPrintEvery-th cycle's q_cmd is
// kept for printing.
inline constexpr int kScenarioCycles = 4000;
inline constexpr int kPrintEvery = 100;
inline constexpr int kSamples = kScenarioCycles / kPrintEvery;

// Configures the statically allocated controller (chains, limits, skill parameters) and
// resets the scenario; not RT. False when a chain or a parameter set is rejected.
[[nodiscard]] bool configure_application() noexcept;

// Prints every kept sample and the scenario's summary with printf (%.17g), then checks the
// summary against what the scenario must show; returns the number of failed checks (not RT).
int report_application() noexcept;

}  // namespace concerto::board::firmware

// One control cycle of the scenario (the periodic hook's body): the scripted inputs, the
// controller's update, the ideal servo. Returns false once the scenario is over (then does
// nothing). C linkage: the stack analysis starts from this name.
extern "C" bool concerto_firmware_cycle() noexcept;
