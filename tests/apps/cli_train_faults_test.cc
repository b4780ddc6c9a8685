// Faults during `mdvae train` and `mdvae finetune`, the programs long runs live in: a disk that
// fills while a checkpoint is written, and a process killed without warning. The run folder must
// keep its last complete checkpoint, hold no temporary, and resume from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "apps/cli_runner.h"
#include "apps/tiny_training_inputs.h"
#include "common/atomic_file.h"
#include "io/npz.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

int64_t StepOf(const std::string& checkpoint) {
  return static_cast<int64_t>(ReadNpz(checkpoint).Get("step").ScalarAsDouble(checkpoint));
}

// Runs `command` in the background and kills it without warning half a second after it has
// saved dir/checkpoint.npz (waited for, not timed: a loaded machine may take a minute); the
// output ends in "status 137" when the kill landed.
CliResult KillAfterFirstCheckpoint(const std::string& command, const std::string& dir) {
  return RunShell(command + " & pid=$!; for i in $(seq 1200); do [ -f '" + dir +
                  "/checkpoint.npz' ] && break; sleep 0.1; done; sleep 0.5; kill -9 $pid; wait $pid; echo \"status $?\"");
}

TEST(CliTrainFaults, AFullDiskKeepsTheLastCheckpointAndTheRunResumes) {
  const std::string data = TinyDataset(), run = TempDir() + "/run";
  ASSERT_EQ(RunShell(TrainLine(data, run, "--epochs 1")).exit_code, 0);
  const std::string checkpoint = run + "/checkpoint.npz";
  const std::string before = ReadFileToString(checkpoint);
  const int64_t steps_per_epoch = StepOf(checkpoint);
  ASSERT_GT(before.size(), 64u * 1024u);  // larger than the limit below
  // 64 KiB per file: the next checkpoint's write fails as on a full disk (see cli_faults_test).
  const CliResult full = RunShell("ulimit -f 64; trap '' XFSZ; " + TrainLine(data, run, "--resume --epochs 2"));
  ExpectOneErrorLine(full, {checkpoint, "write failed ("});
  EXPECT_EQ(ReadFileToString(checkpoint), before);
  EXPECT_EQ(TemporaryFilesIn(run), 0);
  // Room again: the run goes on from the checkpoint that survived.
  const CliResult resumed = RunShell(TrainLine(data, run, "--resume --epochs 2"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(StepOf(checkpoint), 2 * steps_per_epoch);
}

TEST(CliTrainFaults, AKilledRunLeavesACompleteCheckpointThatResumes) {
  const std::string data = TinyDataset(), run = TempDir() + "/run";
  // Far more epochs than the test waits for, killed after its first checkpoint.
  const CliResult killed = KillAfterFirstCheckpoint(TrainLine(data, run, "--epochs 100000"), run);
  EXPECT_NE(killed.out.find("status 137"), std::string::npos) << killed.out << killed.err;
  const std::string checkpoint = run + "/checkpoint.npz";
  ASSERT_TRUE(fs::exists(checkpoint));
  const int64_t step = StepOf(checkpoint);  // reads: the file is whole
  EXPECT_GT(step, 0);
  // The killed run goes on where its checkpoint stands: three more steps, then a clean stop.
  // A temporary the kill may have caught in the middle of a write is gone then.
  const CliResult resumed =
      RunShell(TrainLine(data, run, "--epochs 100000 --resume --train_max_steps 3"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(StepOf(checkpoint), step + 3);
  EXPECT_EQ(TemporaryFilesIn(run), 0);
}

int64_t EpochOf(const std::string& checkpoint) {
  return static_cast<int64_t>(ReadNpz(checkpoint).Get("finetune/epochs_done").ScalarAsDouble(checkpoint));
}

TEST(CliTrainFaults, AKilledFinetuneLeavesACompleteCheckpointThatResumes) {
  // A tiny prior (one epoch) and three noisy clips.
  const std::string data = TinyDataset(), prior = TempDir() + "/prior", noisy = TempDir() + "/noisy",
                    model = TempDir() + "/model";
  ASSERT_EQ(RunShell(TrainLine(data, prior, "--epochs 1")).exit_code, 0);
  WriteTinyNoisyClips(noisy);
  const auto line = [&](const std::string& extra) { return FinetuneLine(prior, noisy, model, extra); };
  const CliResult killed = KillAfterFirstCheckpoint(line("--finetune_epochs 100000 --finetune_patience 100000"), model);
  EXPECT_NE(killed.out.find("status 137"), std::string::npos) << killed.out << killed.err;
  const std::string checkpoint = model + "/checkpoint.npz";
  ASSERT_TRUE(fs::exists(checkpoint));
  const int64_t epochs = EpochOf(checkpoint);  // reads: the file is whole
  EXPECT_GT(epochs, 0);
  // Run again without --resume, it would overwrite the run: refused, the checkpoint untouched.
  const std::string before = ReadFileToString(checkpoint);
  ExpectOneErrorLine(RunShell(line("--finetune_epochs 100000")),
                     {checkpoint, "exists; pass --resume to continue it or choose another -o"});
  EXPECT_EQ(ReadFileToString(checkpoint), before);
  // Resumed: two more epochs, then a clean stop; no temporary the kill may have left.
  const CliResult resumed = RunShell(line("--resume --finetune_epochs " + std::to_string(epochs + 2)));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("finetune: epochs " + std::to_string(epochs + 1) + "-" + std::to_string(epochs + 2) +
                             " (max_epochs)"),
            std::string::npos)
      << resumed.out;
  EXPECT_EQ(EpochOf(checkpoint), epochs + 2);
  EXPECT_EQ(TemporaryFilesIn(model), 0);
  const std::string metrics = ReadFileToString(model + "/metrics.csv");
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), epochs + 3);  // header + one row per epoch
}

}  // namespace
}  // namespace mdvae::testing
