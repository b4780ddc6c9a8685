// ExportDenoiseResult: what every denoising mode's result is written as.
#include "denoise/export_fit.h"

#include <gtest/gtest.h>

#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "eval/smpl_params.h"
#include "io_torch/npy_tensor.h"
#include "../eval/eval_test_helpers.h"

namespace mdvae {
namespace {

using testing::MaxAbsDiff;

// A result whose fused joints are the body's joints of `seq` and whose decoder parameters are
// `seq` with every rotation 0.2 rad off and the translation 5 cm off.
DenoiseResult ResultOffTheDecoded(const MotionSequence& seq, const BodyModel& body) {
  DenoiseResult r;
  r.joints = PosedJoints(ParamsFromSequence(seq), body);
  r.decoded_joints = r.joints.clone();
  r.noise_variance = torch::full({seq.num_frames(), 22}, 1e-3, torch::kFloat64);
  r.mask = torch::ones({seq.num_frames(), 22}, torch::kBool);
  r.motion = seq;
  r.motion.root_orient = seq.root_orient + 0.2;
  r.motion.pose_body = seq.pose_body + 0.2;
  r.motion.trans = seq.trans + 0.05;
  r.fps = seq.fps;
  return r;
}

double MaxJointDistance(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).norm(2, -1).max().item<double>();
}

TEST(ExportFit, WrittenParametersFollowTheFusedJoints) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(30, 30.0);
  DenoiseResult r = ResultOffTheDecoded(seq, body);
  const MotionSequence decoded = r.motion;
  ExportFitOptions options;
  options.betas_from_fused_joints = false;
  BodyJointFitSummary summary;
  ExportDenoiseResult(body, options, &r, &summary);
  EXPECT_EQ(summary.frames, 30);
  EXPECT_GT(summary.initial_joint_error_m, 0.05);
  // The written parameters' own joints (by the body model, not the fit's FK) are the fused ones
  // to within the regularisers' pull.
  const torch::Tensor written = PosedJoints(ParamsFromSequence(r.motion), body);
  EXPECT_LT(MaxJointDistance(written, r.joints), 5e-3);
  EXPECT_LT(MaxJointDistance(written, r.motion_joints), 1e-9);
  // The decoder's parameters are kept as they were; betas, hands and gender pass through.
  EXPECT_TRUE(torch::equal(r.decoded_motion.pose_body, decoded.pose_body));
  EXPECT_TRUE(torch::equal(r.motion.betas, seq.betas));
  EXPECT_TRUE(torch::equal(r.motion.pose_hand, seq.pose_hand));
  EXPECT_EQ(r.motion.gender, seq.gender);
}

TEST(ExportFit, BetasAreReestimatedFromTheFusedJoints) {
  // The fused joints come from betas (0.5, -0.3); the result claims (0, 0). The first shape
  // direction scales the height, so the bone lengths give it back; the second moves every
  // joint alike, which no bone length sees: it stays near 0 (the shape fit's ridge).
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(30, 30.0);
  DenoiseResult r = ResultOffTheDecoded(seq, body);
  r.motion.betas = torch::zeros({2}, torch::kFloat64);
  ExportDenoiseResult(body, ExportFitOptions{}, &r);
  EXPECT_NEAR(r.motion.betas[0].item<double>(), 0.5, 0.1);
  EXPECT_NEAR(r.motion.betas[1].item<double>(), 0.0, 0.05);
  EXPECT_TRUE(torch::equal(r.decoded_motion.betas, torch::zeros({2}, torch::kFloat64)));
  EXPECT_LT(MaxJointDistance(PosedJoints(ParamsFromSequence(r.motion), body), r.joints), 5e-3);
}

TEST(ExportFit, DisabledWritesTheDecodedParameters) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(12, 30.0);
  DenoiseResult r = ResultOffTheDecoded(seq, body);
  const MotionSequence decoded = r.motion;
  ExportFitOptions options;
  options.enabled = false;
  BodyJointFitSummary summary;
  ExportDenoiseResult(body, options, &r, &summary);
  EXPECT_EQ(summary.frames, 0);
  EXPECT_LT(MaxAbsDiff(r.motion.pose_body, decoded.pose_body), 1e-12);
  EXPECT_LT(MaxAbsDiff(r.motion.trans, decoded.trans), 1e-12);
  EXPECT_LT(MaxJointDistance(r.motion_joints, PosedJoints(ParamsFromSequence(decoded), body)), 1e-9);
}

TEST(ExportFit, TheOutputFileCarriesTheWrittenAndTheDecodedParameters) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(10, 30.0);
  DenoiseResult r = ResultOffTheDecoded(seq, body);
  ExportDenoiseResult(body, ExportFitOptions{}, &r);
  const std::string path = testing::TempDir() + "/exported.npz";
  WriteDenoiseResult(path, r);
  const Npz npz = ReadNpz(path);
  const SmplParams written = ReadSmplParams(npz), decoded = ReadSmplParams(npz, "decoded_");
  EXPECT_LT(MaxAbsDiff(written.poses.narrow(1, 3, 63), r.motion.pose_body), 1e-12);
  EXPECT_LT(MaxAbsDiff(written.trans, r.motion.trans), 1e-12);
  EXPECT_LT(MaxAbsDiff(decoded.poses.narrow(1, 3, 63), r.decoded_motion.pose_body), 1e-12);
  EXPECT_LT(MaxAbsDiff(decoded.trans, r.decoded_motion.trans), 1e-12);
  EXPECT_LT(MaxAbsDiff(npz.Tensor("motion_joints"), r.motion_joints), 1e-12);
}

// The bar on the committed samples with the committed model: the motion written by
// regression mode is no more than 2 mm farther from the ground truth than the fused joints
// (measured: 1.8-2.9 mm closer), and far closer than the decoder's own parameters.
TEST(ExportFit, WrittenMotionOfTheSamplesIsAsGoodAsTheFusedJoints) {
  const std::string source = MDVAE_SOURCE_DIR;
  const MotionDenoiser model = LoadDenoiserFolder(source + "/data/models/default");
  const BodyModel body = BodyModel::Load(source + "/data/body/neutral.npz");
  for (const char* name : {"joints-gaussian", "estimator"}) {
    const std::string path = source + "/data/samples/dataset-1_bye_active_001_" + name + ".npz";
    const Observation obs = ReadObservation(path);
    const torch::Tensor gt = ReadNpz(path).Tensor("gt_joints").to(torch::kFloat64);
    const DenoiseResult r = Denoise(model, body, obs, path, DenoiseOptions{});
    const auto mpjpe = [&](const torch::Tensor& j) {
      return (j.to(torch::kFloat64) - gt).norm(2, -1).mean().item<double>();
    };
    const double written = mpjpe(PosedJoints(ParamsFromSequence(r.motion), body));
    EXPECT_LT(written, mpjpe(r.joints) + 0.002) << name;
    EXPECT_LT(written, 0.6 * mpjpe(PosedJoints(ParamsFromSequence(r.decoded_motion), body))) << name;
    const torch::Tensor written_joints = PosedJoints(ParamsFromSequence(r.motion), body);  // float32 body
    EXPECT_LT(MaxJointDistance(r.motion_joints, written_joints), 1e-4) << name;
  }
}

}  // namespace
}  // namespace mdvae
