// The iiwa flange wrench estimated from external joint torques (FlangeWrenchEstimator):
// known wrenches recovered through tau = J' W on seeded random configurations away from
// singularities, the tare, the low-pass against its closed form, the damped estimate near a
// singularity, non-finite input, and no heap.

#include "concerto/sensing/flange_wrench_estimator.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "support/allocation_counter.hpp"

namespace concerto {
namespace {

using Estimator = FlangeWrenchEstimator<7>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector7 = Eigen::Matrix<double, 7, 1>;
using Jacobian = Eigen::Matrix<double, 6, 7>;

// "Away from singularities": the smallest singular value of the 6 x 7 flange Jacobian at
// least 0.1 (its units: m for the force directions). With the default damping 0.005 the
// estimator's error bound there is lambda^2 / (s^2 + lambda^2) < 0.25 %, four times inside
// the 1 % the issue asks for.
constexpr double kMinSingularValue = 0.1;
constexpr double kRecoveryTolerance = 0.01;  // relative to |W|

ChainKinematics<7> iiwa() {
  ChainKinematics<7> k;
  EXPECT_EQ(k.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  return k;
}

double smallest_singular_value(const Jacobian& j) {
  return Eigen::JacobiSVD<Jacobian>(j).singularValues()(5);
}

// A configuration uniform inside 95 % of the joint ranges.
Vector7 random_configuration(std::mt19937_64& rng) {
  Vector7 q;
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    std::uniform_real_distribution<double> u(0.95 * s->lower, 0.95 * s->upper);
    q[j] = u(rng);
  }
  return q;
}

// A wrench in flange coordinates: forces up to 50 N, torques up to 10 N m per axis.
Vector6 random_wrench(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> f(-50.0, 50.0);
  std::uniform_real_distribution<double> t(-10.0, 10.0);
  Vector6 w;
  w << f(rng), f(rng), f(rng), t(rng), t(rng), t(rng);
  return w;
}

// The joint torques a flange-frame wrench causes: tau = J' [R F; R tau].
Vector7 joint_torques(const ChainKinematics<7>& k, const Vector6& w_flange) {
  const Eigen::Matrix3d& r = k.flange().rotation;
  Vector6 w_base;
  w_base << r * w_flange.head<3>(), r * w_flange.tail<3>();
  return k.flange_jacobian().transpose() * w_base;
}

Vector6 as_vector(const Wrench& w) { return w.vector(); }

// A tare of `tare_samples` samples at the period: tare_time_s = tare_samples x period_s.
FlangeWrenchEstimatorSettings settings(int tare_samples = 1, double cutoff_hz = 10.0, double period_s = 0.005) {
  FlangeWrenchEstimatorSettings s;
  s.tare_time_s = tare_samples * period_s;
  s.cutoff_hz = cutoff_hz;
  s.sample_period_s = period_s;
  return s;
}

TEST(FlangeWrenchEstimator, ConfigurationIsValidated) {
  Estimator e;
  FlangeWrenchEstimatorSettings s;
  s.damping = 0.0;
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadDamping);
  s.damping = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadDamping);
  s = {};
  for (const double bad : {0.0, -0.1, 0.0049, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    s.tare_time_s = bad;  // not finite, or shorter than one 5 ms sample: no sample to average
    EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadTareTime) << bad;
  }
  EXPECT_STREQ(to_string(FlangeWrenchConfigStatus::kBadTareTime),
               "tare_time_s not finite, shorter than one sample_period_s, or more than 2^31 - 1 samples");
  s.tare_time_s = 1e8;  // 2e10 samples: beyond the count
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadTareTime);
  s.tare_time_s = 0.005;  // one period: one sample
  ASSERT_EQ(e.configure(s), FlangeWrenchConfigStatus::kOk);
  EXPECT_EQ(e.tare_sample_count(), 1);
  s = {};  // the defaults: 0.5 s at 5 ms, the 100 samples of before
  ASSERT_EQ(e.configure(s), FlangeWrenchConfigStatus::kOk);
  EXPECT_EQ(e.tare_sample_count(), 100);
  s.sample_period_s = std::numeric_limits<double>::quiet_NaN();  // the period is checked before the tare that needs it
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadPeriod);
  s = {};
  s.cutoff_hz = -1.0;
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadCutoff);
  s.cutoff_hz = std::numeric_limits<double>::infinity();
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadCutoff);
  s = {};
  s.sample_period_s = 0.0;
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kBadPeriod);
  EXPECT_FALSE(e.configured());
  // Unconfigured: zero, invalid, said so.
  const FlangeWrenchEstimate r = e.update(Vector7::Zero(), Jacobian::Identity(), Eigen::Matrix3d::Identity(), 7);
  EXPECT_EQ(r.status, FlangeWrenchStatus::kNotConfigured);
  EXPECT_FALSE(r.wrench.valid);
  EXPECT_EQ(r.wrench.vector(), Vector6::Zero());
  s = {};
  EXPECT_EQ(e.configure(s), FlangeWrenchConfigStatus::kOk);
  EXPECT_NEAR(e.alpha(), 1.0 - std::exp(-2.0 * M_PI * 10.0 * 0.005), 1e-15);
}

// The damped pseudo-inverse alone and the whole estimator (tared on a zero wrench, filter
// settled) on 2000 seeded configurations, those with s_min >= 0.1 kept.
TEST(FlangeWrenchEstimator, RecoversKnownWrenchesAwayFromSingularities) {
  ChainKinematics<7> k = iiwa();
  std::mt19937_64 rng(20240607);
  int kept = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector7 q = random_configuration(rng);
    k.update(q);
    const Jacobian& j = k.flange_jacobian();
    const double s_min = smallest_singular_value(j);
    if (s_min < kMinSingularValue) continue;
    ++kept;
    const Vector6 w = random_wrench(rng);
    const Vector7 tau = joint_torques(k, w);

    // Raw: base coordinates, against the stated bound lambda^2 / (s_min^2 + lambda^2).
    const double lambda = FlangeWrenchEstimatorSettings{}.damping;
    const Eigen::Matrix3d& r = k.flange().rotation;
    Vector6 w_base;
    w_base << r * w.head<3>(), r * w.tail<3>();
    const Vector6 raw = Estimator::damped_wrench(j, tau, lambda);
    const double raw_error = (raw - w_base).norm() / w.norm();
    ASSERT_LE(raw_error, lambda * lambda / (s_min * s_min + lambda * lambda) + 1e-12) << "trial " << trial;

    // The estimator: tare on the robot at rest, then the wrench held for 200 samples (the
    // filter's remaining error (1 - alpha)^200 ~ 1e-27).
    Estimator e;
    ASSERT_EQ(e.configure(settings(1)), FlangeWrenchConfigStatus::kOk);
    ASSERT_EQ(e.update(Vector7::Zero(), j, r, 0).status, FlangeWrenchStatus::kTaring);
    FlangeWrenchEstimate est;
    for (int n = 1; n <= 200; ++n) est = e.update(tau, j, r, n);
    ASSERT_EQ(est.status, FlangeWrenchStatus::kOk);
    ASSERT_TRUE(est.wrench.valid);
    EXPECT_EQ(est.wrench.stamp_ns, 200);
    const double error = (as_vector(est.wrench) - w).norm() / w.norm();
    worst = std::max(worst, error);
    ASSERT_LE(error, kRecoveryTolerance) << "trial " << trial << ", s_min " << s_min;
    // In base coordinates it is the wrench the test applied there.
    ASSERT_LE((as_vector(est.wrench.in_base(r)) - w_base).norm() / w.norm(), kRecoveryTolerance);
  }
  EXPECT_GE(kept, 1000) << "too few configurations pass the singularity criterion to mean anything";
  std::printf("%d of 2000 configurations with s_min >= %.2f; worst relative error %.2e\n", kept, kMinSingularValue,
              worst);
}

// The torque is taken about the flange origin: a force F at a tool point p (flange
// coordinates) seen through that point's own Jacobian gives [F; p x F] at the flange.
TEST(FlangeWrenchEstimator, AForceOnAToolPointIsAWrenchAboutTheFlangeOrigin) {
  ChainKinematics<7> k = iiwa();
  std::mt19937_64 rng(7);
  const Eigen::Vector3d tool(0.02, -0.03, 0.15);  // m, flange coordinates
  int checked = 0;
  while (checked < 50) {
    const Vector7 q = random_configuration(rng);
    k.update(q);
    if (smallest_singular_value(k.flange_jacobian()) < kMinSingularValue) continue;
    ++checked;
    const Eigen::Matrix3d& r = k.flange().rotation;
    const Eigen::Vector3d tip = k.flange().apply(tool);
    ChainKinematics<7>::Jacobian j_tip;
    k.point_jacobian(6, tip, j_tip);
    const Eigen::Vector3d f_flange(12.0, -5.0, 30.0);  // N, flange coordinates
    const Vector7 tau = j_tip.topRows<3>().transpose() * (r * f_flange);
    Estimator e;
    ASSERT_EQ(e.configure(settings(1)), FlangeWrenchConfigStatus::kOk);
    (void)e.update(Vector7::Zero(), k.flange_jacobian(), r, 0);
    FlangeWrenchEstimate est;
    for (int n = 0; n < 200; ++n) est = e.update(tau, k.flange_jacobian(), r, n);
    Vector6 expected;
    expected << f_flange, tool.cross(f_flange);
    EXPECT_LE((as_vector(est.wrench) - expected).norm(), kRecoveryTolerance * expected.norm()) << checked;
  }
}

// The bias: a constant joint-torque offset (sensor offsets, model error) averaged at rest
// over noisy samples, then removed from every sample whatever the configuration.
TEST(FlangeWrenchEstimator, TheTareRemovesAConstantJointTorqueBias) {
  ChainKinematics<7> k = iiwa();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> b(-3.0, 3.0);
  Vector7 bias;
  for (int j = 0; j < 7; ++j) bias[j] = b(rng);
  const int kTare = 50;
  Estimator e;
  ASSERT_EQ(e.configure(settings(kTare)), FlangeWrenchConfigStatus::kOk);
  // At rest in one configuration, with +-0.2 N m of alternating noise that averages to 0.
  Vector7 q = random_configuration(rng);
  k.update(q);
  for (int n = 0; n < kTare; ++n) {
    const Vector7 noisy = bias + Vector7::Constant(n % 2 == 0 ? 0.2 : -0.2);
    const FlangeWrenchEstimate r = e.update(noisy, k.flange_jacobian(), k.flange().rotation, n);
    EXPECT_EQ(r.status, FlangeWrenchStatus::kTaring) << n;
    EXPECT_FALSE(r.wrench.valid);
    EXPECT_EQ(r.wrench.vector(), Vector6::Zero());
    EXPECT_EQ(e.tared(), n + 1 == kTare);
  }
  EXPECT_LE((e.bias() - bias).norm(), 1e-12);
  // Then elsewhere, with a wrench on it: recovered within 1 %, and without the tare the
  // same torques would have been well off (so the check can fail).
  int checked = 0;
  while (checked < 20) {
    q = random_configuration(rng);
    k.update(q);
    if (smallest_singular_value(k.flange_jacobian()) < kMinSingularValue) continue;
    ++checked;
    const Vector6 w = random_wrench(rng);
    const Vector7 tau = joint_torques(k, w) + bias;
    FlangeWrenchEstimate est;
    for (int n = 0; n < 200; ++n) est = e.update(tau, k.flange_jacobian(), k.flange().rotation, n);
    ASSERT_EQ(est.status, FlangeWrenchStatus::kOk);
    EXPECT_LE((as_vector(est.wrench) - w).norm(), kRecoveryTolerance * w.norm()) << checked;
    const Eigen::Matrix3d& r = k.flange().rotation;
    Vector6 w_base;
    w_base << r * w.head<3>(), r * w.tail<3>();
    const Vector6 untared = Estimator::damped_wrench(k.flange_jacobian(), tau, 0.005);
    EXPECT_GT((untared - w_base).norm(), 0.01 * w.norm()) << "the bias would not have mattered";
  }
  // retare() starts over.
  e.retare();
  EXPECT_FALSE(e.tared());
  EXPECT_EQ(e.update(bias, k.flange_jacobian(), k.flange().rotation, 0).status, FlangeWrenchStatus::kTaring);
}

// The tare is a time, not a sample count: 0.1 s averaged at a sample period of 1, 2 and 4 ms
// (100, 50 and 25 samples), and at 3 ms, which does not divide it, the fewest samples that
// cover it (34: 102 ms; 33 would be 99 ms). Each sample's torques differ, so the bias is the
// mean of exactly the samples of the tare: the first estimate comes at the first sample after
// tare_time_s (rounded up to the period), and the bias is the mean of all before it.
// (Counted in samples, as tare_samples = 100 was, the tare would have spanned 0.1, 0.2,
// 0.4 and 0.3 s.)
TEST(FlangeWrenchEstimator, TheTareSpansTheConfiguredTimeAtEverySamplePeriod) {
  ChainKinematics<7> k = iiwa();
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.9, 0.1;
  k.update(q);
  constexpr double kTareTime = 0.1;  // s
  for (const double period : {0.001, 0.002, 0.004, 0.003}) {
    SCOPED_TRACE(testing::Message() << "sample period " << period << " s");
    FlangeWrenchEstimatorSettings s;
    s.tare_time_s = kTareTime;
    s.sample_period_s = period;
    Estimator e;
    ASSERT_EQ(e.configure(s), FlangeWrenchConfigStatus::kOk);
    const auto period_ns = static_cast<std::int64_t>(std::llround(period * 1e9));
    Vector7 sum = Vector7::Zero();
    int samples = 0;
    std::int64_t first_estimate_ns = -1;
    for (int n = 0; n < 200 && first_estimate_ns < 0; ++n) {
      Vector7 tau;
      for (int j = 0; j < 7; ++j) tau[j] = 0.5 + 0.01 * n + 0.1 * j;  // a drift: only the right samples give the mean
      const FlangeWrenchEstimate r = e.update(tau, k.flange_jacobian(), k.flange().rotation, n * period_ns);
      if (r.status == FlangeWrenchStatus::kOk) {
        first_estimate_ns = r.wrench.stamp_ns;
      } else {
        ASSERT_EQ(r.status, FlangeWrenchStatus::kTaring);
        sum += tau;
        ++samples;
      }
    }
    ASSERT_GE(first_estimate_ns, 0) << "never tared";
    // The samples at 0, T, ..., (N - 1) T: a span of N T, at least the configured time and
    // less than one period more.
    const double span = static_cast<double>(first_estimate_ns) * 1e-9;
    EXPECT_GE(span, kTareTime - 1e-12);
    EXPECT_LT(span, kTareTime + period);
    EXPECT_EQ(samples, e.tare_sample_count());
    EXPECT_EQ(samples, e.tare_samples_seen());
    EXPECT_LE((e.bias() - sum / samples).norm(), 1e-12);
  }
  // The counts, stated: 0.1 s / T where T divides it, rounded up where it does not.
  for (const auto& [period, count] : {std::pair{0.001, 100}, std::pair{0.002, 50}, std::pair{0.004, 25}, std::pair{0.003, 34}}) {
    FlangeWrenchEstimatorSettings s;
    s.tare_time_s = kTareTime;
    s.sample_period_s = period;
    Estimator e;
    ASSERT_EQ(e.configure(s), FlangeWrenchConfigStatus::kOk);
    EXPECT_EQ(e.tare_sample_count(), count) << period;
  }
}

// The low-pass: a step of W at the first sample after the tare gives, at the k-th sample,
// W (1 - exp(-2 pi f_c k T)) (the closed form of the first-order lag sampled at t = k T).
TEST(FlangeWrenchEstimator, TheLowPassStepResponseIsItsClosedForm) {
  ChainKinematics<7> k = iiwa();
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.9, 0.1;
  k.update(q);
  ASSERT_GE(smallest_singular_value(k.flange_jacobian()), kMinSingularValue);
  const double fc = 5.0;    // Hz
  const double t = 0.002;   // s
  Estimator e;
  ASSERT_EQ(e.configure(settings(10, fc, t)), FlangeWrenchConfigStatus::kOk);
  for (int n = 0; n < 10; ++n) (void)e.update(Vector7::Zero(), k.flange_jacobian(), k.flange().rotation, n);
  ASSERT_TRUE(e.tared());
  Vector6 w;
  w << 10.0, -20.0, 5.0, 1.0, 2.0, -0.5;
  const Vector7 tau = joint_torques(k, w);
  // The settled value (what the filter tends to) is the unfiltered estimate.
  const Eigen::Matrix3d& r = k.flange().rotation;
  const Vector6 raw_base = Estimator::damped_wrench(k.flange_jacobian(), tau, 0.005);
  Vector6 settled;
  settled << r.transpose() * raw_base.head<3>(), r.transpose() * raw_base.tail<3>();
  bool crossed_63 = false;
  for (int n = 1; n <= 400; ++n) {
    const FlangeWrenchEstimate est = e.update(tau, k.flange_jacobian(), r, n);
    const Vector6 expected = settled * (1.0 - std::exp(-2.0 * M_PI * fc * n * t));
    ASSERT_LE((as_vector(est.wrench) - expected).norm(), 1e-12 * settled.norm()) << "sample " << n;
    // One time constant 1 / (2 pi f_c) = 31.8 ms = 15.9 samples: 63 % between 15 and 16.
    if (n == 15) {
      EXPECT_LT(est.wrench.vector().norm(), (1.0 - std::exp(-1.0)) * settled.norm());
    }
    if (n == 16) crossed_63 = est.wrench.vector().norm() > (1.0 - std::exp(-1.0)) * settled.norm();
  }
  EXPECT_TRUE(crossed_63);
}

// Near the stretched-out singularity (joints 2, 4, 6 at zero: the axes of 1, 3, 5, 7 line
// up) the undamped solution would be unbounded; the damped one stays within
// |tau| / (2 lambda) and still recovers the part of W the arm can feel.
TEST(FlangeWrenchEstimator, NearASingularityTheDampedEstimateStaysBounded) {
  ChainKinematics<7> k = iiwa();
  const double lambda = FlangeWrenchEstimatorSettings{}.damping;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  for (const double eps : {0.0, 1e-6, 1e-4, 1e-3}) {
    SCOPED_TRACE(eps);
    Vector7 q;
    q << 0.4, eps, -0.3, eps, 0.7, eps, 0.2;
    k.update(q);
    const Jacobian& j = k.flange_jacobian();
    Eigen::JacobiSVD<Jacobian> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
    ASSERT_LT(svd.singularValues()(5), 1e-2) << "not near a singularity";
    for (int trial = 0; trial < 100; ++trial) {
      // Arbitrary torques (noise, not a consistent J' W): bounded.
      Vector7 tau;
      for (int i = 0; i < 7; ++i) tau[i] = 10.0 * noise(rng);
      const Vector6 w = Estimator::damped_wrench(j, tau, lambda);
      ASSERT_TRUE(w.allFinite());
      ASSERT_LE(w.norm(), tau.norm() / (2.0 * lambda) * (1.0 + 1e-9));
      // A wrench along the well-conditioned left singular vectors (s >= 0.1): recovered.
      Vector6 w_true = Vector6::Zero();
      for (int i = 0; i < 6; ++i) {
        if (svd.singularValues()(i) >= kMinSingularValue) w_true += 20.0 * noise(rng) * svd.matrixU().col(i);
      }
      const Vector7 consistent = j.transpose() * w_true;
      const Vector6 w_est = Estimator::damped_wrench(j, consistent, lambda);
      ASSERT_LE((w_est - w_true).norm(), kRecoveryTolerance * w_true.norm());
    }
    // The whole estimator as well: finite, valid, bounded.
    Estimator e;
    ASSERT_EQ(e.configure(settings(1)), FlangeWrenchConfigStatus::kOk);
    (void)e.update(Vector7::Zero(), j, k.flange().rotation, 0);
    const Vector7 tau = Vector7::Constant(3.0);
    FlangeWrenchEstimate est;
    for (int n = 0; n < 200; ++n) est = e.update(tau, j, k.flange().rotation, n);
    EXPECT_EQ(est.status, FlangeWrenchStatus::kOk);
    EXPECT_TRUE(est.wrench.vector().allFinite());
    EXPECT_LE(est.wrench.vector().norm(), tau.norm() / (2.0 * lambda) * (1.0 + 1e-9));
  }
}

// A NaN or infinity anywhere: the status says so, the wrench is never NaN, the sample
// counts neither in the tare nor in the filter.
TEST(FlangeWrenchEstimator, NonFiniteInputGivesTheStatusNeverANaNWrench) {
  ChainKinematics<7> k = iiwa();
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.9, 0.1;
  k.update(q);
  const Jacobian& j = k.flange_jacobian();
  const Eigen::Matrix3d& r = k.flange().rotation;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Estimator e;
  Estimator twin;  // fed the same samples without the non-finite ones
  ASSERT_EQ(e.configure(settings(3)), FlangeWrenchConfigStatus::kOk);
  ASSERT_EQ(twin.configure(settings(3)), FlangeWrenchConfigStatus::kOk);
  Vector7 bad = Vector7::Constant(0.5);
  bad[2] = nan;
  // During the tare.
  FlangeWrenchEstimate r0 = e.update(bad, j, r, 0);
  EXPECT_EQ(r0.status, FlangeWrenchStatus::kNotFinite);
  EXPECT_TRUE(r0.wrench.vector().allFinite());
  EXPECT_FALSE(r0.wrench.valid);
  EXPECT_EQ(e.tare_samples_seen(), 0);
  for (int n = 0; n < 3; ++n) {
    (void)e.update(Vector7::Constant(0.5), j, r, n);
    (void)twin.update(Vector7::Constant(0.5), j, r, n);
  }
  ASSERT_TRUE(e.tared());
  EXPECT_EQ(e.bias(), twin.bias());
  // After it: in the torques, in the Jacobian, in the rotation; NaN and infinity.
  Vector6 w;
  w << 3.0, 4.0, -6.0, 0.5, -0.2, 0.1;
  const Vector7 tau = joint_torques(k, w) + Vector7::Constant(0.5);
  Jacobian bad_j = j;
  bad_j(4, 3) = inf;
  Eigen::Matrix3d bad_r = r;
  bad_r(1, 1) = nan;
  Vector7 inf_tau = tau;
  inf_tau[6] = -inf;
  for (int n = 0; n < 40; ++n) {
    const FlangeWrenchEstimate good = e.update(tau, j, r, n);
    const FlangeWrenchEstimate good_twin = twin.update(tau, j, r, n);
    ASSERT_EQ(good.status, FlangeWrenchStatus::kOk);
    ASSERT_EQ(as_vector(good.wrench), as_vector(good_twin.wrench)) << "a non-finite sample leaked into the filter";
    const FlangeWrenchEstimate faulty[] = {e.update(bad, j, r, n), e.update(tau, bad_j, r, n),
                                           e.update(tau, j, bad_r, n), e.update(inf_tau, j, r, n)};
    for (const FlangeWrenchEstimate& f : faulty) {
      ASSERT_EQ(f.status, FlangeWrenchStatus::kNotFinite);
      ASSERT_FALSE(f.wrench.valid);
      ASSERT_TRUE(f.wrench.vector().allFinite());
      ASSERT_EQ(as_vector(f.wrench), as_vector(good.wrench)) << "the last estimate, held";
      ASSERT_EQ(f.wrench.check(n, 1000), SampleStatus::kInvalid);
    }
  }
}

TEST(FlangeWrenchEstimator, TakesAJointStatesArray) {
  ChainKinematics<7> k = iiwa();
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.9, 0.1;
  k.update(q);
  Vector6 w;
  w << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;
  const Vector7 tau = joint_torques(k, w);
  std::array<double, 7> tau_array{};
  for (int i = 0; i < 7; ++i) tau_array[static_cast<std::size_t>(i)] = tau[i];
  Estimator a;
  Estimator b;
  ASSERT_EQ(a.configure(settings(1)), FlangeWrenchConfigStatus::kOk);
  ASSERT_EQ(b.configure(settings(1)), FlangeWrenchConfigStatus::kOk);
  (void)a.update(Vector7::Zero(), k.flange_jacobian(), k.flange().rotation, 0);
  (void)b.update(std::array<double, 7>{}, k.flange_jacobian(), k.flange().rotation, 0);
  for (int n = 0; n < 5; ++n) {
    const FlangeWrenchEstimate ra = a.update(tau, k.flange_jacobian(), k.flange().rotation, n);
    const FlangeWrenchEstimate rb = b.update(tau_array, k.flange_jacobian(), k.flange().rotation, n);
    EXPECT_EQ(as_vector(ra.wrench), as_vector(rb.wrench));
  }
}

// The per-cycle path (kinematics, estimate, also the non-finite and taring branches)
// allocates nothing.
TEST(FlangeWrenchEstimator, AnUpdateAllocatesNothing) {
  ChainKinematics<7> k = iiwa();
  Estimator e;
  ASSERT_EQ(e.configure(settings(20)), FlangeWrenchConfigStatus::kOk);
  std::mt19937_64 rng(3);
  Vector7 bad = Vector7::Zero();
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  {
    test::CountingScope scope;
    for (int n = 0; n < 5000; ++n) {
      Vector7 q = Vector7::Constant(0.001 * n);
      k.update(q);
      Vector7 tau = Vector7::Constant(std::sin(0.01 * n));
      const FlangeWrenchEstimate est = e.update(n % 97 == 0 ? bad : tau, k.flange_jacobian(), k.flange().rotation, n);
      sum += est.wrench.force.x();
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_TRUE(std::isfinite(sum));
  test::CountingScope control;
  auto* p = new int(4);
  test::escape(p);
  delete p;
  EXPECT_GT(control.allocations(), 0u) << "the counter does not count in this binary";
}

}  // namespace
}  // namespace concerto
