// Why a controller refuses to start: the status of Controller::check_configuration(), which
// the cycles before the start report as the fault kConfigurationInvalid.
#pragma once

#include <cstdint>

namespace concerto::control {

enum class ConfigurationCheck : std::uint8_t {
  kOk,
  kInvalidParameters,   // the ControllerParameters fail their check()
  kInvalidQpSettings,   // the QP settings fail their check()
  kInvalidJointLimits,  // a robot's joint limits fail their check()
  // A skill's control point (its parameters.control_point) differs from the point its
  // robot's compensated wrench is taken about (WrenchCompensationSettings::about):
  // control_point_rule.hpp.
  kControlPointDiffersFromWrenchReference,
};

[[nodiscard]] constexpr const char* to_string(ConfigurationCheck c) noexcept {
  switch (c) {
    case ConfigurationCheck::kOk: return "ok";
    case ConfigurationCheck::kInvalidParameters: return "the controller parameters fail their check";
    case ConfigurationCheck::kInvalidQpSettings: return "the QP settings fail their check";
    case ConfigurationCheck::kInvalidJointLimits: return "a robot's joint limits fail their check";
    case ConfigurationCheck::kControlPointDiffersFromWrenchReference:
      return "a skill's control point (TCP or flange) differs from the point its robot's wrench is taken about "
             "(WrenchCompensationSettings::about)";
  }
  return "unknown";
}

}  // namespace concerto::control
