#include "denoise/internal/analytic_clip_states.h"

#include <gtest/gtest.h>

#include <cmath>

#include "denoise/denoise_test_util.h"
#include "denoise/joint_ik.h"
#include "eval/gaussian_smoother.h"
#include "geometry/rotations.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::NoisyJointObservation;
using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;

// The composed torch path these functions replace (observation_clip.cc before them).
torch::Tensor TorchIkStates(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& weights,
                            const torch::Tensor& betas) {
  return StateFromSequence(FitJointsIk(body, joints, weights, betas, 30.0), body, torch::kFloat32);
}

std::vector<CanonicalTransform> TorchSmoothedRootTransforms(const BodyModel& body, const torch::Tensor& joints,
                                                            const torch::Tensor& weights, const torch::Tensor& betas,
                                                            double sigma) {
  GaussianSmootherOptions smooth;
  smooth.sigma_frames = sigma;
  auto smoothed = GaussianSmoothJoints(joints, weights, smooth);
  smoothed = torch::where(torch::isfinite(smoothed), smoothed, joints);
  const RootIk root = FitRootIk(body, smoothed, weights, betas);
  return CanonicalTransformsOfRoots(root.rotation, root.trans + RestPelvis(body, betas));
}

struct ClipStatesCase {
  torch::Tensor joints, weights, betas;
};

// A noisy 40-frame clip with a shape; `partial`: a joint missing in a burst of frames and one
// never observed (weights vary over time: the smoother's fill runs).
ClipStatesCase MakeClipStatesCase(bool partial) {
  const BodyModel body = TinyBody();
  ClipStatesCase c;
  c.joints = NoisyJointObservation(SyntheticMotion(40), body, 0.04, 21).joints;
  c.weights = torch::ones({40, 22}, torch::kBool);
  if (partial) {
    c.weights.narrow(0, 10, 6).select(1, 7).fill_(false);
    c.weights.select(1, 15).fill_(false);
  }
  torch::manual_seed(22);
  c.betas = torch::randn({body.num_betas()}, kF64) * 0.7;
  return c;
}

TEST(AnalyticClipStates, StatesMatchTheTorchIkAndStatePacking) {
  const BodyModel body = TinyBody();
  for (bool partial : {false, true}) {
    const ClipStatesCase c = MakeClipStatesCase(partial);
    const auto fast = AnalyticIkStates(body, c.joints, c.weights, c.betas);
    const auto slow = TorchIkStates(body, c.joints, c.weights, c.betas);
    ASSERT_EQ(fast.sizes(), slow.sizes());
    EXPECT_EQ(fast.scalar_type(), torch::kFloat32);
    // Float32 rounding of cm and of 6D x 50 (the torch path re-poses through float32 axis-angle).
    const double err = (fast - slow).abs().max().item<double>();
    EXPECT_LT(err, 2e-4) << "partial " << partial;
    // Not trivially equal to something else: the states do depend on the betas.
    const auto other = AnalyticIkStates(body, c.joints, c.weights, torch::zeros({0}, kF64));
    EXPECT_GT((other - slow).abs().max().item<double>(), 0.1);
  }
}

TEST(AnalyticClipStates, MeanShapeAndFloatWeightsMatchToo) {
  const BodyModel body = TinyBody();
  const ClipStatesCase c = MakeClipStatesCase(true);
  const auto w = c.weights.to(torch::kFloat64) * 0.5;
  const auto mean = torch::zeros({0}, kF64);
  EXPECT_LT((AnalyticIkStates(body, c.joints, w, mean) - TorchIkStates(body, c.joints, w, mean)).abs().max().item<double>(),
            2e-4);
}

TEST(AnalyticClipStates, CanonicalTransformsMatchTheTorchSmoothedRootIk) {
  const BodyModel body = TinyBody();
  for (bool partial : {false, true}) {
    const ClipStatesCase c = MakeClipStatesCase(partial);
    const auto fast = SmoothedRootCanonicalTransforms(body, c.joints, c.weights, c.betas, 3.0);
    const auto slow = TorchSmoothedRootTransforms(body, c.joints, c.weights, c.betas, 3.0);
    ASSERT_EQ(fast.size(), slow.size());
    double yaw = 0, origin = 0;
    for (size_t k = 0; k < fast.size(); ++k) {
      yaw = std::max(yaw, std::abs(std::remainder(fast[k].yaw - slow[k].yaw, 2 * M_PI)));
      for (int d = 0; d < 3; ++d) origin = std::max(origin, std::abs(fast[k].origin[d] - slow[k].origin[d]));
    }
    EXPECT_LT(yaw, 1e-6) << "partial " << partial;
    EXPECT_LT(origin, 1e-6) << "partial " << partial;
    // The smoothing matters: without it (sigma ~ 0) the headings differ.
    const auto rough = SmoothedRootCanonicalTransforms(body, c.joints, c.weights, c.betas, 0.05);
    double moved = 0;
    for (size_t k = 0; k < fast.size(); ++k) moved = std::max(moved, std::abs(std::remainder(rough[k].yaw - slow[k].yaw, 2 * M_PI)));
    EXPECT_GT(moved, 1e-3);
  }
}

}  // namespace
}  // namespace mdvae
