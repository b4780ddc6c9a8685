#include "bodyfit/body_joint_fit.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "common/error.h"
#include "bodyfit/internal/body_joint_fit_costs.h"
#include "bodyfit/internal/bone_swing_start.h"
#include "fitting/synthetic_body.h"
#include "fitting/body_skeleton.h"

namespace mdvae {
namespace {

// A smooth synthetic clip: every parameter a slow sinusoid of its own phase.
std::vector<FrameParams> SmoothBodyClip(int frames, uint64_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2 * M_PI), amplitude(0.1, 0.5);
  FrameParams a{}, p{};
  for (int i = 0; i < kFrameParams; ++i) {
    a[i] = amplitude(rng);
    p[i] = phase(rng);
  }
  std::vector<FrameParams> clip(frames);
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < kFrameParams; ++i) clip[f][i] = a[i] * std::sin(0.15 * f + p[i]);
    clip[f][0] += M_PI / 2;  // the z-up turn of the root
  }
  return clip;
}

std::vector<double> ClipJoints(const BodySkeleton& s, const double* betas, const std::vector<FrameParams>& clip) {
  std::vector<double> out;
  for (const FrameParams& f : clip) {
    const auto j = FrameJoints(s, betas, f);
    out.insert(out.end(), j.begin(), j.end());
  }
  return out;
}

// ClipJoints with 2 cm of Gaussian noise on every coordinate (seeded).
std::vector<double> NoisyClipJoints(const BodySkeleton& s, const double* betas, const std::vector<FrameParams>& clip,
                                    uint32_t seed) {
  std::vector<double> out = ClipJoints(s, betas, clip);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (double& v : out) v += noise(rng);
  return out;
}

double ProbeMaxRelativeError(const ceres::CostFunction& cost, const std::vector<const double*>& blocks) {
  const ceres::NumericDiffOptions numeric;
  const ceres::GradientChecker checker(&cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
                                       numeric);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(blocks.data(), 1e-6, &results);
  return results.maximum_relative_error;
}

TEST(BodyJointFit, FrameCostJacobianMatchesNumericDifferentiation) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.3, -0.5};
  const std::vector<double> rest = SkeletonRestJoints(s, betas);
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.4);
  FrameParams frame{}, prior{};
  for (double& v : frame) v = g(rng);
  for (double& v : prior) v = g(rng);
  std::vector<double> target(kFitJoints * 3), sqrt_w(kFitJoints);
  for (double& v : target) v = g(rng);
  for (double& v : sqrt_w) v = 50.0 + 100.0 * std::abs(g(rng));
  const std::unique_ptr<ceres::CostFunction> cost(
      MakeBodyJointFrameCost({&s.parents, rest.data(), target.data(), sqrt_w.data(), prior.data(), 2.0}));
  std::vector<const double*> blocks;
  for (int b = 0; b < kFrameBlocks; ++b) blocks.push_back(frame.data() + 3 * b);
  EXPECT_LT(ProbeMaxRelativeError(*cost, blocks), 1e-6);
}

// The written-out Jacobian against the jets' (the reference functor), at random poses and at
// joints without rotation (the right Jacobian's series branch); residuals to 1e-12.
TEST(BodyJointFit, AnalyticFrameJacobianEqualsTheAutoDiffOne) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {-0.2, 0.6};
  const std::vector<double> rest = SkeletonRestJoints(s, betas);
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 0.7);
  for (int trial = 0; trial < 4; ++trial) {
    FrameParams frame{}, prior{};
    for (double& v : frame) v = g(rng);
    for (double& v : prior) v = g(rng);
    if (trial == 3) {
      for (int i = 0; i < kPoseParams; i += 2) frame[i] = frame[i + 1] = 0.0;  // some joints at 0
      frame[9] = 3e-7;
    }
    std::vector<double> target(kFitJoints * 3), sqrt_w(kFitJoints);
    for (double& v : target) v = g(rng);
    for (double& v : sqrt_w) v = 10.0 + std::abs(g(rng));
    const BodyJointFrameCost c{&s.parents, rest.data(), target.data(), sqrt_w.data(), prior.data(), 1.5};
    const std::unique_ptr<ceres::CostFunction> analytic(MakeBodyJointFrameCost(c));
    const std::unique_ptr<ceres::CostFunction> jets(MakeAutoDiffBodyJointFrameCost(c));
    std::vector<const double*> blocks;
    for (int b = 0; b < kFrameBlocks; ++b) blocks.push_back(frame.data() + 3 * b);
    std::vector<double> r_a(kBodyJointFrameResiduals), r_j(kBodyJointFrameResiduals);
    std::vector<std::vector<double>> j_a(kFrameBlocks, std::vector<double>(kBodyJointFrameResiduals * 3)),
        j_j = j_a;
    std::vector<double*> pa, pj;
    for (int b = 0; b < kFrameBlocks; ++b) {
      pa.push_back(j_a[b].data());
      pj.push_back(j_j[b].data());
    }
    ASSERT_TRUE(analytic->Evaluate(blocks.data(), r_a.data(), pa.data()));
    ASSERT_TRUE(jets->Evaluate(blocks.data(), r_j.data(), pj.data()));
    for (int i = 0; i < kBodyJointFrameResiduals; ++i) EXPECT_NEAR(r_a[i], r_j[i], 1e-12) << i;
    double worst = 0.0;
    for (int b = 0; b < kFrameBlocks; ++b) {
      for (int i = 0; i < kBodyJointFrameResiduals * 3; ++i) worst = std::max(worst, std::abs(j_a[b][i] - j_j[b][i]));
    }
    EXPECT_LT(worst, 1e-9) << "trial " << trial;
  }
}

TEST(BodyJointFit, SecondDifferenceJacobianMatchesNumericDifferentiation) {
  const std::vector<FrameParams> frames = SmoothBodyClip(3, 2);
  const BlockSecondDifferenceCost cost(20.0);
  EXPECT_LT(ProbeMaxRelativeError(cost, {frames[0].data() + 6, frames[1].data() + 6, frames[2].data() + 6}), 1e-6);
  // Hand value: a parameter moving with constant acceleration a has residual a / sigma.
  const double p0[3] = {0.0, 0.0, 1.0}, p1[3] = {0.1, 0.0, 1.0}, p2[3] = {0.3, 0.0, 1.0};
  const double* params[3] = {p0, p1, p2};
  double r[3];
  ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 20.0 * 0.1, 1e-12);
  EXPECT_EQ(r[1], 0.0);
  EXPECT_EQ(r[2], 0.0);
}

TEST(BodyJointFit, RecoversKnownParametersFromTheirOwnJoints) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.4, 0.2, -0.3};
  const std::vector<FrameParams> truth = SmoothBodyClip(40, 9);
  const std::vector<double> targets = ClipJoints(s, betas, truth);
  // Start 0.15 rad / 5 cm off on every parameter (smoothly, as a decoder's error is).
  std::vector<FrameParams> start = truth;
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  FrameParams offset{};
  for (int i = 0; i < kFrameParams; ++i) offset[i] = (i < kPoseParams ? 0.15 : 0.05) * g(rng);
  for (FrameParams& f : start) {
    for (int i = 0; i < kFrameParams; ++i) f[i] += offset[i];
  }
  BodyJointFitOptions options;
  options.solver.max_num_iterations = 50;
  options.solver.function_tolerance = 1e-14;
  options.solver.gradient_tolerance = 1e-14;
  options.solver.parameter_tolerance = 1e-14;
  options.pose_sigma_rad = 0;  // nothing pulls toward the (wrong) start
  options.rotation_acceleration_sigma = 0;
  options.translation_acceleration_sigma = 0;
  BodyJointFitSummary summary;
  const std::vector<FrameParams> fitted =
      FitBodyToJoints(s, betas, targets, {}, start, 30.0, options, &summary);
  ASSERT_EQ(fitted.size(), truth.size());
  EXPECT_GT(summary.initial_joint_error_m, 0.03);
  EXPECT_LT(summary.final_joint_error_m, 1e-6);
  const std::vector<double> joints = ClipJoints(s, betas, fitted);
  for (size_t i = 0; i < joints.size(); ++i) ASSERT_NEAR(joints[i], targets[i], 1e-5) << i;
  // What joint positions determine comes back: the translation, and every rotation but the
  // leaves' and the bones' twists, seen here through the root's (three children fix it).
  for (size_t f = 0; f < truth.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(fitted[f][kPoseParams + k], truth[f][kPoseParams + k], 1e-6);
      EXPECT_NEAR(fitted[f][k], truth[f][k], 1e-5);
    }
  }
}

TEST(BodyJointFit, PlausibilityTermKeepsWhatTheJointsLeaveFree) {
  // The wrists (20, 21) move no fitted joint: their rotations stay at the warm start, while
  // the elbows, which the wrists' positions fix, follow the targets.
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {};
  const std::vector<FrameParams> truth = SmoothBodyClip(10, 3);
  std::vector<FrameParams> start = truth;
  for (FrameParams& f : start) {
    for (int i = 3 * 18; i < 3 * 22; ++i) f[i] += 0.3;  // elbows and wrists
  }
  BodyJointFitOptions options;
  options.solver.max_num_iterations = 50;
  options.rotation_acceleration_sigma = options.translation_acceleration_sigma = 0;
  const std::vector<FrameParams> fitted =
      FitBodyToJoints(s, betas, ClipJoints(s, betas, truth), {}, start, 30.0, options);
  for (size_t f = 0; f < truth.size(); ++f) {
    for (int i = 3 * 20; i < 3 * 22; ++i) EXPECT_NEAR(fitted[f][i], start[f][i], 1e-9) << f << " " << i;
  }
  const std::vector<double> joints = ClipJoints(s, betas, fitted), targets = ClipJoints(s, betas, truth);
  for (int j : {20, 21}) {
    for (size_t f = 0; f < truth.size(); ++f) {
      double d = 0;
      for (int k = 0; k < 3; ++k) {
        const size_t c = (f * kFitJoints + j) * 3 + k;
        d += std::pow(joints[c] - targets[c], 2);
      }
      EXPECT_LT(std::sqrt(d), 2e-3) << "wrist " << j << " frame " << f;  // against 0.3 rad * 0.25 m off
    }
  }
}

TEST(BodyJointFit, SmoothnessTermLowersTheAccelerationOfNoisyTargets) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {};
  const std::vector<FrameParams> truth = SmoothBodyClip(30, 6);
  const std::vector<double> targets = NoisyClipJoints(s, betas, truth, 8);
  auto acceleration = [&](const std::vector<FrameParams>& clip) {
    const std::vector<double> j = ClipJoints(s, betas, clip);
    double sum = 0;
    for (size_t f = 1; f + 1 < clip.size(); ++f) {
      for (int i = 0; i < kFitJoints * 3; ++i) {
        const size_t c = f * kFitJoints * 3 + i;
        sum += std::abs(j[c - kFitJoints * 3] - 2 * j[c] + j[c + kFitJoints * 3]);
      }
    }
    return sum;
  };
  BodyJointFitOptions rough, smooth;  // rough: the default, no smoothness term
  smooth.rotation_acceleration_sigma = 45.0;
  smooth.translation_acceleration_sigma = 4.5;
  rough.solver.max_num_iterations = smooth.solver.max_num_iterations = 30;
  const double a_rough = acceleration(FitBodyToJoints(s, betas, targets, {}, truth, 30.0, rough));
  const double a_smooth = acceleration(FitBodyToJoints(s, betas, targets, {}, truth, 30.0, smooth));
  EXPECT_LT(a_smooth, 0.7 * a_rough);
}

TEST(BodyJointFit, SmoothingSweepsLowerTheSmoothedObjectiveEveryTime) {
  // Each Gauss-Seidel sweep solves every frame again with its neighbours fixed, and a frame's
  // folded cost differs from the whole objective by a constant: the objective (data,
  // plausibility toward the swing start, smoothness of joints 1..21) can only go down.
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.1, -0.2};
  const std::vector<FrameParams> truth = SmoothBodyClip(12, 9);
  const std::vector<double> targets = NoisyClipJoints(s, betas, truth, 5);
  BodyJointFitOptions options;
  const double fps = 30.0, rotation_sigma = 45.0;
  const std::vector<FrameParams> theta0 = UnwrapAxisAngles(SwingBonesOntoJoints(s, betas, targets, {}, truth));
  const auto objective = [&](const std::vector<FrameParams>& x) {
    const std::vector<double> j = ClipJoints(s, betas, x);
    double e = 0;
    for (size_t i = 0; i < j.size(); ++i) e += std::pow((j[i] - targets[i]) / options.joint_sigma_m, 2);
    const double inv_rot = fps * fps / rotation_sigma;  // per frame^2
    for (size_t f = 0; f < x.size(); ++f) {
      for (int i = 3; i < kPoseParams; ++i) {
        e += std::pow((x[f][i] - theta0[f][i]) / options.pose_sigma_rad, 2);
        if (f >= 1 && f + 1 < x.size()) e += std::pow(inv_rot * (x[f - 1][i] - 2 * x[f][i] + x[f + 1][i]), 2);
      }
    }
    return e;
  };
  double previous = objective(FitBodyToJoints(s, betas, targets, {}, truth, fps, options));  // no sweep
  options.rotation_acceleration_sigma = rotation_sigma;
  for (int sweeps : {1, 2, 4}) {
    options.frame_smoothing_sweeps = sweeps;
    BodyJointFitSummary summary;
    const double e = objective(FitBodyToJoints(s, betas, targets, {}, truth, fps, options, &summary));
    EXPECT_TRUE(summary.per_frame) << sweeps;
    EXPECT_LE(summary.frame_iterations, static_cast<int64_t>((sweeps + 1) * truth.size())) << sweeps;
    EXPECT_LT(e, previous) << sweeps;
    previous = e;
  }
  // A smoothness term on the translation has no sweep: that is the clip solve.
  options.translation_acceleration_sigma = 4.5;
  BodyJointFitSummary clip;
  FitBodyToJoints(s, betas, targets, {}, truth, fps, options, &clip);
  EXPECT_FALSE(clip.per_frame);
}

TEST(BodyJointFit, SwingStartAimsEachBoneAlongItsTargetBone) {
  // The targets' left hip is 3 cm off the skeleton's reach: the knee's bone must still point
  // along the targets' knee-to-ankle bone (from the knee's target, not from where the hip's
  // miss placed the knee).
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.2, -0.1};
  const std::vector<FrameParams> truth = SmoothBodyClip(4, 3);
  std::vector<double> targets = ClipJoints(s, betas, truth);
  for (size_t f = 0; f < truth.size(); ++f) targets[(f * kFitJoints + 1) * 3] += 0.03;  // joint 1, x
  const std::vector<FrameParams> swung = SwingBonesOntoJoints(s, betas, targets, {}, SmoothBodyClip(4, 4));
  const std::vector<double> joints = ClipJoints(s, betas, swung);
  for (size_t f = 0; f < truth.size(); ++f) {
    const auto at = [&](const std::vector<double>& v, int j) {
      return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(&v[(f * kFitJoints + j) * 3]));
    };
    const Eigen::Vector3d got = (at(joints, 7) - at(joints, 4)).normalized();
    const Eigen::Vector3d want = (at(targets, 7) - at(targets, 4)).normalized();
    EXPECT_LT((got - want).norm(), 1e-9) << f;
  }
}

TEST(BodyJointFit, PerFrameSolverReachesTheClipSolversOptimum) {
  // Without the smoothness term each frame is its own problem: the per-frame Levenberg-Marquardt
  // and Ceres over the whole clip must land on the same parameters (noisy targets, so that the
  // plausibility term and the data disagree and the optimum is not the truth).
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.1, -0.2};
  const std::vector<FrameParams> truth = SmoothBodyClip(6, 5);
  const std::vector<double> targets = NoisyClipJoints(s, betas, truth, 21);
  std::vector<FrameParams> start = truth;
  for (FrameParams& f : start) {
    for (int i = 0; i < kFrameParams; ++i) f[i] += i < kPoseParams ? 0.1 : 0.03;
  }
  BodyJointFitOptions per_frame, clip;
  for (BodyJointFitOptions* o : {&per_frame, &clip}) {
    o->swing_start = false;
    o->solver.max_num_iterations = 100;
    o->solver.function_tolerance = o->solver.gradient_tolerance = o->solver.parameter_tolerance = 1e-15;
  }
  clip.per_frame_solver = false;
  clip.solver.max_linear_solver_iterations = 500;
  BodyJointFitSummary a, b;
  const std::vector<FrameParams> x = FitBodyToJoints(s, betas, targets, {}, start, 30.0, per_frame, &a);
  const std::vector<FrameParams> y = FitBodyToJoints(s, betas, targets, {}, start, 30.0, clip, &b);
  EXPECT_TRUE(a.per_frame);
  EXPECT_FALSE(b.per_frame);
  EXPECT_GT(a.frame_iterations, static_cast<int64_t>(truth.size()));
  EXPECT_GT(a.initial_joint_error_m, 0.05);
  EXPECT_NEAR(a.final_joint_error_m, b.final_joint_error_m, 1e-8);
  for (size_t f = 0; f < truth.size(); ++f) {
    // 1e-5: the twists of the leaves are held by the plausibility term alone (curvature 4 per
    // rad^2), so a cost within 1e-12 of the optimum leaves them ~1e-6 apart.
    for (int i = 0; i < kFrameParams; ++i) ASSERT_NEAR(x[f][i], y[f][i], 1e-5) << f << " " << i;
  }
  // Each frame gets at most max_num_iterations (no chord steps: the default has two).
  per_frame.solver.max_num_iterations = 1;
  per_frame.frame_chord_steps = 0;
  FitBodyToJoints(s, betas, targets, {}, start, 30.0, per_frame, &a);
  EXPECT_LE(a.frame_iterations, static_cast<int64_t>(truth.size()));
  EXPECT_LT(a.final_joint_error_m, a.initial_joint_error_m);
  // Chord steps after the one iteration (its factorisation reused) go further toward the optimum.
  per_frame.frame_chord_steps = 2;
  FitBodyToJoints(s, betas, targets, {}, start, 30.0, per_frame, &b);
  EXPECT_GT(b.frame_chord_steps, 0);
  EXPECT_LE(b.frame_chord_steps, 2 * static_cast<int64_t>(truth.size()));
  EXPECT_LT(b.final_joint_error_m, a.final_joint_error_m);
  EXPECT_EQ(b.frame_iterations, a.frame_iterations);
}

TEST(BodyJointFit, ZeroWeightsAndNonFiniteTargetsAreLeftOut) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {};
  const std::vector<FrameParams> truth = SmoothBodyClip(5, 1);
  std::vector<double> targets = ClipJoints(s, betas, truth);
  std::vector<double> weights(truth.size() * kFitJoints, 1.0);
  targets[3 * 7] = NAN;                 // frame 0, joint 7
  targets[3 * (kFitJoints + 4)] += 1.0;  // frame 1, joint 4: one metre off, weight 0
  weights[kFitJoints + 4] = 0.0;
  BodyJointFitOptions options;  // the truth is the optimum only without the smoothness term
  options.rotation_acceleration_sigma = options.translation_acceleration_sigma = 0;
  BodyJointFitSummary summary;
  const std::vector<FrameParams> fitted =
      FitBodyToJoints(s, betas, targets, weights, truth, 30.0, options, &summary);
  EXPECT_LT(summary.initial_joint_error_m, 1e-12);  // neither entry counts
  for (size_t f = 0; f < truth.size(); ++f) {
    for (int i = 0; i < kFrameParams; ++i) EXPECT_NEAR(fitted[f][i], truth[f][i], 1e-8);
  }
}

TEST(BodyJointFit, SwingStartPutsEveryJointOnItsTargetWhenTheBonesFit) {
  // Targets made by the same skeleton: turning each bone onto its target from the placed
  // parent lands every joint exactly, whatever the start's rotations were; leaves keep theirs.
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.2, -0.4};
  const std::vector<FrameParams> truth = SmoothBodyClip(6, 12);
  std::vector<FrameParams> start = SmoothBodyClip(6, 13);  // another motion altogether
  const std::vector<double> targets = ClipJoints(s, betas, truth);
  const std::vector<FrameParams> swung = SwingBonesOntoJoints(s, betas, targets, {}, start);
  const std::vector<double> joints = ClipJoints(s, betas, swung);
  for (size_t i = 0; i < joints.size(); ++i) ASSERT_NEAR(joints[i], targets[i], 1e-9) << i;
  for (size_t f = 0; f < start.size(); ++f) {
    for (int leaf : {10, 11, 15, 20, 21}) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(swung[f][3 * leaf + k], start[f][3 * leaf + k], 1e-9);
    }
  }
}

TEST(BodyJointFit, NoIterationsReturnsTheSwingStartAndSaysSo) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.2, -0.4};
  const std::vector<FrameParams> truth = SmoothBodyClip(3, 2);
  const std::vector<double> targets = ClipJoints(s, betas, truth);
  const std::vector<FrameParams> start = SmoothBodyClip(3, 7);
  BodyJointFitOptions options;
  options.solver.max_num_iterations = 0;
  BodyJointFitSummary summary;
  const std::vector<FrameParams> out = FitBodyToJoints(s, betas, targets, {}, start, 30.0, options, &summary);
  const std::vector<FrameParams> swung = UnwrapAxisAngles(SwingBonesOntoJoints(s, betas, targets, {}, start));
  for (size_t f = 0; f < out.size(); ++f) {
    for (int i = 0; i < kFrameParams; ++i) EXPECT_EQ(out[f][i], swung[f][i]);
  }
  const std::string line = summary.OneLine();
  EXPECT_NE(line.find("no iterations"), std::string::npos) << line;
  EXPECT_EQ(line.find("FAILURE"), std::string::npos) << line;
}

TEST(BodyJointFit, UnwrapsAxisAnglesAcrossPi) {
  // A turn through pi about z: past pi the axis-angle of [0, pi] flips to -(2 pi - angle) z.
  std::vector<FrameParams> frames(3);
  frames[0][2] = M_PI - 0.1;
  frames[1][2] = -(M_PI - 0.1);  // = pi + 0.1 about +z
  frames[2][2] = -(M_PI - 0.3);  // = pi + 0.3
  const std::vector<FrameParams> out = UnwrapAxisAngles(frames);
  EXPECT_NEAR(out[0][2], M_PI - 0.1, 1e-12);
  EXPECT_NEAR(out[1][2], M_PI + 0.1, 1e-12);
  EXPECT_NEAR(out[2][2], M_PI + 0.3, 1e-12);
}

TEST(BodyJointFit, RejectsMismatchedInputsInOneLine) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {};
  const std::vector<FrameParams> start(4);
  try {
    FitBodyToJoints(s, betas, std::vector<double>(5), {}, start, 30.0, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "body joint fit: 5 target coordinates for 4 frames (expected 264)");
  }
  BodyJointFitOptions bad;
  bad.pose_sigma_rad = -1;
  EXPECT_THROW(FitBodyToJoints(s, betas, std::vector<double>(264), {}, start, 30.0, bad), Error);
  EXPECT_THROW(FitBodyToJoints(s, betas, std::vector<double>(264), {}, start, 0.0, {}), Error);
}

}  // namespace
}  // namespace mdvae
