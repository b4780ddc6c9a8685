#include "denoise/temporal_fusion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "denoise/variance_fusion.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

// Random clip: decoded, observed [N,J,3], mask [N,J] with some entries off, variance [N,J] > 0.
struct Clip {
  torch::Tensor decoded, observed, mask, variance;
};

Clip RandomClip(int64_t n, int64_t j, int seed) {
  torch::manual_seed(seed);
  Clip c;
  c.decoded = torch::randn({n, j, 3}, kF64);
  c.observed = c.decoded + 0.3 * torch::randn({n, j, 3}, kF64);
  c.mask = torch::rand({n, j}, kF64) > 0.2;
  c.variance = 0.05 + torch::rand({n, j}, kF64);
  return c;
}

TEST(TemporalFusion, ZeroWidthsAreEquationEleven) {
  const Clip c = RandomClip(12, 4, 1);
  TemporalFusionOptions o;
  o.decoder_variance = 0.4;
  o.adapt_decoder_variance = false;
  o.bridge_gaps = false;
  ASSERT_TRUE(o.PerFrame());
  const auto per_coordinate = c.variance.unsqueeze(-1).expand({12, 4, 3});
  const auto eq11 = FuseEstimate(c.decoded, c.observed, c.mask.unsqueeze(-1).expand({12, 4, 3}).to(torch::kFloat64),
                                 per_coordinate, o.decoder_variance);
  EXPECT_LT((TemporalFusion(c.decoded, c.observed, c.mask, c.variance, o) - eq11).abs().max().item<double>(), 1e-12);
}

TEST(TemporalFusion, MatchesHandComputation) {
  // One joint, three frames, sigma_o 1 (taps e^-0.5 and e^-2 at distance 1 and 2), no decoder
  // smoothing, no adaptation; frame 1 unobserved. Residuals e = 1 and 4 with precision 1 and 1/2,
  // prior precision 1/2. x_t = sum_u K w_u e_u / (sum_u K w_u + 1/2).
  const auto d = torch::zeros({3, 1, 3}, kF64);
  auto y = torch::zeros({3, 1, 3}, kF64);
  y[0][0][0] = 1.0;
  y[1][0][0] = NAN;  // unobserved: may be NaN
  y[2][0][0] = 4.0;
  const auto mask = torch::tensor({1, 0, 1}, torch::kBool).view({3, 1});
  const auto v = torch::tensor({1.0, 1.0, 2.0}, kF64).view({3, 1});
  TemporalFusionOptions o;
  o.observation_sigma_frames = 1.0;
  o.decoder_variance = 2.0;
  o.adapt_decoder_variance = false;
  o.bridge_gaps = false;
  const double k1 = std::exp(-0.5), k2 = std::exp(-2.0);
  auto x = TemporalFusion(d, y, mask, v, o);
  EXPECT_NEAR(x[0][0][0].item<double>(), (1.0 * 1 + k2 * 4.0 / 2) / (1.0 + k2 / 2 + 0.5), 1e-12);
  EXPECT_NEAR(x[1][0][0].item<double>(), (k1 * 1 + k1 * 4.0 / 2) / (k1 + k1 / 2 + 0.5), 1e-12);
  EXPECT_NEAR(x[2][0][0].item<double>(), (k2 * 1 + 4.0 / 2) / (k2 + 1.0 / 2 + 0.5), 1e-12);
  EXPECT_NEAR(x[1][0][1].item<double>(), 0.0, 1e-12);
  // Bridged: frame 1 gets the interpolated residual 2.5 with the mean precision 0.75.
  o.bridge_gaps = true;
  x = TemporalFusion(d, y, mask, v, o);
  EXPECT_NEAR(x[0][0][0].item<double>(), (1.0 + k1 * 0.75 * 2.5 + k2 * 0.5 * 4) / (1.0 + k1 * 0.75 + k2 * 0.5 + 0.5),
              1e-12);
  EXPECT_NEAR(x[1][0][0].item<double>(), (k1 * 1 + 0.75 * 2.5 + k1 * 0.5 * 4) / (k1 + 0.75 + k1 * 0.5 + 0.5), 1e-12);
  EXPECT_NEAR(x[2][0][0].item<double>(), (k2 * 1 + k1 * 0.75 * 2.5 + 0.5 * 4) / (k2 + k1 * 0.75 + 0.5 + 0.5),
              1e-12);
}

TEST(TemporalFusion, AdaptedDecoderVarianceStopsTrustingADecoderThatIsFarOff) {
  // A noise-free observation and a decoder 1 unit off everywhere, with sigma_x^2 claiming the
  // decoder is right to 0.01: the fixed prior keeps ~12% of the offset (precision 1e4 against
  // the observation's 7.5e4); the adapted prior sees |e|^2 / 3 = 1 and follows the observation.
  torch::manual_seed(6);
  const int64_t n = 60;
  const auto truth = torch::cumsum(0.05 * torch::randn({n, 2, 3}, kF64), 0);
  const auto decoded = truth + 1.0;
  const auto all = torch::ones({n, 2}, torch::kBool);
  const auto v = torch::full({n, 2}, 1e-4, kF64);
  TemporalFusionOptions o;
  o.observation_sigma_frames = 3.0;
  o.decoder_variance = 1e-4;
  o.adapt_decoder_variance = false;
  const double fixed = (TemporalFusion(decoded, truth, all, v, o) - truth).abs().mean().item<double>();
  o.adapt_decoder_variance = true;
  const double adapted = (TemporalFusion(decoded, truth, all, v, o) - truth).abs().mean().item<double>();
  EXPECT_GT(fixed, 0.08);
  EXPECT_LT(adapted, 1e-3);
}

TEST(TemporalFusion, RecoversASlowOffsetOfTheDecoder) {
  // The decoder is right up to a constant offset per joint; with a weak prior on the
  // correction the fusion removes the offset whatever the kernel widths.
  const Clip c = RandomClip(40, 3, 2);
  const auto truth = torch::cumsum(0.1 * torch::randn({40, 3, 3}, kF64), 0);
  const auto decoded = truth + torch::tensor({0.2, -0.1, 0.05}, kF64);
  TemporalFusionOptions o;
  o.observation_sigma_frames = 4.0;
  o.decoder_variance = 1e12;
  const auto all = torch::ones({40, 3}, torch::kBool);
  EXPECT_LT((TemporalFusion(decoded, truth, all, c.variance, o) - truth).abs().max().item<double>(), 1e-9);
}

TEST(TemporalFusion, LocalLinearFollowsATrendUpToTheNewestFrame) {
  // The decoder falls behind the truth by 0.1 per frame (a residual linear in time), the
  // observation is exact and the prior uninformative. A constant fit of a symmetric window
  // recovers a linear residual exactly, but at the clip's ends the window is one-sided and the
  // constant fit lags (at the last frame by 0.1 x the mean offset of the half kernel's taps,
  // d = 0..9 for sigma 3 truncated at 3 sigma); the line is exact everywhere, and equals the
  // constant fit wherever the window is whole.
  torch::manual_seed(8);
  const int64_t n = 40;
  const auto truth = torch::cumsum(0.1 * torch::randn({n, 2, 3}, kF64), 0);
  const auto lag = (0.1 * torch::arange(n, kF64)).view({n, 1, 1});
  const auto decoded = truth - lag;
  const auto all = torch::ones({n, 2}, torch::kBool);
  const auto v = torch::full({n, 2}, 0.01, kF64);
  TemporalFusionOptions o;
  o.observation_sigma_frames = 3.0;
  o.decoder_variance = 1e12;
  o.adapt_decoder_variance = false;
  const auto constant = TemporalFusion(decoded, truth, all, v, o);
  o.local_linear = true;
  const auto line = TemporalFusion(decoded, truth, all, v, o);
  EXPECT_LT((line - truth).abs().max().item<double>(), 1e-8);
  double taps = 0, moment = 0;
  for (int d = 0; d <= 9; ++d) taps += std::exp(-d * d / 18.0), moment += d * std::exp(-d * d / 18.0);
  EXPECT_NEAR((constant[n - 1] - truth[n - 1]).abs().max().item<double>(), 0.1 * moment / taps, 1e-9);
  EXPECT_NEAR((constant[n - 1] - truth[n - 1]).abs().min().item<double>(), 0.1 * moment / taps, 1e-9);
  EXPECT_LT((constant.slice(0, 9, n - 9) - line.slice(0, 9, n - 9)).abs().max().item<double>(), 1e-8);
}

TEST(TemporalFusion, PoolsWhiteNoiseOverTime) {
  // White noise of variance s^2 on a decoder that is exactly right: frame-by-frame Eq. 11 with
  // an uninformative prior returns the observation; pooling over sigma_o frames cuts the error.
  torch::manual_seed(3);
  const int64_t n = 400;
  const auto truth = torch::zeros({n, 2, 3}, kF64);
  const auto y = truth + 0.1 * torch::randn({n, 2, 3}, kF64);
  const auto v = torch::full({n, 2}, 0.01, kF64);
  const auto all = torch::ones({n, 2}, torch::kBool);
  TemporalFusionOptions o;
  o.decoder_variance = 1e12;
  const double per_frame = (TemporalFusion(truth, y, all, v, o) - truth).pow(2).mean().item<double>();
  o.observation_sigma_frames = 4.0;
  const double pooled = (TemporalFusion(truth, y, all, v, o) - truth).pow(2).mean().item<double>();
  EXPECT_NEAR(per_frame, 0.01, 0.0015);
  // A normalised Gaussian of sigma 4 keeps 1 / (2 sqrt(pi) sigma) = 7% of white noise's variance.
  EXPECT_NEAR(pooled / per_frame, 1.0 / (2.0 * std::sqrt(M_PI) * 4.0), 0.02);
}

TEST(TemporalFusion, UnobservedEntriesAreNeverReadAndGapsAreBridged) {
  // The decoder is the truth plus a constant offset; joint 0 is unobserved on frames 5..24.
  torch::manual_seed(4);
  const int64_t n = 30;
  const auto truth = torch::cumsum(0.05 * torch::randn({n, 2, 3}, kF64), 0);
  const auto decoded = truth + torch::tensor({0.3, -0.2, 0.1}, kF64);
  auto mask = torch::ones({n, 2}, torch::kBool);
  mask.narrow(0, 5, 20).select(1, 0).fill_(false);
  const auto v = torch::full({n, 2}, 0.01, kF64);
  TemporalFusionOptions o;
  o.observation_sigma_frames = 2.0;  // kernel radius 6 frames
  o.decoder_variance = 1e12;         // no pull towards the decoder
  const auto a = TemporalFusion(decoded, truth, mask, v, o);
  auto changed = truth.clone();
  changed.narrow(0, 5, 20).select(1, 0).fill_(1e6);
  const auto b = TemporalFusion(decoded, changed, mask, v, o);
  EXPECT_LT((a - b).abs().max().item<double>(), 1e-12);
  changed[3][1][2] = 50.0;  // an observed entry: must matter
  EXPECT_GT((TemporalFusion(decoded, changed, mask, v, o)[3][1][2] - a[3][1][2]).abs().item<double>(), 1.0);
  // Bridged: the constant correction carries across the gap, so the gap is exact too.
  EXPECT_LT((a - truth).abs().max().item<double>(), 1e-9);
  // Not bridged: frames 11..18 of joint 0 have no observation within 6 frames: the bare decoder.
  o.bridge_gaps = false;
  const auto c = TemporalFusion(decoded, truth, mask, v, o);
  EXPECT_LT((c.narrow(0, 11, 8).select(1, 0) - decoded.narrow(0, 11, 8).select(1, 0)).abs().max().item<double>(),
            1e-12);
}

// 24 frames of two joints, nothing observed (so the estimate is the fusion's base itself):
// joint 0 jitters by +-0.01 about a fixed point, joint 1 runs at 1 unit per frame with the same
// jitter.
struct RestAndRunClip {
  static constexpr int64_t n = 24;
  torch::Tensor d = torch::zeros({n, 2, 3}, kF64);
  torch::Tensor y = torch::full({n, 2, 3}, NAN, kF64);
  torch::Tensor mask = torch::zeros({n, 2}, torch::kBool);
  torch::Tensor v = torch::ones({n, 2}, kF64);
  RestAndRunClip() {
    for (int64_t t = 0; t < n; ++t) {
      const double jitter = t % 2 == 0 ? 0.01 : -0.01;
      d[t][0][1] = jitter;
      d[t][1][0] = static_cast<double>(t);
      d[t][1][1] = jitter;
    }
  }
};

// Expects got = smoothed + a (target - smoothed) per frame and joint, the blend of
// KeepFastDecodedMotion: a = s^2 / (s^2 + s_h^2), s the joint's speed in `smoothed` (central
// differences, one-sided at the clip's ends).
void ExpectFastJointBlend(const torch::Tensor& got, const torch::Tensor& smoothed, const torch::Tensor& target,
                          double sharp_speed) {
  const int64_t n = smoothed.size(0);
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - 1), hi = std::min<int64_t>(n - 1, t + 1);
    for (int64_t j = 0; j < smoothed.size(1); ++j) {
      const auto velocity = (smoothed[hi][j] - smoothed[lo][j]) / static_cast<double>(hi - lo);
      const double s2 = velocity.pow(2).sum().item<double>();
      const double a = s2 / (s2 + sharp_speed * sharp_speed);
      const auto want = smoothed[t][j] + a * (target[t][j] - smoothed[t][j]);
      EXPECT_LT((got[t][j] - want).abs().max().item<double>(), 1e-12) << "frame " << t << " joint " << j;
    }
  }
}

// The largest |y| of joint j over frames 6..17 (its jitter: y is 0 but for the jitter).
double JitterOf(const torch::Tensor& x, int64_t j) {
  return x.narrow(0, 6, 12).select(1, j).select(1, 1).abs().max().item<double>();
}

TEST(TemporalFusion, SharpSpeedGivesFastJointsBackTheirRawDecodedMotion) {
  // The estimate is the base: S_d(d) + a (d - S_d(d)), a = s^2 / (s^2 + s_h^2), s the speed of S_d(d).
  const RestAndRunClip clip;
  const torch::Tensor &d = clip.d, &y = clip.y, &mask = clip.mask, &v = clip.v;
  TemporalFusionOptions o;
  o.observation_sigma_frames = 3.0;
  o.decoder_sigma_frames = 2.0;
  const auto smoothed = TemporalFusion(d, y, mask, v, o);
  o.decoder_sharp_speed = 0.05;
  const auto sharp = TemporalFusion(d, y, mask, v, o);
  ExpectFastJointBlend(sharp, smoothed, d, 0.05);
  // The resting joint keeps its smoothing (its jitter stays removed), the running one its jitter.
  EXPECT_LT(JitterOf(sharp, 0), 1e-3);
  EXPECT_GT(JitterOf(sharp, 1), 0.0099);
  EXPECT_LT(JitterOf(smoothed, 1), 1e-3);
  o.decoder_sharp_speed = NAN;
  EXPECT_EQ(ErrorOf([&] { TemporalFusion(d, y, mask, v, o); }),
            "TemporalFusion: decoder_sharp_speed and decoder_sharp_sigma_frames must be finite and >= 0, got nan "
            "and 0");
}

TEST(TemporalFusion, SharpSigmaGivesFastJointsALighterSmoothingInstead) {
  // With decoder_sharp_sigma_frames sigma_s the fast joints give way to S_s(d): the base is
  // S_d(d) + a (S_s(d) - S_d(d)), a as above; a plain fusion of sigma_d = sigma_s gives S_s(d).
  const RestAndRunClip clip;
  const torch::Tensor &d = clip.d, &y = clip.y, &mask = clip.mask, &v = clip.v;
  TemporalFusionOptions o;
  o.observation_sigma_frames = 3.0;
  o.decoder_sigma_frames = 0.7;
  const auto light = TemporalFusion(d, y, mask, v, o);
  o.decoder_sigma_frames = 2.0;
  const auto smoothed = TemporalFusion(d, y, mask, v, o);
  o.decoder_sharp_speed = 0.05;
  const auto raw = TemporalFusion(d, y, mask, v, o);
  o.decoder_sharp_sigma_frames = 0.7;
  const auto sharp = TemporalFusion(d, y, mask, v, o);
  ExpectFastJointBlend(sharp, smoothed, light, 0.05);
  // The running joint keeps some of its jitter, less than the raw form leaves it.
  EXPECT_GT(JitterOf(sharp, 1), JitterOf(smoothed, 1) + 1e-4);
  EXPECT_LT(JitterOf(sharp, 1), JitterOf(raw, 1) - 1e-3);
  o.decoder_sharp_sigma_frames = -1;
  EXPECT_EQ(ErrorOf([&] { TemporalFusion(d, y, mask, v, o); }),
            "TemporalFusion: decoder_sharp_speed and decoder_sharp_sigma_frames must be finite and >= 0, got 0.05 "
            "and -1");
}

TEST(TemporalFusion, RejectsBadInput) {
  const Clip c = RandomClip(5, 2, 5);
  TemporalFusionOptions o;
  o.observation_sigma_frames = -1;
  EXPECT_EQ(ErrorOf([&] { TemporalFusion(c.decoded, c.observed, c.mask, c.variance, o); }),
            "TemporalFusion: kernel widths must be finite and >= 0, got -1 and 0");
  o.observation_sigma_frames = 1;
  EXPECT_EQ(ErrorOf([&] { TemporalFusion(c.decoded, c.observed.narrow(0, 0, 4), c.mask, c.variance, o); }),
            "TemporalFusion: observed must be [5, 2, 3], got [4, 2, 3]");
  EXPECT_EQ(ErrorOf([&] { TemporalFusion(c.decoded, c.observed, c.mask, c.variance.narrow(1, 0, 1), o); }),
            "TemporalFusion: mask and noise_variance must be [5,2], got [5, 1]");
}

}  // namespace
}  // namespace mdvae
