// `mdvae finetune --finetune_init` as a user runs it after training the prior further: the new
// run starts from the earlier denoiser's encoder and predictors, past the KL annealing.
#include <gtest/gtest.h>

#include <string>

#include "apps/cli_runner.h"
#include "apps/tiny_training_inputs.h"
#include "common/atomic_file.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

// The KL weight of the first epoch in MODEL_DIR/metrics.csv (second column of the first row).
std::string FirstKlWeight(const std::string& model) {
  const std::string metrics = ReadFileToString(model + "/metrics.csv");
  const size_t row = metrics.find('\n') + 1, a = metrics.find(',', row) + 1;
  return metrics.substr(a, metrics.find(',', a) - a);
}

TEST(FinetuneInitCli, StartsFromAnEarlierDenoiserWithoutAnnealingUnlessAsked) {
  const std::string data = TinyDataset(), prior = TempDir() + "/prior", noisy = TempDir() + "/noisy",
                    first = TempDir() + "/first";
  ASSERT_EQ(RunShell(TrainLine(data, prior, "--epochs 1")).exit_code, 0);
  WriteTinyNoisyClips(noisy);
  const CliResult cold = RunShell(FinetuneLine(prior, noisy, first, "--finetune_epochs 1"));
  ASSERT_EQ(cold.exit_code, 0) << cold.err;
  EXPECT_EQ(FirstKlWeight(first), "0.2");  // the default 5-epoch annealing
  // The prior trained one epoch further, then a warm start from the first denoiser.
  ASSERT_EQ(RunShell(TrainLine(data, prior, "--epochs 2 --resume")).exit_code, 0);
  const std::string warm = TempDir() + "/warm";
  const CliResult r = RunShell(FinetuneLine(prior, noisy, warm, "--finetune_epochs 1 --finetune_init '" + first + "'"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("finetune: encoder and predictors from " + first + "/best.npz, KL annealing over 0 epochs"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(FirstKlWeight(warm), "1");
  // An annealing asked for is kept.
  const std::string annealed = TempDir() + "/annealed";
  ASSERT_EQ(RunShell(FinetuneLine(prior, noisy, annealed,
                                  "--finetune_epochs 1 --finetune_anneal_epochs 5 --finetune_init '" + first + "'"))
                .exit_code,
            0);
  EXPECT_EQ(FirstKlWeight(annealed), "0.2");
}

TEST(FinetuneInitCli, RefusesAPriorOrAFolderWithoutADenoiser) {
  const std::string data = TinyDataset(), prior = TempDir() + "/prior", noisy = TempDir() + "/noisy";
  ASSERT_EQ(RunShell(TrainLine(data, prior, "--epochs 1")).exit_code, 0);
  WriteTinyNoisyClips(noisy);
  ExpectOneErrorLine(RunShell(FinetuneLine(prior, noisy, TempDir() + "/a", "--finetune_init '" + prior + "'")),
                     {prior + "/best.npz", "holds no denoiser config"});
  const std::string empty = TempDir() + "/empty";
  ExpectOneErrorLine(RunShell("mkdir -p '" + empty + "' && " +
                              FinetuneLine(prior, noisy, TempDir() + "/b", "--finetune_init '" + empty + "'")),
                     {empty, "no best.npz or checkpoint.npz"});
}

}  // namespace
}  // namespace mdvae::testing
