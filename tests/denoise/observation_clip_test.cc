#include "denoise/observation_clip.h"

#include <gtest/gtest.h>

#include <cmath>

#include "config/denoiser_config.h"
#include "denoise_test_util.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::NoisyJointObservation;
using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;

// Yaw of each window's canonical frame (T = 30, stride 5).
std::vector<double> WindowYaws(const ObservationClip& clip) {
  std::vector<double> yaws;
  for (const auto& t : MakeClipWindows(clip, 30, 5, true).transforms) yaws.push_back(t.yaw);
  return yaws;
}

double RmsAngleError(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (size_t k = 0; k < a.size(); ++k) sum += std::pow(std::remainder(a[k] - b[k], 2 * M_PI), 2);
  return std::sqrt(sum / static_cast<double>(a.size()));
}

TEST(ObservationClip, SmoothedFrameStatesGiveCanonicalHeadingsCloserToTheCleanOnes) {
  const BodyModel body = TinyBody();
  const MotionSequence motion = SyntheticMotion(120);
  Observation clean = NoisyJointObservation(motion, body, 0.0);
  clean.joints = clean.gt_joints;
  const JointIkOptions ik;
  const double raw = 0, smoothed = 3;  // canonical_sigma_frames
  const std::vector<double> truth = WindowYaws(ClipFromObservation(clean, body, "clean", ik, raw));
  double raw_error = 0, smoothed_error = 0;
  for (int seed = 0; seed < 3; ++seed) {
    const Observation noisy = NoisyJointObservation(motion, body, 0.04, 10 + seed);  // the 4 cm protocol
    const ObservationClip a = ClipFromObservation(noisy, body, "noisy", ik, raw);
    const ObservationClip b = ClipFromObservation(noisy, body, "noisy", ik, smoothed);
    EXPECT_TRUE(a.frame_transforms.empty());
    ASSERT_EQ(static_cast<int64_t>(b.frame_transforms.size()), b.num_frames());
    EXPECT_TRUE(torch::equal(a.states, b.states));  // the encoder's input is unchanged
    raw_error += RmsAngleError(WindowYaws(a), truth) / 3;
    smoothed_error += RmsAngleError(WindowYaws(b), truth) / 3;
  }
  // One noisy frame's heading is off by tens of degrees; smoothing over ~3 frames cuts it.
  EXPECT_GT(raw_error, 5.0 * M_PI / 180);
  EXPECT_LT(smoothed_error, 0.6 * raw_error);
}

TEST(ObservationClip, FramesWithNothingObservedTakeTheFilledJointsNotTheOrigin) {
  const BodyModel body = TinyBody();
  const MotionSequence motion = SyntheticMotion(40);
  Observation obs = NoisyJointObservation(motion, body, 0.0);
  obs.joints = obs.gt_joints + torch::tensor({3.0, -2.0, 0.0}, torch::kFloat64);  // metres from the origin
  obs.mask.narrow(0, 0, 8).fill_(false);    // an estimator's dropped burst at the start
  obs.mask.narrow(0, 20, 4).fill_(false);   // and one inside
  const ObservationClip clip = ClipFromObservation(obs, body, "dropped", {}, /*canonical_sigma_frames=*/3);
  const auto pelvis = [&](int64_t t) { return UnpackState(clip.states.to(torch::kFloat64)).joints[t][0]; };
  const auto origin = [&](int64_t t) {
    const auto& o = clip.frame_transforms.at(t).origin;
    return torch::tensor({o[0], o[1], 0.0}, torch::kFloat64);
  };
  const auto horizontal = torch::tensor({1.0, 1.0, 0.0}, torch::kFloat64);
  // Frame 0 holds frame 8's pose; frame 21 lies between frames 19 and 24.
  EXPECT_LT((pelvis(0) - pelvis(8)).norm().item<double>(), 0.02);
  EXPECT_LT((pelvis(21) - 0.6 * pelvis(19) - 0.4 * pelvis(24)).norm().item<double>(), 0.02);
  EXPECT_GT(pelvis(0).norm().item<double>(), 3.0);
  // The windows' canonical frames (smoothed observation) start there too, not at the origin.
  EXPECT_LT((origin(0) - horizontal * pelvis(8)).norm().item<double>(), 0.03);
  EXPECT_LT((origin(21) - horizontal * pelvis(21)).norm().item<double>(), 0.03);
}

}  // namespace
}  // namespace mdvae
