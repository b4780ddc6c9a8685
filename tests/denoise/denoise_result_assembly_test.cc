#include "denoise/denoise_result_assembly.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "denoise/denoise_test_util.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"
#include "motion/windows.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::NoisyJointObservation;
using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;

// The torch implementation the plain loops replaced, kept as the reference.
DenoiseResult TorchAssemble(const ObservationClip& clip, const ClipWindows& w, const WindowEstimates& e,
                            const TemporalFusionOptions& fusion, int64_t first) {
  const int64_t n = clip.num_frames(), count = static_cast<int64_t>(w.starts.size());
  const auto rows = [&](const torch::Tensor& t) { return t.narrow(0, first, count); };
  const bool per_frame = fusion.PerFrame();
  const int64_t sets = per_frame ? 2 : 1;
  const auto joints = (per_frame ? torch::stack({rows(e.decoded), rows(e.fused)}, 2) : rows(e.decoded).unsqueeze(2))
                          .reshape({count, w.length, 22 * sets, 3});
  const auto world = TransformPointSets(InverseTransforms(w.transforms), joints.to(torch::kFloat64) / 100.0)
                         .reshape({count, w.length, 66 * sets});
  const auto stitched = StitchWindows(torch::cat({world, rows(e.variance).to(torch::kFloat64)}, -1), w.starts, n);
  DenoiseResult r;
  const auto sets_view = stitched.narrow(1, 0, 66 * sets).view({n, sets, 22, 3});
  r.decoded_joints = sets_view.select(1, 0).contiguous();
  r.noise_variance = stitched.narrow(1, 66 * sets, 22) / 1e4;
  r.joints = per_frame ? sets_view.select(1, 1).contiguous()
                       : TemporalFusion(r.decoded_joints, clip.joints, clip.mask, r.noise_variance, fusion);
  const UnpackedState u = UnpackState(StitchStateWindows(rows(e.states).to(torch::kFloat64), w.starts, w.transforms, n));
  r.motion.root_orient = u.root_orient;
  r.motion.pose_body = u.pose_body;
  r.motion.trans = u.trans;
  return r;
}

// Estimates for every window of `w` plus `extra` rows before them (the `first` offset), noisy
// enough that the blended 6D blocks need Gram-Schmidt.
WindowEstimates AssemblyEstimates(const ClipWindows& w, int64_t extra) {
  torch::manual_seed(41);
  const int64_t W = static_cast<int64_t>(w.starts.size()) + extra, L = w.length;
  const auto pad = [&](const torch::Tensor& t) { return torch::cat({torch::randn({extra, L, t.size(2)}), t}, 0); };
  WindowEstimates e;
  e.states = pad(w.batch.states + 0.3 * torch::randn_like(w.batch.states));
  e.decoded = pad(w.batch.y + 2.0 * torch::randn_like(w.batch.y));
  e.fused = pad(w.batch.y + 1.0 * torch::randn_like(w.batch.y));
  e.variance = torch::rand({W, L, 22}) * 10.0 + 1.0;
  return e;
}

void ExpectAssembledEqual(const DenoiseResult& a, const DenoiseResult& b) {
  const auto max_diff = [](const torch::Tensor& x, const torch::Tensor& y) {
    EXPECT_EQ(x.sizes(), y.sizes());
    return (x - y).abs().max().item<double>();
  };
  EXPECT_LT(max_diff(a.joints, b.joints), 1e-12);
  EXPECT_LT(max_diff(a.decoded_joints, b.decoded_joints), 1e-12);
  EXPECT_LT(max_diff(a.noise_variance, b.noise_variance), 1e-15);
  EXPECT_LT(max_diff(a.motion.root_orient, b.motion.root_orient), 1e-10);
  EXPECT_LT(max_diff(a.motion.pose_body, b.motion.pose_body), 1e-10);
  EXPECT_LT(max_diff(a.motion.trans, b.motion.trans), 1e-12);
}

TEST(DenoiseResultAssembly, MatchesTheTorchStitchingForBothFusions) {
  const BodyModel body = TinyBody();
  Observation obs = NoisyJointObservation(SyntheticMotion(23), body, 0.03, 4);
  obs.mask.narrow(0, 5, 4).select(1, 2).fill_(false);  // a gap for the temporal fusion's bridge
  // canonical_sigma_frames 2: windows with canonical frames of their own.
  const ObservationClip clip = ClipFromObservation(obs, body, "assembly", {}, /*canonical_sigma_frames=*/2);
  const ClipWindows w = MakeClipWindows(clip, 8, 4, true);  // overlapping windows, a last one at the end
  ASSERT_GE(w.starts.size(), 4u);
  const WindowEstimates e = AssemblyEstimates(w, 2);
  TemporalFusionOptions per_frame, temporal;
  temporal.observation_sigma_frames = 2.0;
  temporal.decoder_sigma_frames = 1.0;
  temporal.decoder_variance = 1e-4;
  for (const auto& fusion : {per_frame, temporal}) {
    const DenoiseResult fast = AssembleDenoiseResult(clip, w, e, fusion, 2);
    ExpectAssembledEqual(fast, TorchAssemble(clip, w, e, fusion, 2));
    EXPECT_TRUE(torch::equal(fast.mask, clip.mask));
    EXPECT_EQ(fast.fps, 30.0);
    // The rows offset matters: rows 0.. are other windows' estimates.
    EXPECT_GT((AssembleDenoiseResult(clip, w, e, fusion, 0).joints - fast.joints).abs().max().item<double>(), 1e-3);
  }
}

TEST(DenoiseResultAssembly, UncoveredFramesAreAnError) {
  const BodyModel body = TinyBody();
  const ObservationClip clip = ClipFromObservation(NoisyJointObservation(SyntheticMotion(12), body, 0.0), body, "c");
  ClipWindows w = MakeClipWindows(clip, 4, 2, true);
  const WindowEstimates e = AssemblyEstimates(w, 0);
  w.starts[1] += 1;  // frames no longer sorted / covered the same way: the stitch's own checks
  w.starts.back() = 20;
  EXPECT_THROW(AssembleDenoiseResult(clip, w, e, TemporalFusionOptions{}, 0), Error);
}

}  // namespace
}  // namespace mdvae
