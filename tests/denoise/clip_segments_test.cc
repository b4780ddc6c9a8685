// Long clips in segments: the plan against hand-worked cases, the slice/join round trip, and a
// clip denoised in segments against the same clip denoised whole.
#include "denoise/clip_segments.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "denoise/denoise.h"
#include "denoise/denoise_test_util.h"
#include "denoise/export_fit.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;
using testing::ErrorOf;

std::vector<std::vector<int64_t>> Rows(const std::vector<ClipSegment>& segments) {
  std::vector<std::vector<int64_t>> out;
  for (const auto& s : segments) out.push_back({s.begin, s.end, s.core_begin, s.core_end});
  return out;
}

TEST(ClipSegments, CoresTileTheClipAndMarginsWidenThem) {
  // Cores of 30 frames, margins of 9: the 10-frame remainder is a core of its own.
  EXPECT_EQ(Rows(PlanClipSegments(100, 30, 9, 3)),
            (std::vector<std::vector<int64_t>>{{0, 39, 0, 30}, {21, 69, 30, 60}, {51, 99, 60, 90}, {81, 100, 90, 100}}));
  // With margins of 12 it is shorter than a margin and joins the core before it.
  EXPECT_EQ(Rows(PlanClipSegments(100, 30, 12, 3)),
            (std::vector<std::vector<int64_t>>{{0, 42, 0, 30}, {18, 72, 30, 60}, {48, 100, 60, 100}}));
  // On a grid of 15 frames: cores of 31 become 30, margins of 7 become 15.
  EXPECT_EQ(Rows(PlanClipSegments(100, 31, 7, 15)),
            (std::vector<std::vector<int64_t>>{{0, 45, 0, 30}, {15, 75, 30, 60}, {45, 100, 60, 100}}));
  // Short enough, or no segment length: one segment, the whole clip.
  EXPECT_EQ(Rows(PlanClipSegments(50, 50, 5, 1)), (std::vector<std::vector<int64_t>>{{0, 50, 0, 50}}));
  EXPECT_EQ(Rows(PlanClipSegments(50, 0, 5, 1)), (std::vector<std::vector<int64_t>>{{0, 50, 0, 50}}));
  EXPECT_EQ(ErrorOf([] { PlanClipSegments(0, 30, 9, 3); }), "clip segments: need >= 1 frame, got 0");
  EXPECT_EQ(ErrorOf([] { PlanClipSegments(100, 30, 9, 0); }), "clip segments: alignment must be >= 1 frame, got 0");
  EXPECT_EQ(ErrorOf([] { PlanClipSegments(100, 30, -1, 3); }), "clip segments: margin must be >= 0 frames, got -1");
}

DenoiseOptions Segmented(double seconds, double margin) {
  DenoiseOptions o;
  o.stride = 3;
  o.segment_seconds = seconds;
  o.segment_margin_seconds = margin;
  return o;
}

TEST(ClipSegments, SlicedResultsJoinBackIntoTheWhole) {
  const BodyModel body = TinyBody();
  const MotionDenoiser model = TinyDenoiser();
  const Observation obs = NoisyJointObservation(SyntheticMotion(20), body, 0.02, 1);
  const DenoiseResult r = Denoise(model, body, obs, "clip.npz", Segmented(0, 0));
  const DenoiseResult joined = ConcatDenoiseResults({SliceDenoiseResult(r, 0, 7), SliceDenoiseResult(r, 7, 20)});
  EXPECT_TRUE(torch::equal(joined.joints, r.joints));
  EXPECT_TRUE(torch::equal(joined.motion_joints, r.motion_joints));
  EXPECT_TRUE(torch::equal(joined.noise_variance, r.noise_variance));
  EXPECT_TRUE(torch::equal(joined.mask, r.mask));
  EXPECT_TRUE(torch::equal(joined.motion.pose_body, r.motion.pose_body));
  EXPECT_TRUE(torch::equal(joined.motion.trans, r.motion.trans));
  EXPECT_TRUE(torch::equal(joined.decoded_motion.root_orient, r.decoded_motion.root_orient));
  EXPECT_TRUE(torch::equal(joined.motion.betas, r.motion.betas));
  EXPECT_EQ(ErrorOf([] { ConcatDenoiseResults({}); }), "clip segments: no segment results to join");
}

double MaxDifference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>();
}

TEST(ClipSegments, ALongClipInSegmentsIsTheClipDenoisedWhole) {
  const BodyModel body = TinyBody();
  const MotionDenoiser model = TinyDenoiser();
  for (const double fps : {30.0, 60.0}) {
    // 200 frames at 30 Hz in segments of 2 s with 0.5 s margins (a window is 7 frames):
    // cores [0, 60), [60, 120), [120, 180), [180, 200). At 60 Hz: 400 frames, the same cores in time.
    const int64_t n = static_cast<int64_t>(200 * fps / 30);
    Observation obs = NoisyJointObservation(SyntheticMotion(n, fps), body, 0.02, 7);
    obs.mask[n / 2][4] = false;
    // Without a given shape each segment has the first segment's (below); with one, every
    // stage is the whole clip's.
    obs.betas = 0.1 * torch::arange(body.num_betas(), torch::kFloat64);
    const DenoiseResult whole = Denoise(model, body, obs, "long.npz", Segmented(0, 0));
    DenoiseSummary summary;
    const DenoiseResult parts = Denoise(model, body, obs, "long.npz", Segmented(2, 0.5), &summary);
    ASSERT_EQ(summary.segments.size(), 4u) << fps;
    ASSERT_EQ(parts.joints.size(0), n);
    // To float32 rounding (the networks' arithmetic).
    EXPECT_LT(MaxDifference(parts.joints, whole.joints), 1e-5) << fps;
    EXPECT_LT(MaxDifference(parts.decoded_joints, whole.decoded_joints), 1e-5) << fps;
    EXPECT_LT(MaxDifference(parts.noise_variance, whole.noise_variance), 1e-9) << fps;
    EXPECT_TRUE(torch::equal(parts.mask, whole.mask)) << parts.mask.sizes() << " " << whole.mask.sizes() << " "
                                                      << parts.mask.dtype() << " " << whole.mask.dtype();
    EXPECT_FALSE(parts.mask[n / 2][4].item<bool>());
    // The export is fitted piece by piece: the first segment's frames as the whole clip's
    // first 2 s alone would be (shape from those frames), ...
    const int64_t core = static_cast<int64_t>(2 * fps);
    DenoiseResult first = SliceDenoiseResult(whole, 0, core);
    ExportDenoiseResult(body, Segmented(0, 0).export_fit, &first);
    EXPECT_TRUE(torch::allclose(parts.motion.betas, first.motion.betas, 1e-4, 1e-4)) << fps;
    EXPECT_LT(MaxDifference(parts.motion_joints.slice(0, 0, core), first.motion_joints), 1e-4) << fps;
    // ... and the later ones, carried on from the frame before them with that shape, fit their
    // fused joints as closely as one fit of the whole clip with that shape does (per-frame
    // fits from other starts may settle in other minima, so frames are not compared one by one).
    DenoiseResult same_shape = whole;
    same_shape.decoded_motion.betas = parts.motion.betas;
    ExportFitOptions given_shape = Segmented(0, 0).export_fit;
    given_shape.betas_from_fused_joints = false;
    ExportDenoiseResult(body, given_shape, &same_shape);
    const auto fit_error = [](const DenoiseResult& r) {
      return (r.motion_joints - r.joints).norm(2, -1).mean().item<double>();
    };
    EXPECT_LT(fit_error(parts), 1.02 * fit_error(same_shape) + 1e-4) << fps;
    EXPECT_EQ(parts.motion.num_frames(), n);
    EXPECT_EQ(parts.fps, fps);

    // No shape given: fitted once, to the first segment's frames [0, core + margin), as
    // that segment denoised as a clip of its own fits it.
    obs.betas = torch::Tensor();
    const DenoiseResult unshaped = Denoise(model, body, obs, "long.npz", Segmented(2, 0.5));
    const int64_t margin = static_cast<int64_t>(0.5 * fps);
    Observation head = obs;
    head.joints = obs.joints.slice(0, 0, core + margin);
    head.mask = obs.mask.slice(0, 0, core + margin);
    const DenoiseResult alone = Denoise(model, body, head, "head.npz", Segmented(0, 0));
    EXPECT_LT(MaxDifference(unshaped.joints.slice(0, 0, core), alone.joints.slice(0, 0, core)), 1e-5) << fps;
    EXPECT_GT(MaxDifference(unshaped.joints, parts.joints), 1e-3) << fps;  // the shape mattered
  }
}

TEST(ClipSegments, OptimizeModeReportsEverySegment) {
  const BodyModel body = TinyBody();
  const MotionDenoiser model = TinyDenoiser();
  const Observation obs = NoisyJointObservation(SyntheticMotion(100), body, 0.02, 3);
  DenoiseOptions options = Segmented(1.5, 0.5);  // cores [0, 45), [45, 90) + the 10 left
  options.mode = DenoiseMode::kOptimize;
  options.latent_fit.solver.max_num_iterations = 2;
  DenoiseSummary summary;
  const DenoiseResult r = Denoise(model, body, obs, "long.npz", options, &summary);
  EXPECT_EQ(r.joints.size(0), 100);
  ASSERT_EQ(summary.segments.size(), 2u);
  EXPECT_EQ(summary.mode, DenoiseMode::kOptimize);
  EXPECT_EQ(summary.latent_fit.windows, 0);  // the segments hold the figures
  EXPECT_GT(summary.segments[1].latent_fit.windows, 0);
  const std::string lines = summary.OneLine();
  EXPECT_EQ(lines.find("segment 1/2: latent fit: "), 0u) << lines;
  EXPECT_NE(lines.find("\nsegment 2/2: latent fit: "), std::string::npos) << lines;
  const auto json = nlohmann::json::parse(summary.ToJson());
  EXPECT_EQ(json["mode"], "optimize");
  ASSERT_EQ(json["segments"].size(), 2u);
  EXPECT_EQ(json["segments"][1]["windows"], summary.segments[1].latent_fit.windows);
  // The export fits of the pieces, summed (the segments' own summaries hold none).
  EXPECT_EQ(summary.export_fit.frames, 100);
  EXPECT_EQ(summary.segments[0].export_fit.frames, 0);
}

TEST(ClipSegments, OptionsRefuseSegmentsTheyCannotPlan) {
  EXPECT_EQ(ErrorOf([] { Segmented(-1, 0).Validate("denoise options"); }),
            "denoise options: segment length must be >= 0 seconds (0: whole clips), got -1");
  EXPECT_EQ(ErrorOf([] { Segmented(10, 20).Validate("denoise options"); }),
            "denoise options: segment margin must be in [0, 10] seconds, got 20");
  EXPECT_NO_THROW(Segmented(0, 4).Validate("denoise options"));
}

}  // namespace
}  // namespace mdvae
