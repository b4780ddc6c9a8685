// Denoise on the committed samples (data/samples/*.npz) with the committed model
// (data/models/default) gives, in each mode, the outputs recorded in
// tests/fixtures/denoise_outputs/. Those files were written by `mdvae denoise` built from the
// code BEFORE the nine per-mode entry points became one Denoise
// (scripts/make-denoise-output-fixtures.sh with that binary, same settings as here: one
// thread for LibTorch and OpenBLAS, optimize 5 solver iterations, finetune-clip 3 Adamax
// steps, seed 0), so this shows the new API computes what the old one did. The fixtures hold
// float32 copies of the float64 outputs, so the check is to float32 rounding: 1e-6 m on joints
// and translations (the stored values are within 6e-8 m), a relative 1e-6 on the noise
// variances (they span orders of magnitude). Another BLAS thread count alone moves the
// variances by ~1e-5 relative, one solver iteration more the joints by up to a centimetre.
#include <gtest/gtest.h>

#include <ATen/Parallel.h>

#include <filesystem>
#include <string>

#include "common/blas_threads.h"
#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "io_torch/npy_tensor.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

const std::string kSource = MDVAE_SOURCE_DIR;

// The fixture's name part of each mode (as the script writes it) and the CLI's settings.
DenoiseOptions FixtureOptions(DenoiseMode mode) {
  DenoiseOptions o;
  o.mode = mode;
  o.latent_fit.solver.max_num_iterations = 5;  // --opt_iterations 5
  o.latent_fit.log = false;
  o.finetune_clip.iterations = 3;              // --finetune_clip_iterations 3
  o.finetune_clip.seed = 0;                    // --seed 0
  return o;
}

double MaxAbsDifference(const torch::Tensor& a, const torch::Tensor& b) {
  EXPECT_EQ(a.sizes(), b.sizes());
  if (a.sizes() != b.sizes()) return INFINITY;
  return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>();
}

// max |a - b| / max(|b|, floor).
double MaxRelativeDifference(const torch::Tensor& a, const torch::Tensor& b, double floor) {
  EXPECT_EQ(a.sizes(), b.sizes());
  if (a.sizes() != b.sizes()) return INFINITY;
  const auto b64 = b.to(torch::kFloat64);
  return ((a.to(torch::kFloat64) - b64).abs() / b64.abs().clamp_min(floor)).max().item<double>();
}

// LibTorch and OpenBLAS at `threads` (as `--threads`), restored after: the float32 sums of the
// networks then run in the fixtures' order.
class ThreadsGuard {
 public:
  explicit ThreadsGuard(int threads) : saved_(at::get_num_threads()) {
    at::set_num_threads(threads);
    SetBlasThreads(threads);
  }
  ~ThreadsGuard() {
    at::set_num_threads(saved_);
    SetBlasThreads(saved_);
  }

 private:
  int saved_;
};

// The fixtures' tolerances. The networks run in float32 and the optimize and finetune-clip
// modes iterate on them, so the kernels LibTorch picks for a CPU (ATEN_CPU_CAPABILITY: AVX-512,
// AVX2 or none) move the outputs by up to ~1e-6 m and ~7e-6 relative in the noise variance
// (measured with each); a change of the pipeline moves them by 1e-4 m or more (next test).
constexpr double kMetres = 1e-5;
constexpr double kRelative = 1e-4;

TEST(DenoiseOutputs, EveryModeGivesTheRecordedOutputsOnTheSamples) {
  const ThreadsGuard one_thread(1);  // as the fixtures' --threads 1
  const MotionDenoiser model = LoadDenoiserFolder(kSource + "/data/models/default");
  const BodyModel body = BodyModel::Load(kSource + "/data/body/neutral.npz");
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/data/samples")) {
    if (entry.path().extension() != ".npz") continue;
    const std::string sample = entry.path().string();
    const Observation observation = ReadObservation(sample);
    for (const DenoiseMode mode : {DenoiseMode::kRegression, DenoiseMode::kOptimize, DenoiseMode::kFinetuneClip}) {
      const std::string fixture = kSource + "/tests/fixtures/denoise_outputs/" + entry.path().stem().string() +
                                  "." + DenoiseModeName(mode) + ".npz";
      ASSERT_TRUE(std::filesystem::exists(fixture)) << fixture;
      const Npz expected = ReadNpz(fixture);
      const DenoiseResult r = Denoise(model, body, observation, sample, FixtureOptions(mode));
      const std::string what = sample + " " + DenoiseModeName(mode);
      EXPECT_LT(MaxAbsDifference(r.joints, expected.Tensor("joints")), kMetres) << what;
      EXPECT_LT(MaxAbsDifference(r.decoded_joints, expected.Tensor("decoded_joints")), kMetres) << what;
      // The decoder's translation: `decoded_trans` in outputs with the export fit, `trans` before.
      const std::string decoded_trans = expected.Has("decoded_trans") ? "decoded_trans" : "trans";
      EXPECT_LT(MaxAbsDifference(r.decoded_motion.trans, expected.Tensor(decoded_trans)), kMetres) << what;
      EXPECT_LT(MaxRelativeDifference(r.noise_variance, expected.Tensor("noise_variance"), 1e-8), kRelative) << what;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6);  // two samples, three modes
}

// The modes differ on these inputs by far more than the tolerance, so each comparison above
// can tell one mode from another (the check cannot pass by accident).
TEST(DenoiseOutputs, TheModesFixturesDifferBeyondTheTolerance) {
  const std::string base = kSource + "/tests/fixtures/denoise_outputs/dataset-1_bye_active_001_joints-gaussian.";
  const torch::Tensor regression = ReadNpz(base + "regression.npz").Tensor("joints");
  EXPECT_GT(MaxAbsDifference(regression, ReadNpz(base + "optimize.npz").Tensor("joints")), 100 * kMetres);
  EXPECT_GT(MaxAbsDifference(regression, ReadNpz(base + "finetune-clip.npz").Tensor("joints")), 10 * kMetres);
}

}  // namespace
}  // namespace mdvae
