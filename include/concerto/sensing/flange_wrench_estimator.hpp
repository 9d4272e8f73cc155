// The wrench at the flange of an arm that reports external joint torques but no wrench (the
// LBR iiwa over Sunrise FRI): tau_ext = J' W solved by a damped pseudo-inverse, tared, low-passed.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "concerto/core/samples_covering.hpp"
#include "concerto/port/wrench.hpp"

namespace concerto {

// Estimation, per sample (all allocation-free, noexcept, O(n) plus one 6 x 6 Cholesky):
//  1. tau = tau_ext - tau_bias (N m), with tau_bias the mean of the finite samples of the
//     first `tare_time_s` (the fewest samples N whose periods cover it, N T >= tare_time_s:
//     a time, whatever the period), taken while the robot is at rest and nothing touches
//     it (sensor offsets and the error of the robot's own dynamic model are what the mean
//     removes; the estimator cannot see a push during the tare, so the caller must ensure
//     rest);
//  2. W_base = argmin |J' W - tau|^2 + lambda^2 |W|^2 = (J J' + lambda^2 I)^-1 J tau, with
//     J the 6 x n flange Jacobian [v; w] (v of the flange origin, both in base coordinates),
//     so W_base = [F; tau] is the wrench at the flange origin in base coordinates;
//  3. W = blockdiag(R', R') W_base in flange coordinates (R: flange axes in base
//     coordinates), the convention of concerto::Wrench (exerted by the environment on the
//     robot, about the flange origin);
//  4. y += alpha (W - y), alpha = 1 - exp(-2 pi f_c T): the exact discretization of
//     dy/dt = 2 pi f_c (W - y) for W held over the sample period T, so that after a step
//     of W at a sample, y_k = W (1 - exp(-2 pi f_c k T)) exactly. The filter runs in
//     flange coordinates: a wrench constant on the tool stays constant while the arm turns.
//
// The damping lambda. With J = V S U' (singular values s_i, left vectors v_i in wrench
// space), W_base = sum_i s_i / (s_i^2 + lambda^2) (u_i' tau) v_i. For a consistent
// tau = J' W the estimate along v_i is the true component times s_i^2 / (s_i^2 + lambda^2),
// so the relative error is at most lambda^2 / (s_min^2 + lambda^2): with the default
// lambda = 0.005 and s_min >= 0.1 (an iiwa away from its singularities), below 0.25 %.
// Near a singularity (s_i -> 0) the gain s_i / (s_i^2 + lambda^2) never exceeds
// 1 / (2 lambda), so |W| <= |tau| / (2 lambda) whatever the configuration (100 N per N m at
// the default); the wrench along the lost direction is then underestimated rather than
// blown up from torque noise. The singular values carry the units of J: metres for the
// columns' linear part, 1 for the angular part, so lambda is "a lever arm in m" for forces.
struct FlangeWrenchEstimatorSettings {
  double damping = 0.005;          // lambda, see above; > 0 and finite
  // s of finite samples averaged for the bias, at least one sample_period_s (0.5 s: the 100
  // samples of the 5 ms default period; 0.1 s is the 100 samples of a 1 ms cycle).
  double tare_time_s = 0.5;
  double cutoff_hz = 10.0;         // low-pass cutoff f_c (Hz), > 0 and finite
  double sample_period_s = 0.005;  // T, the period update() is called at (s), > 0 and finite
};

enum class FlangeWrenchConfigStatus : std::uint8_t {
  kOk,
  kBadDamping,      // damping not finite or not > 0 (0 would make J J' singular at a singularity)
  kBadTareTime,     // tare_time_s not finite, below sample_period_s, or above 2^31 - 1 samples
  kBadCutoff,       // cutoff_hz not finite or not > 0
  kBadPeriod,       // sample_period_s not finite or not > 0
};

[[nodiscard]] constexpr const char* to_string(FlangeWrenchConfigStatus s) noexcept {
  switch (s) {
    case FlangeWrenchConfigStatus::kOk: return "ok";
    case FlangeWrenchConfigStatus::kBadDamping: return "damping not finite or not positive";
    case FlangeWrenchConfigStatus::kBadTareTime:
      return "tare_time_s not finite, shorter than one sample_period_s, or more than 2^31 - 1 samples";
    case FlangeWrenchConfigStatus::kBadCutoff: return "cutoff_hz not finite or not positive";
    case FlangeWrenchConfigStatus::kBadPeriod: return "sample_period_s not finite or not positive";
  }
  return "unknown";
}

enum class FlangeWrenchStatus : std::uint8_t {
  kOk,             // the wrench is the filtered estimate (valid)
  kTaring,         // still averaging the bias: the wrench is zero and invalid
  kNotFinite,      // a NaN or infinity in tau_ext, J or R: the sample is ignored (not
                   // counted in the tare, not fed to the filter); the last estimate is
                   // returned, marked invalid
  kNotConfigured,  // configure() has not succeeded: zero and invalid
};

[[nodiscard]] constexpr const char* to_string(FlangeWrenchStatus s) noexcept {
  switch (s) {
    case FlangeWrenchStatus::kOk: return "ok";
    case FlangeWrenchStatus::kTaring: return "taring (averaging the bias at rest)";
    case FlangeWrenchStatus::kNotFinite: return "input holds a NaN or an infinity, sample ignored";
    case FlangeWrenchStatus::kNotConfigured: return "not configured";
  }
  return "unknown";
}

struct FlangeWrenchEstimate {
  Wrench wrench;  // flange coordinates, about the flange origin; valid only with kOk; never NaN
  FlangeWrenchStatus status = FlangeWrenchStatus::kNotConfigured;
};

// kDof: the joint count (the Jacobian's columns). Holds a few hundred bytes, no heap.
template <int kDof>
class FlangeWrenchEstimator {
 public:
  static_assert(kDof > 0, "a robot has at least one joint");
  using Jacobian = Eigen::Matrix<double, 6, kDof>;
  using JointVector = Eigen::Matrix<double, kDof, 1>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  // Validates and stores the settings and starts a tare. Not meant for the cycle only
  // because a failed configuration must stop the start-up, but it is allocation-free too.
  [[nodiscard]] FlangeWrenchConfigStatus configure(const FlangeWrenchEstimatorSettings& s) noexcept {
    configured_ = false;
    if (!std::isfinite(s.damping) || !(s.damping > 0.0)) return FlangeWrenchConfigStatus::kBadDamping;
    if (!std::isfinite(s.cutoff_hz) || !(s.cutoff_hz > 0.0)) return FlangeWrenchConfigStatus::kBadCutoff;
    if (!std::isfinite(s.sample_period_s) || !(s.sample_period_s > 0.0)) return FlangeWrenchConfigStatus::kBadPeriod;
    // The tare needs the period: checked after it.
    if (!std::isfinite(s.tare_time_s) || !(s.tare_time_s >= s.sample_period_s)) {
      return FlangeWrenchConfigStatus::kBadTareTime;
    }
    const double samples = samples_covering(s.tare_time_s, s.sample_period_s);  // N T >= tare_time_s
    if (samples > static_cast<double>(std::numeric_limits<int>::max())) return FlangeWrenchConfigStatus::kBadTareTime;
    tare_samples_ = static_cast<int>(samples);
    settings_ = s;
    alpha_ = 1.0 - std::exp(-2.0 * kPi * s.cutoff_hz * s.sample_period_s);
    configured_ = true;
    retare();
    return FlangeWrenchConfigStatus::kOk;
  }

  // Forgets the bias and the filter state: the next tare_sample_count() finite samples
  // (tare_time_s; robot at rest) are averaged again.
  void retare() noexcept {
    bias_sum_.setZero();
    bias_.setZero();
    tare_count_ = 0;
    filtered_.setZero();
  }

  // One sample: external joint torques (N m), the flange Jacobian (6 x kDof, rows [v; w],
  // base coordinates; a wider Jacobian such as ChainKinematics<N>::flange_jacobian() with
  // N > kDof is not accepted: pass its leftCols<kDof>()), the flange rotation (columns:
  // flange axes in base coordinates) and the sample's time stamp (ns, monotonic clock).
  template <typename TauDerived, typename JacobianDerived>
  [[nodiscard]] FlangeWrenchEstimate update(const Eigen::MatrixBase<TauDerived>& tau_ext,
                                            const Eigen::MatrixBase<JacobianDerived>& jacobian,
                                            const Eigen::Matrix3d& flange_rotation,
                                            std::int64_t stamp_ns) noexcept {
    static_assert(TauDerived::RowsAtCompileTime == kDof && TauDerived::ColsAtCompileTime == 1,
                  "tau_ext must be a kDof x 1 vector");
    static_assert(JacobianDerived::RowsAtCompileTime == 6 && JacobianDerived::ColsAtCompileTime == kDof,
                  "the flange Jacobian must be 6 x kDof");
    FlangeWrenchEstimate out;
    out.wrench.stamp_ns = stamp_ns;
    if (!configured_) return out;  // kNotConfigured, zero, invalid
    if (!tau_ext.allFinite() || !jacobian.allFinite() || !flange_rotation.allFinite()) {
      out.status = FlangeWrenchStatus::kNotFinite;
      if (tared()) {
        out.wrench.force = filtered_.template head<3>();
        out.wrench.torque = filtered_.template tail<3>();
      }
      return out;
    }
    if (!tared()) {
      bias_sum_ += tau_ext;
      if (++tare_count_ == tare_samples_) {
        bias_ = bias_sum_ / static_cast<double>(tare_samples_);
        filtered_.setZero();  // at rest: the tared wrench is zero, the filter starts there
      }
      out.status = FlangeWrenchStatus::kTaring;
      return out;
    }
    const JointVector tau = tau_ext - bias_;
    const Vector6 w_base = damped_wrench(jacobian, tau, settings_.damping);
    Vector6 w_flange;
    w_flange.template head<3>().noalias() = flange_rotation.transpose() * w_base.template head<3>();
    w_flange.template tail<3>().noalias() = flange_rotation.transpose() * w_base.template tail<3>();
    filtered_ += alpha_ * (w_flange - filtered_);
    out.wrench.force = filtered_.template head<3>();
    out.wrench.torque = filtered_.template tail<3>();
    out.wrench.valid = true;
    out.status = FlangeWrenchStatus::kOk;
    return out;
  }

  // The same with the joint torques as a JointState holds them (N m).
  template <typename JacobianDerived>
  [[nodiscard]] FlangeWrenchEstimate update(const std::array<double, kDof>& tau_ext,
                                            const Eigen::MatrixBase<JacobianDerived>& jacobian,
                                            const Eigen::Matrix3d& flange_rotation,
                                            std::int64_t stamp_ns) noexcept {
    return update(Eigen::Map<const JointVector>(tau_ext.data()), jacobian, flange_rotation, stamp_ns);
  }

  // Step 2 alone, unfiltered and untared: (J J' + lambda^2 I)^-1 J tau in the coordinates
  // of J (base), [F (N); tau (N m)] at the flange origin. |result| <= |tau| / (2 lambda).
  template <typename JacobianDerived, typename TauDerived>
  [[nodiscard]] static Vector6 damped_wrench(const Eigen::MatrixBase<JacobianDerived>& jacobian,
                                             const Eigen::MatrixBase<TauDerived>& tau, double damping) noexcept {
    Eigen::Matrix<double, 6, 6> normal;
    normal.noalias() = jacobian * jacobian.transpose();
    normal.diagonal().array() += damping * damping;
    Vector6 rhs;
    rhs.noalias() = jacobian * tau;
    // J J' + lambda^2 I is symmetric positive definite for lambda > 0: Cholesky, fixed size.
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(normal);
    return llt.solve(rhs);
  }

  [[nodiscard]] bool configured() const noexcept { return configured_; }
  [[nodiscard]] bool tared() const noexcept { return configured_ && tare_count_ >= tare_samples_; }
  // The samples the tare averages (tare_time_s over sample_period_s, rounded up), and those
  // it has taken so far.
  [[nodiscard]] int tare_sample_count() const noexcept { return tare_samples_; }
  [[nodiscard]] int tare_samples_seen() const noexcept { return tare_count_; }
  // The joint-torque bias removed from every sample (N m), zero until tared.
  [[nodiscard]] const JointVector& bias() const noexcept { return bias_; }
  // The filter's gain per sample, 1 - exp(-2 pi f_c T).
  [[nodiscard]] double alpha() const noexcept { return alpha_; }
  [[nodiscard]] const FlangeWrenchEstimatorSettings& settings() const noexcept { return settings_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;

  FlangeWrenchEstimatorSettings settings_;
  bool configured_ = false;
  double alpha_ = 1.0;
  int tare_samples_ = 1;  // from tare_time_s and sample_period_s at configure()
  int tare_count_ = 0;
  JointVector bias_sum_ = JointVector::Zero();
  JointVector bias_ = JointVector::Zero();
  Vector6 filtered_ = Vector6::Zero();  // flange coordinates, [F (N); tau (N m)]
};

}  // namespace concerto
