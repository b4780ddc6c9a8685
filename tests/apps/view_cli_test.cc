// `mdvae view` as a user runs it: a page from the shipped sample and a denoise output, and for
// each bad input one error line naming the file and the problem, with no page (nor temporary)
// left behind.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>

#include "apps/cli_runner.h"
#include "common/atomic_file.h"
#include "io/npz.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;
const std::string kViewCliSample = "data/samples/dataset-1_bye_active_001_estimator.npz";
const std::string kViewCliOutput = "tests/fixtures/denoise_outputs/dataset-1_bye_active_001_estimator.regression.npz";

TEST(ViewCli, WritesOnePageFromAnObservationAndAnOutput) {
  const std::string page = TempDir() + "/view.html";
  const auto r = RunMdvae({"view", kViewCliSample, kViewCliOutput, "--view_labels", "noisy,regression", "-o", page});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("view: dataset-1_bye_active_001_estimator: 3 sequence(s) (noisy, ground truth, regression), "
                       "185 frames at 30 fps, reference ground truth\nview: 1 clip(s) -> "),
            std::string::npos)
      << r.out;
  const std::string html = ReadFileToString(page);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("\"label\":\"regression\""), std::string::npos);
  EXPECT_NE(html.find("\"reference\":1"), std::string::npos);
  // Within the stated size: three.js (0.56 MB) and 3 x 185 frames of joints, base64.
  EXPECT_LT(fs::file_size(page), 900u * 1024);
}

TEST(ViewCli, MeshOfTheGroundTruthStaysWithinItsStatedSize) {
  const std::string page = TempDir() + "/mesh.html";
  const auto r = RunMdvae({"view", kViewCliSample, "--view_mesh", "-o", page});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reference ground truth, mesh\n"), std::string::npos) << r.out;
  const std::string html = ReadFileToString(page);
  EXPECT_NE(html.find("\"meshes\":[{"), std::string::npos);
  EXPECT_LT(fs::file_size(page), 1300u * 1024);  // + ~0.35 MB of body, 0.4 KB a frame
}

// --view_clips: one clip per argument, each its own files; the page's selector switches them.
TEST(ViewCli, SeveralClipsOnOnePage) {
  const std::string page = TempDir() + "/clips.html";
  const std::string gaussian = "data/samples/dataset-1_bye_active_001_joints-gaussian.npz";
  const auto r = RunMdvae({"view", "--view_clips", kViewCliSample + "," + kViewCliOutput, gaussian, "-o", page});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("view: dataset-1_bye_active_001_estimator: 3 sequence(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("view: dataset-1_bye_active_001_joints-gaussian: 2 sequence(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("view: 2 clip(s) -> "), std::string::npos) << r.out;
  EXPECT_NE(ReadFileToString(page).find("<title>2 clips</title>"), std::string::npos);
  ExpectOneErrorLine(RunMdvae({"view", "--view_clips", kViewCliSample + ",", "-o", page}),
                     {kViewCliSample + ",: a clip's list of files has an empty name"});
}

TEST(ViewCli, BadInputsGiveOneLineAndNoPage) {
  const std::string dir = TempDir();
  const std::string page = dir + "/view.html";
  Npz no_joints;
  no_joints.Set("fps", torch::tensor(30.0, torch::kFloat64));
  WriteNpz(dir + "/no_joints.npz", no_joints);
  Npz wrong_shape;
  wrong_shape.Set("joints", torch::zeros({10, 22, 2}, torch::kFloat32));
  WriteNpz(dir + "/wrong_shape.npz", wrong_shape);
  Npz nan_only;
  nan_only.Set("joints", torch::full({10, 22, 3}, NAN, torch::kFloat32));
  WriteNpz(dir + "/nan_only.npz", nan_only);
  Npz short_clip;
  short_clip.Set("joints", torch::zeros({10, 22, 3}, torch::kFloat32));
  short_clip.Set("fps", torch::tensor(30.0, torch::kFloat64));
  WriteNpz(dir + "/short.npz", short_clip);
  WriteText(dir + "/not_a_zip.npz", "hello");
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{dir + "/absent.npz"}, {"absent.npz: no such file"}},
      {{dir + "/no_joints.npz"}, {"no_joints.npz: holds no 'joints'"}},
      {{dir + "/wrong_shape.npz"}, {"wrong_shape.npz: 'joints' has shape [10, 22, 2], expected [N,22,3]"}},
      {{dir + "/nan_only.npz"}, {"nan_only.npz: 'joints' holds no finite value"}},
      {{dir + "/not_a_zip.npz"}, {"not_a_zip.npz"}},
      {{kViewCliSample, dir + "/short.npz"}, {"short.npz: 10 frames, but the reference 'ground truth'", "has 185"}},
      {{kViewCliSample, "--view_reference", "7"}, {"--view_reference: 7 is not a sequence index (there are 2)"}},
      {{kViewCliSample, "--view_reference", "99999999999999999999"}, {"--view_reference: 99999999999999999999 is not"}},
      {{kViewCliSample, "--view_reference", "method"}, {"--view_reference: no sequence is labelled 'method'"}},
      {{kViewCliSample, kViewCliOutput, "--view_labels", "one"}, {"--view_labels: 1 label(s) for 2 input file(s)"}},
      {{dir + "/short.npz", "--view_mesh"}, {"short.npz: no input has body parameters"}},
      {{kViewCliSample, "--body", dir + "/absent_body.npz", "--view_mesh"}, {"absent_body.npz"}},
      {{}, {"view: no input file given"}},
  };
  for (const auto& [args, parts] : cases) {
    std::vector<std::string> command = {"view"};
    command.insert(command.end(), args.begin(), args.end());
    command.insert(command.end(), {"-o", page});
    SCOPED_TRACE(args.empty() ? "(no input)" : args[0]);
    ExpectOneErrorLine(RunMdvae(command), parts);
    EXPECT_FALSE(fs::exists(page));
    EXPECT_EQ(TemporaryFilesIn(dir), 0);
  }
  // The page never replaces an input, and without a reference clips of different lengths play.
  ExpectOneErrorLine(RunMdvae({"view", dir + "/short.npz", "-o", dir + "/short.npz"}), {"short.npz"});
  const auto r = RunMdvae({"view", kViewCliSample, dir + "/short.npz", "--view_reference", "none", "-o", page});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reference none"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace mdvae::testing
