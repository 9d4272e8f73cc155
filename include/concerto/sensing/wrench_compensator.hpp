// The wrench the skills read: a raw sensor wrench with the sensor's bias and the payload's
// weight removed, at the TCP in cell coordinates, from this cycle's frames.
#pragma once

#include <atomic>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/core/frame.hpp"
#include "concerto/kinematics/chain_frames.hpp"
#include "concerto/port/wrench.hpp"
#include "concerto/sensing/payload.hpp"

namespace concerto {

enum class WrenchCompensationStatus : std::uint8_t {
  kOk,          // the wrench is compensated (valid)
  kTared,       // this sample became the bias: the wrench is zero, valid
  kInvalid,     // the raw wrench is marked invalid: passed on invalid, nothing tared
  kNotFinite,   // a NaN or infinity in the raw wrench or the frames: zero and invalid
};

[[nodiscard]] constexpr const char* to_string(WrenchCompensationStatus s) noexcept {
  switch (s) {
    case WrenchCompensationStatus::kOk: return "ok";
    case WrenchCompensationStatus::kTared: return "tared at this sample (bias recorded, wrench zero)";
    case WrenchCompensationStatus::kInvalid: return "the raw wrench is invalid";
    case WrenchCompensationStatus::kNotFinite: return "the raw wrench or the frames hold a NaN or an infinity";
  }
  return "unknown";
}

struct CompensatedWrench {
  // force (N) and torque (N m) about the TCP origin (the flange's with
  // WrenchReference::kFlange), both in cell coordinates; exerted by the environment on the
  // robot (concerto::Wrench's sign); stamp and validity of the raw one.
  Wrench wrench;
  WrenchCompensationStatus status = WrenchCompensationStatus::kInvalid;
};

// Per cycle, after the robot's kinematics (RT: no heap, no locks, O(1), about 120 flops):
//  1. W_s = raw - bias, in sensor axes about the sensor origin (bias: the tare, constant
//     in the sensor frame: a strain-gauge offset turns with the sensor);
//  2. in cell coordinates with R_s = R_flange R_sensor and p_s the sensor origin:
//     F = R_s F_s, tau_s = R_s tau_s;
//  3. the payload's weight, unless load_compensated_by_robot: F -= m g and
//     tau_s -= (p_com - p_s) x m g, with p_com the centre of mass in cell coordinates (the
//     payload hangs on the sensor: its weight reads as an environment force m g at p_com);
//  4. the torque about the TCP: tau = tau_s - (p_tcp - p_s) x F (about the flange origin
//     instead with settings.about == WrenchReference::kFlange).
// Tare: request_tare() (any thread, lock-free) asks the next compute() to take its sample
// as the bias, with the payload's weight at that pose (from the model) removed first, so
// only the sensor's offset is recorded: the robot must be still and untouched then.
// tare_now() does the same at once for a caller that owns the cycle (not concurrently with compute()).
class WrenchCompensator {
 public:
  WrenchCompensator() noexcept = default;
  // Copies (configuration, not RT) carry the settings, the bias and a pending request.
  WrenchCompensator(const WrenchCompensator& other) noexcept
      : settings_(other.settings_), bias_(other.bias_), tare_requested_(other.tare_pending()) {}
  WrenchCompensator& operator=(const WrenchCompensator& other) noexcept {
    settings_ = other.settings_;
    bias_ = other.bias_;
    tare_requested_.store(other.tare_pending(), std::memory_order_release);
    return *this;
  }

  [[nodiscard]] WrenchCompensationConfigStatus configure(const WrenchCompensationSettings& settings) noexcept {
    const WrenchCompensationConfigStatus status = check(settings);
    if (status == WrenchCompensationConfigStatus::kOk) settings_ = settings;
    return status;
  }
  [[nodiscard]] const WrenchCompensationSettings& settings() const noexcept { return settings_; }

  void request_tare() noexcept { tare_requested_.store(true, std::memory_order_release); }
  [[nodiscard]] bool tare_pending() const noexcept { return tare_requested_.load(std::memory_order_acquire); }
  // The bias in sensor axes ([F (N); tau (N m) about the sensor origin]); zero until a tare.
  [[nodiscard]] const Eigen::Matrix<double, 6, 1>& bias() const noexcept { return bias_; }
  void clear_bias() noexcept { bias_.setZero(); }

  // raw: the sensor's wrench (sensor axes, about the sensor origin); flange and tcp: this
  // cycle's flange and TCP poses in the cell frame.
  [[nodiscard]] CompensatedWrench compute(const Wrench& raw, const Frame& flange, const Frame& tcp) noexcept {
    CompensatedWrench out;
    out.wrench.stamp_ns = raw.stamp_ns;
    if (!raw.valid) {
      out.status = WrenchCompensationStatus::kInvalid;
      return out;
    }
    if (!raw.force.allFinite() || !raw.torque.allFinite() || !finite(flange) || !finite(tcp)) {
      out.status = WrenchCompensationStatus::kNotFinite;
      return out;
    }
    const Eigen::Matrix3d r_s = flange.rotation * settings_.sensor_in_flange.rotation;
    const Eigen::Vector3d p_s = flange.apply(settings_.sensor_in_flange.origin);
    if (tare_requested_.exchange(false, std::memory_order_acq_rel)) {
      // The raw reading minus the payload's weight at this pose, back in sensor axes.
      Eigen::Vector3d f = raw.force;
      Eigen::Vector3d t = raw.torque;
      if (removes_payload()) {
        const Eigen::Vector3d weight = settings_.payload.mass * settings_.gravity;
        const Eigen::Vector3d lever = flange.apply(settings_.payload.center_of_mass) - p_s;
        f -= r_s.transpose() * weight;
        t -= r_s.transpose() * lever.cross(weight);
      }
      bias_ << f, t;
      out.wrench.valid = true;
      out.status = WrenchCompensationStatus::kTared;
      return out;
    }
    Eigen::Vector3d force = r_s * (raw.force - bias_.head<3>());
    Eigen::Vector3d torque = r_s * (raw.torque - bias_.tail<3>());
    if (removes_payload()) {
      const Eigen::Vector3d weight = settings_.payload.mass * settings_.gravity;
      const Eigen::Vector3d lever = flange.apply(settings_.payload.center_of_mass) - p_s;
      force -= weight;
      torque -= lever.cross(weight);
    }
    out.wrench.force = force;
    const Eigen::Vector3d& reference = settings_.about == WrenchReference::kTcp ? tcp.origin : flange.origin;
    out.wrench.torque = torque - (reference - p_s).cross(force);
    out.wrench.valid = true;
    out.status = WrenchCompensationStatus::kOk;
    return out;
  }
  template <int kMaxDof>
  [[nodiscard]] CompensatedWrench compute(const Wrench& raw, const ChainFrames<kMaxDof>& frames) noexcept {
    return compute(raw, frames.flange(), frames.tool());
  }

  // Records the bias from `raw` at once (see request_tare()); the status compute() gives.
  [[nodiscard]] WrenchCompensationStatus tare_now(const Wrench& raw, const Frame& flange) noexcept {  // not RT-concurrent
    request_tare();
    const CompensatedWrench r = compute(raw, flange, flange);
    if (r.status != WrenchCompensationStatus::kTared) tare_requested_.store(false, std::memory_order_release);
    return r.status;
  }

 private:
  [[nodiscard]] bool removes_payload() const noexcept {
    return !settings_.load_compensated_by_robot && settings_.payload.mass != 0.0;
  }
  [[nodiscard]] static bool finite(const Frame& f) noexcept { return f.rotation.allFinite() && f.origin.allFinite(); }

  WrenchCompensationSettings settings_;
  Eigen::Matrix<double, 6, 1> bias_ = Eigen::Matrix<double, 6, 1>::Zero();
  std::atomic<bool> tare_requested_{false};
};

}  // namespace concerto
