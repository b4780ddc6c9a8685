// Faults a user's machine throws at `mdvae denoise`: a full disk, an output path that cannot be
// a file, a file system that refuses files, a model folder missing its weights or holding
// truncated weights or another model's settings, two processes writing one output, a process
// killed mid-run (and the temporary it leaves, cleared by the next run), and the same for a long
// clip written segment by segment. Each must end in one error line (or a complete result), never
// a partial output, and never touch a previous output or an input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "apps/cli_runner.h"
#include "common/atomic_file.h"
#include "denoise/denoise_test_util.h"
#include "denoise/observation.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

// dir/model (tiny denoiser) and dir/in.npz (25 noisy frames).
std::string FolderWithModelAndClip() {
  const std::string dir = TempDir();
  denoise_test::WriteTinyDenoiserFolder(dir + "/model");
  const BodyModel body = BodyModel::Load(std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz");
  WriteObservation(dir + "/in.npz",
                   denoise_test::NoisyJointObservation(denoise_test::SyntheticMotion(25), body, 0.01));
  return dir;
}

std::string DenoiseLine(const std::string& dir, const std::string& out, const std::string& extra = "") {
  return "\"$MDVAE\" denoise --model '" + dir + "/model' '" + dir + "/in.npz' -o '" + out + "' --progress=false --denoise_stride 3 " + extra;
}

TEST(CliFaults, AFullDiskKeepsThePreviousOutputAndLeavesNoTemporary) {
  const std::string dir = FolderWithModelAndClip();
  const std::string out = dir + "/out.npz";
  WriteText(out, "previous result");
  // A file-size limit of 8 KiB makes the kernel refuse the write (EFBIG) as a full disk
  // refuses it (ENOSPC): the same failed write() for the program. SIGXFSZ ignored, as a
  // full disk sends no signal.
  const CliResult r = RunShell("ulimit -f 8; trap '' XFSZ; " + DenoiseLine(dir, out));
  ExpectOneErrorLine(r, {out, "write failed (", "any previous file is unchanged"});
  EXPECT_EQ(ReadFileToString(out), "previous result");
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

TEST(CliFaults, AnOutputUnderAFileOrAMissingFolderIsOneLineAndNothingWritten) {
  const std::string dir = FolderWithModelAndClip();
  ExpectOneErrorLine(RunShell(DenoiseLine(dir, dir + "/in.npz/out.npz")), {dir + "/in.npz/out.npz"});
  ExpectOneErrorLine(RunShell(DenoiseLine(dir, dir + "/absent/out.npz")), {"does not exist"});
  EXPECT_TRUE(fs::is_regular_file(dir + "/in.npz"));
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

TEST(CliFaults, AModelFolderWithoutItsWeightsNamesTheFolder) {
  const std::string dir = FolderWithModelAndClip();
  fs::remove(dir + "/model/best.npz");
  ExpectOneErrorLine(RunShell(DenoiseLine(dir, dir + "/out.npz")), {dir + "/model"});
  EXPECT_FALSE(fs::exists(dir + "/out.npz"));
}

TEST(CliFaults, ATruncatedCheckpointOrAnotherModelsSettingsNameTheFile) {
  const std::string dir = FolderWithModelAndClip();
  const std::string weights = dir + "/model/best.npz";
  const std::string bytes = ReadFileToString(weights);
  WriteText(weights, bytes.substr(0, bytes.size() / 2));
  ExpectOneErrorLine(RunShell(DenoiseLine(dir, dir + "/out.npz")), {weights});
  WriteText(weights, bytes);
  // The shipped model's denoiser.json beside the tiny model's weights.
  fs::copy_file(std::string(MDVAE_SOURCE_DIR) + "/data/models/default/denoiser.json", dir + "/model/denoiser.json");
  ExpectOneErrorLine(RunShell(DenoiseLine(dir, dir + "/out.npz")),
                     {dir + "/model/denoiser.json", "a denoiser.json of another model?"});
  EXPECT_FALSE(fs::exists(dir + "/out.npz"));
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

TEST(CliFaults, AnOutputOnAFileSystemThatRefusesFilesIsOneLine) {
  // /proc refuses new files even to root (tests run as root, which ignores permission bits):
  // the same failed open() as a read-only mount.
  const std::string dir = FolderWithModelAndClip();
  const std::string input = ReadFileToString(dir + "/in.npz");
  ExpectOneErrorLine(RunShell(DenoiseLine(dir, "/proc/mdvae-denoised.npz")),
                     {"/proc/mdvae-denoised.npz", "cannot open for writing"});
  EXPECT_EQ(ReadFileToString(dir + "/in.npz"), input);
}

TEST(CliFaults, TwoProcessesWritingOneOutputLeaveOneCompleteResult) {
  const std::string dir = FolderWithModelAndClip();
  const std::string out = dir + "/out.npz", reference = dir + "/reference.npz";
  ASSERT_EQ(RunShell(DenoiseLine(dir, reference)).exit_code, 0);
  const CliResult r = RunShell(DenoiseLine(dir, out) + " & " + DenoiseLine(dir, out) + " & wait");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each writes its own temporary and renames it into place: the survivor is whole.
  EXPECT_TRUE(torch::equal(ReadNpz(out).Tensor("joints"), ReadNpz(reference).Tensor("joints")));
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

// A clip longer than a segment is written piece by piece (denoise/denoise_result_writer.h):
// the same file as the clip denoised whole, and a full disk meets the same refusal.
TEST(CliFaults, AClipWrittenSegmentBySegmentIsWholeOrNotWritten) {
  const std::string dir = FolderWithModelAndClip();
  const BodyModel body = BodyModel::Load(std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz");
  // Stored, as np.savez writes it: the segments' frames are read from the file by rows.
  Observation obs = denoise_test::NoisyJointObservation(denoise_test::SyntheticMotion(90), body, 0.01);
  obs.betas = torch::zeros({10}, torch::kFloat64);  // a given shape: every stage is the whole clip's
  WriteObservation(dir + "/in.npz", obs);
  WriteNpz(dir + "/in.npz", ReadNpz(dir + "/in.npz"), /*compress=*/false);
  const std::string segments = "--segment_seconds 1 --segment_margin_seconds 0.5";  // 30-frame cores
  const CliResult whole = RunShell(DenoiseLine(dir, dir + "/whole.npz", "--segment_seconds 0"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const CliResult parts = RunShell(DenoiseLine(dir, dir + "/parts.npz", segments));
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
  EXPECT_NE(parts.out.find("(90 frames, 30 Hz) -> " + dir + "/parts.npz (written in 3 segments)"),
            std::string::npos)
      << parts.out;
  const Npz a = ReadNpz(dir + "/whole.npz"), b = ReadNpz(dir + "/parts.npz");
  EXPECT_EQ(a.Keys(), b.Keys());
  EXPECT_LT(MaxAbsDiff(a.Tensor("joints"), b.Tensor("joints")), 1e-5);  // float32 networks
  EXPECT_TRUE(torch::equal(a.Tensor("mask"), b.Tensor("mask")));
  EXPECT_EQ(b.Tensor("poses").size(0), 90);

  const std::string out = dir + "/out.npz";
  WriteText(out, "previous result");
  const CliResult full = RunShell("ulimit -f 8; trap '' XFSZ; " + DenoiseLine(dir, out, segments));
  ExpectOneErrorLine(full, {out, "cannot write its rows (", "any previous file is unchanged"});
  EXPECT_EQ(ReadFileToString(out), "previous result");
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

TEST(CliFaults, AKilledDenoiseLeavesNoOutput) {
  const std::string dir = FolderWithModelAndClip();
  const std::string out = dir + "/out.npz";
  // Per-clip fine-tuning with far more iterations than 2 s allow, killed without warning.
  const CliResult r = RunShell(DenoiseLine(dir, out, "--mode finetune-clip --finetune_clip_iterations 1000000") +
                               " & pid=$!; sleep 2; kill -9 $pid; wait $pid; echo \"status $?\"");
  EXPECT_NE(r.out.find("status 137"), std::string::npos) << r.out << r.err;  // it was still running
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

// What a SIGKILL cannot clean up, the next run into the same folder does: the temporary of a
// writer that no longer runs goes, one of a live process stays.
TEST(CliFaults, ARunIntoAFolderRemovesAKilledRunsTemporaries) {
  const std::string dir = FolderWithModelAndClip();
  fs::create_directories(dir + "/clips");
  fs::copy_file(dir + "/in.npz", dir + "/clips/in.npz");
  fs::create_directories(dir + "/out");
  const std::string stale = dir + "/out/in.npz.tmp.999999999";  // above any pid_max: no such process
  const std::string live = dir + "/out/other.npz.tmp." + std::to_string(::getpid());
  WriteText(stale, "half a file");
  WriteText(live, "being written");
  const CliResult r = RunShell("\"$MDVAE\" denoise --model '" + dir + "/model' '" + dir + "/clips' -o '" + dir +
                               "/out' --progress=false --denoise_stride 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(dir + "/out: removed 1 temporary file(s) of a killed run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(dir + "/out/in.npz"));
}

}  // namespace
}  // namespace mdvae::testing
