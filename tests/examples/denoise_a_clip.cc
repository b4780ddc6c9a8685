// The README's C++ example, compiled and run here so that it cannot go stale: the lines
// between the two markers appear verbatim in README.md ("Denoising from C++"), and the test
// below runs them on a committed sample.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "io_torch/npy_tensor.h"
#include "test_support.h"

// [README: denoise a clip]
#include <iostream>

#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "smpl/body_model.h"

void DenoiseAClip(const std::string& model_dir, const std::string& body_path, const std::string& in_path,
                  const std::string& out_path) {
  const mdvae::MotionDenoiser model = mdvae::LoadDenoiserFolder(model_dir);
  const mdvae::BodyModel body = mdvae::BodyModel::Load(body_path);
  mdvae::DenoiseOptions options;  // unset inference settings: those of MODEL_DIR/denoiser.json
  options.mode = mdvae::DenoiseMode::kOptimize;
  options.latent_fit.solver.max_num_iterations = 10;  // a ceres::GradientProblemSolver::Options
  mdvae::DenoiseSummary summary;
  const mdvae::DenoiseResult result =
      mdvae::Denoise(model, body, mdvae::ReadObservation(in_path), in_path, options, &summary);
  std::cout << summary.OneLine() << "\n";  // Ceres's summary is summary.latent_fit.solver
  mdvae::WriteDenoiseResult(out_path, result);
}
// [README: end]

namespace mdvae {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The lines between the markers of this file.
std::string ExampleCode() {
  const std::string text = ReadText(std::string(MDVAE_SOURCE_DIR) + "/tests/examples/denoise_a_clip.cc");
  const std::string begin = "// [README: denoise a clip]\n", end = "// [README: end]";
  const size_t a = text.find(begin), b = text.find(end);
  if (a == std::string::npos || b == std::string::npos) return "";
  return text.substr(a + begin.size(), b - a - begin.size());
}

TEST(ReadmeExample, IsInTheReadmeVerbatim) {
  const std::string code = ExampleCode();
  ASSERT_GT(code.size(), 200u);
  EXPECT_NE(ReadText(std::string(MDVAE_SOURCE_DIR) + "/README.md").find(code), std::string::npos)
      << "README.md does not show tests/examples/denoise_a_clip.cc's example as it is";
}

TEST(ReadmeExample, DenoisesASample) {
  const std::string source = MDVAE_SOURCE_DIR;
  const std::string in = source + "/data/samples/dataset-1_bye_active_001_joints-gaussian.npz";
  const std::string out = testing::TempDir() + "/denoised.npz";
  DenoiseAClip(source + "/data/models/default", source + "/data/body/neutral.npz", in, out);
  const Npz result = ReadNpz(out);
  const Npz input = ReadNpz(in);
  EXPECT_EQ(result.Tensor("joints").sizes(), input.Tensor("joints").sizes());
  EXPECT_TRUE(torch::isfinite(result.Tensor("joints")).all().item<bool>());
}

}  // namespace
}  // namespace mdvae
