// DenoiseResultWriter: a long clip's pieces, written as they come, make the file that
// WriteDenoiseResult writes for the joined result (every key, every value), and a piece that
// does not continue the ones before it is refused by name with nothing written.
#include "denoise/denoise_result_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "denoise/clip_segments.h"
#include "denoise/denoise.h"
#include "denoise/denoise_test_util.h"
#include "io/npz.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;
using testing::ErrorOf;

std::vector<DenoiseResult> PiecesOf(const Observation& obs, const BodyModel& body, const MotionDenoiser& model,
                                    double segment_seconds) {
  DenoiseOptions options;
  options.stride = 3;
  options.segment_seconds = segment_seconds;
  options.segment_margin_seconds = 0.5;
  std::vector<DenoiseResult> pieces;
  DenoiseInPieces(model, body, obs, "long.npz", options, [&](DenoiseResult&& p) { pieces.push_back(std::move(p)); });
  return pieces;
}

TEST(DenoiseResultWriter, PiecesWrittenAsTheyComeMakeTheJoinedResultsFile) {
  const BodyModel body = TinyBody();
  const MotionDenoiser model = TinyDenoiser();
  const Observation obs = NoisyJointObservation(SyntheticMotion(140), body, 0.02, 5);
  const std::vector<DenoiseResult> pieces = PiecesOf(obs, body, model, 2.0);
  ASSERT_EQ(pieces.size(), 3u);  // cores [0, 60), [60, 120), [120, 140)
  const std::string dir = testing::TempDir();
  DenoiseResultWriter writer(dir + "/pieces.npz");
  for (const DenoiseResult& p : pieces) writer.Append(p);
  EXPECT_EQ(writer.frames(), 140);
  EXPECT_FALSE(std::filesystem::exists(dir + "/pieces.npz"));  // nothing before Commit
  writer.Commit(1.25);
  DenoiseResult joined = ConcatDenoiseResults(pieces);
  joined.runtime_s = 1.25;
  WriteDenoiseResult(dir + "/joined.npz", joined);

  const Npz got = ReadNpz(dir + "/pieces.npz"), want = ReadNpz(dir + "/joined.npz");
  ASSERT_EQ(got.Keys(), want.Keys());
  for (const std::string& key : want.Keys()) {
    EXPECT_EQ(got.Get(key).dtype, want.Get(key).dtype) << key;
    EXPECT_EQ(got.Get(key).shape, want.Get(key).shape) << key;
    EXPECT_EQ(got.Get(key).data, want.Get(key).data) << key;
  }
  EXPECT_EQ(got.Get("joints").shape[0], 140);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(DenoiseResultWriter, APieceOfAnotherBodyIsRefusedAndNothingIsWritten) {
  const BodyModel body = TinyBody();
  const MotionDenoiser model = TinyDenoiser();
  const Observation obs = NoisyJointObservation(SyntheticMotion(80), body, 0.02, 5);
  const std::vector<DenoiseResult> pieces = PiecesOf(obs, body, model, 2.0);
  ASSERT_EQ(pieces.size(), 2u);  // cores [0, 60), [60, 80)
  DenoiseResult other = pieces[1];
  other.noise_variance = torch::cat({other.noise_variance, other.noise_variance}, 1);  // 44 joints a frame
  const std::string path = testing::TempDir() + "/refused.npz";
  {
    DenoiseResultWriter writer(path);
    writer.Append(pieces[0]);
    EXPECT_EQ(ErrorOf([&] { writer.Append(other); }),
              path + ": key 'noise_variance': rows of <f8 (20, 44) do not continue <f8 rows of shape (22,)");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  for (const auto& e : std::filesystem::directory_iterator(testing::TempDir())) {
    EXPECT_EQ(e.path().string().find("refused.npz"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace mdvae
