// mdvae-denoise, the LibTorch-free program, as a user runs it: the shipped sample denoised
// by it and by `mdvae denoise --mode regression` (two processes, the same files to 1e-5);
// no LibTorch library among its dependencies; and bad input, a missing model, an output that
// cannot be written or a request that needs LibTorch ending in one line that names the file
// or flag, with nothing written.
#include <gtest/gtest.h>

#include <filesystem>

#include "apps/cli_runner.h"
#include "bvh/bvh_reader.h"
#include "io/io_test_helpers.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSample = "data/samples/dataset-1_bye_active_001_joints-gaussian.npz";

std::string Runtime() { return std::string("\"") + MDVAE_DENOISE_BINARY + "\" --model data/models/default "; }

TEST(RuntimeCli, DenoisesTheShippedSampleAsMdvaeDoes) {
  const std::string dir = TempDir();
  const CliResult lean = RunShell(Runtime() + kSample + " -o '" + dir + "/lean.npz'");
  ASSERT_EQ(lean.exit_code, 0) << lean.err;
  EXPECT_NE(lean.out.find("denoise: " + kSample + " (185 frames, 30 Hz) -> " + dir + "/lean.npz"), std::string::npos)
      << lean.out;
  EXPECT_NE(lean.out.find("export fit: 185 frames"), std::string::npos) << lean.out;
  const CliResult full = RunShell("\"$MDVAE\" denoise --model data/models/default --mode regression " + kSample +
                                  " -o '" + dir + "/full.npz'");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const Npz a = ReadNpz(dir + "/full.npz"), b = ReadNpz(dir + "/lean.npz");
  ASSERT_EQ(a.Keys(), b.Keys());
  for (const std::string& key : a.Keys()) {
    if (key == "runtime_s" || a.Get(key).dtype == DType::kUnicode) continue;
    EXPECT_LT(MaxAbsDiff(a.Tensor(key), b.Tensor(key)), 1e-5) << key;
  }
}

// A clip longer than --segment_seconds is read, denoised and written a segment at a time by
// both programs: the same file, and the same BVH from the pieces' motion.
TEST(RuntimeCli, DenoisesALongClipInSegmentsAsMdvaeDoes) {
  const std::string dir = TempDir();
  const std::string segments = " --segment_seconds 2 --segment_margin_seconds 1 ";
  const CliResult lean = RunShell(Runtime() + kSample + segments + " -o '" + dir + "/lean.npz' --bvh '" + dir +
                                  "/lean.bvh'");
  ASSERT_EQ(lean.exit_code, 0) << lean.err;
  EXPECT_NE(lean.out.find("(185 frames, 30 Hz) -> " + dir + "/lean.npz (written in 3 segments)"), std::string::npos)
      << lean.out;
  const CliResult full = RunShell("\"$MDVAE\" denoise --model data/models/default " + kSample + segments + " -o '" +
                                  dir + "/full.npz' --bvh '" + dir + "/full.bvh'");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  EXPECT_NE(full.out.find("(written in 3 segments)"), std::string::npos) << full.out;
  const Npz a = ReadNpz(dir + "/full.npz"), b = ReadNpz(dir + "/lean.npz");
  ASSERT_EQ(a.Keys(), b.Keys());
  for (const std::string& key : a.Keys()) {
    if (key == "runtime_s" || a.Get(key).dtype == DType::kUnicode) continue;
    EXPECT_LT(MaxAbsDiff(a.Tensor(key), b.Tensor(key)), 5e-5) << key;  // fitted rotations: see runtime_equivalence_test
  }
  EXPECT_EQ(b.Get("joints").shape[0], 185);
  const BvhClip x = ReadBvh(dir + "/full.bvh"), y = ReadBvh(dir + "/lean.bvh");
  ASSERT_EQ(y.frames.rows(), 185);
  EXPECT_LT((x.frames - y.frames).cwiseAbs().maxCoeff(), 1e-2);  // degrees and centimetres
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos);
}

// A long clip read a segment at a time whose file is damaged in its last frame (one bit, by
// the CRC-32 alone) is refused by both programs at the last segment, and nothing is written.
TEST(RuntimeCli, ADamagedLongClipIsRefusedAtItsLastSegmentAndNothingIsWritten) {
  const std::string dir = TempDir();
  const std::string damaged = dir + "/damaged.npz";
  const Npz sample = ReadNpz(kSample);
  WriteNpz(damaged, sample, /*compress=*/false);
  ASSERT_TRUE(DamageLastElement(damaged, sample.Get("joints")));
  const std::string segments = " --segment_seconds 2 --segment_margin_seconds 1 ";
  for (const std::string& program : {Runtime(), std::string("\"$MDVAE\" denoise --model data/models/default ")}) {
    ExpectOneErrorLine(RunShell(program + "'" + damaged + "'" + segments + " -o '" + dir + "/out.npz' --bvh '" + dir +
                                "/out.bvh'"),
                       {damaged, "entry 'joints.npy' fails its CRC-32 check"});
  }
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string(), "damaged.npz");
}

TEST(RuntimeCli, WritesTheBodyBvhAsMdvaeDoes) {
  const std::string dir = TempDir();
  const CliResult lean = RunShell(Runtime() + kSample + " -o '" + dir + "/lean.npz' --bvh '" + dir + "/lean.bvh'");
  ASSERT_EQ(lean.exit_code, 0) << lean.err;
  EXPECT_NE(lean.out.find("-> " + dir + "/lean.bvh (BVH on the body's skeleton)"), std::string::npos) << lean.out;
  const CliResult full = RunShell("\"$MDVAE\" denoise --model data/models/default " + kSample + " -o '" + dir +
                                  "/full.npz' --bvh '" + dir + "/full.bvh'");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const BvhClip a = ReadBvh(dir + "/full.bvh"), b = ReadBvh(dir + "/lean.bvh");
  ASSERT_EQ(a.num_joints(), b.num_joints());
  for (int j = 0; j < a.num_joints(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_LT((a.joints[j].offset - b.joints[j].offset).norm(), 1e-5) << a.joints[j].name;  // cm
  }
  EXPECT_EQ(a.frame_time, b.frame_time);
  ASSERT_EQ(a.frames.rows(), 185);
  ASSERT_EQ(b.frames.rows(), 185);
  // Degrees and centimetres: the two programs' written poses agree to 1e-5 rad.
  EXPECT_LT((a.frames - b.frames).cwiseAbs().maxCoeff(), 1e-3);
  // Several inputs: one take per input in the --bvh folder.
  const CliResult many = RunShell(Runtime() + "data/samples -o '" + dir + "/outs' --bvh '" + dir + "/takes'");
  ASSERT_EQ(many.exit_code, 0) << many.err;
  for (const auto& e : fs::directory_iterator("data/samples")) {
    if (e.path().extension() != ".npz") continue;
    EXPECT_TRUE(fs::exists(dir + "/takes/" + e.path().stem().string() + ".bvh")) << e.path();
  }
}

TEST(RuntimeCli, LinksNoLibTorch) {
  const CliResult r = RunShell(std::string("ldd \"") + MDVAE_DENOISE_BINARY + "\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("libopenblas"), std::string::npos) << r.out;  // ldd did list the libraries
  for (const char* lib : {"libtorch", "libc10", "libcaffe2", "libopencv"}) {
    EXPECT_EQ(r.out.find(lib), std::string::npos) << lib << " in\n" << r.out;
  }
}

TEST(RuntimeCli, BadInputAndRequestsThatNeedLibTorchAreOneLineAndWriteNothing) {
  const std::string dir = TempDir();
  const std::string out = dir + "/out.npz";
  WriteText(dir + "/truncated.npz", "PK\x03\x04 truncated");
  ExpectOneErrorLine(RunShell(Runtime() + "'" + dir + "/truncated.npz' -o '" + out + "'"), {dir + "/truncated.npz"});
  ExpectOneErrorLine(RunShell(Runtime() + "'" + dir + "/absent.npz' -o '" + out + "'"),
                     {dir + "/absent.npz", "no such file"});
  ExpectOneErrorLine(RunShell(Runtime() + kSample + " -o '" + out + "' --mode optimize"),
                     {"--mode", "mdvae denoise --mode optimize"});
  ExpectOneErrorLine(RunShell(Runtime() + kSample + " -o '" + out + "' --bvh '" + dir + "/out.bvh' --rig x.bvh"),
                     {"--rig", "mdvae export-bvh"});
  ExpectOneErrorLine(RunShell(Runtime() + kSample + " -o '" + out + "' --denoise_stride 0"), {"--denoise_stride"});
  ExpectOneErrorLine(RunShell(Runtime() + kSample + " -o '" + dir + "/truncated.npz/out.npz'"),
                     {dir + "/truncated.npz/out.npz"});
  ExpectOneErrorLine(RunShell(std::string("\"") + MDVAE_DENOISE_BINARY + "\" --model '" + dir + "' " + kSample +
                              " -o '" + out + "'"),
                     {dir, "no best.npz or checkpoint.npz"});
  ExpectOneErrorLine(RunShell(Runtime() + kSample + " -o " + kSample), {kSample});  // never overwrites an input
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir + "/out.bvh"));
}

}  // namespace
}  // namespace mdvae::testing
