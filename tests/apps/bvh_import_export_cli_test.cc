// import-bvh / export-bvh at the command line: the round trip through files,
// and bad input (one line naming the file and the problem, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

const std::string kBandai = "data/mocap/dataset-1_bow_angry_001.bvh";

// A two-joint take whose names no built-in map knows.
const char* kOddRig =
    "HIERARCHY\nROOT Pelvis\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Xrotation Yrotation\n  JOINT Thigh.L\n  {\n    OFFSET 0 -40 0\n    CHANNELS 3 Zrotation Xrotation "
    "Yrotation\n    End Site\n    {\n      OFFSET 0 -40 0\n    }\n  }\n}\nMOTION\n";

TEST(BvhCli, ImportExportImportKeepsTheMotion) {
  const std::string dir = TempDir();
  auto r = RunMdvae({"import-bvh", kBandai, "-o", dir + "/a.npz", "--max_frames", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunMdvae({"export-bvh", dir + "/a.npz", "-o", dir + "/a.bvh"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunMdvae({"import-bvh", dir + "/a.bvh", "-o", dir + "/b.npz"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("joint map 'smpl'"), std::string::npos) << r.out;
  const torch::Tensor a = ReadNpz(dir + "/a.npz").Tensor("fit_joints");
  const torch::Tensor b = ReadNpz(dir + "/b.npz").Tensor("fit_joints");
  ASSERT_EQ(a.sizes(), b.sizes());
  const torch::Tensor d = (a - b).norm(2, {2});
  const double mean = d.mean().item<double>(), worst = d.max().item<double>();
  std::printf("import -> export -> import: joint difference mean %.3f mm, max %.3f mm\n",
              1000.0 * mean, 1000.0 * worst);
  // The CLI's real-take budget stops each frame once its cost stops falling
  // (SequenceToBodyBvh's test bounds the fit itself at 1 mm).
  EXPECT_LT(mean, 1e-3);
  EXPECT_LT(worst, 3e-3);
  // On the studio's rig, at its rate.
  r = RunMdvae({"export-bvh", dir + "/a.npz", "-o", dir + "/rig.bvh", "--rig", kBandai});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunMdvae({"bvh-info", dir + "/rig.bvh"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(BvhCli, ExportRefusesBadInputWithOneLine) {
  const std::string dir = TempDir();
  auto r = RunMdvae({"import-bvh", kBandai, "-o", dir + "/a.npz", "--max_frames", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Never over an input.
  ExpectOneErrorLine(RunMdvae({"export-bvh", dir + "/a.npz", "-o", dir + "/a.npz"}), {dir + "/a.npz",
                     "overwrite the input"});
  // --joint_map without --rig.
  ExpectOneErrorLine(RunMdvae({"export-bvh", dir + "/a.npz", "-o", dir + "/x.bvh", "--joint_map", "m.json"}), {"export-bvh", "pass --rig"});
  // A rig no built-in map fits.
  WriteText(dir + "/odd.bvh", std::string(kOddRig) + "Frames: 1\nFrame Time: 0.0333\n0 90 0 0 0 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"export-bvh", dir + "/a.npz", "-o", dir + "/x.bvh", "--rig", dir + "/odd.bvh"}), {dir + "/odd.bvh", "unmapped BVH joints: Pelvis, Thigh.L"});
  // A sequence with a frame rate of 0.
  Npz npz = ReadNpz(dir + "/a.npz");
  npz.Set("mocap_framerate", torch::zeros({}, torch::kFloat64));
  WriteNpz(dir + "/rate0.npz", npz);
  ExpectOneErrorLine(RunMdvae({"export-bvh", dir + "/rate0.npz", "-o", dir + "/x.bvh"}), {dir + "/rate0.npz",
                     "frame rate"});
  EXPECT_FALSE(fs::exists(dir + "/x.bvh"));
}

TEST(BvhCli, ImportRefusesBadTakesWithOneLine) {
  const std::string dir = TempDir();
  const std::string out = dir + "/out.npz";
  WriteText(dir + "/odd.bvh", std::string(kOddRig) + "Frames: 1\nFrame Time: 0.0333\n0 90 0 0 0 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"import-bvh", dir + "/odd.bvh", "-o", out}), {dir + "/odd.bvh",
                     "unmapped BVH joints: Pelvis, Thigh.L"});
  WriteText(dir + "/map.json", "{\"joints\": {\"Pelvis\": \"pelvis\", \"Knee.L\": \"left_knee\"}}");
  ExpectOneErrorLine(RunMdvae({"import-bvh", dir + "/odd.bvh", "-o", out, "--joint_map", dir + "/map.json"}), {dir + "/map.json", "BVH joint 'Knee.L' is not in " + dir + "/odd.bvh"});
  WriteText(dir + "/zero.bvh", std::string(kOddRig) + "Frames: 0\nFrame Time: 0.0333\n");
  ExpectOneErrorLine(RunMdvae({"import-bvh", dir + "/zero.bvh", "-o", out}), {dir + "/zero.bvh", "0 frames"});
  WriteText(dir + "/nan.bvh", std::string(kOddRig) + "Frames: 1\nFrame Time: 0.0333\n0 90 0 0 nan 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"import-bvh", dir + "/nan.bvh", "-o", out}), {dir + "/nan.bvh", "NaN"});
  WriteText(dir + "/rate.bvh", std::string(kOddRig) + "Frames: 1\nFrame Time: 0\n0 90 0 0 0 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"import-bvh", dir + "/rate.bvh", "-o", out}), {dir + "/rate.bvh", "Frame Time"});
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace mdvae::testing
