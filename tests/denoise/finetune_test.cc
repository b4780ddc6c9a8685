#include "denoise/finetune.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"
#include "denoise/denoise_test_util.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/finetune_checkpoint.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;

std::vector<ObservationClip> NoisyClips(const BodyModel& body, int count) {
  JointIkOptions ik;
  ik.iterations = 10;
  std::vector<ObservationClip> clips;
  for (int k = 0; k < count; ++k) {
    const Observation o = NoisyJointObservation(SyntheticMotion(16, 30.0, 0.7 * k), body, 0.03, 10 + k);
    clips.push_back(ClipFromObservation(o, body, "clip" + std::to_string(k) + ".npz", ik));
  }
  return clips;
}

// Small batches, a fast learning rate, no early stop: `epochs` epochs into `dir`.
FinetuneOptions SmallFinetuneOptions(const std::string& dir, int epochs) {
  FinetuneOptions options;
  options.max_epochs = epochs;
  options.patience = 100;
  options.batch_size = 4;
  options.learning_rate = 3e-3;
  options.stride = 2;
  options.out_dir = dir;
  return options;
}

TEST(Finetune, ReducesTheLossAndLeavesThePriorFrozen) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser(5);
  const auto clips = NoisyClips(body, 3);
  std::map<std::string, torch::Tensor> frozen;
  for (const auto& item : model->dvae()->named_parameters()) {
    if (item.key().rfind("encoder.", 0) != 0) frozen[item.key()] = item.value().clone();
  }
  const std::string dir = testing::TempDir() + "/model";
  FinetuneOptions options = SmallFinetuneOptions(dir, 25);
  options.anneal_epochs = 0;
  const FinetuneResult r = FinetuneDenoiser(model, body, clips, options);
  ASSERT_EQ(r.epochs.size(), 25u);
  EXPECT_GT(r.train_windows, 0);
  EXPECT_GT(r.val_windows, 0);
  EXPECT_LT(r.epochs.back().train_loss, 0.7 * r.epochs.front().train_loss);
  EXPECT_LT(r.best_val_loss, r.epochs.front().val_loss);
  for (const auto& item : model->dvae()->named_parameters()) {
    if (frozen.count(item.key())) {
      EXPECT_TRUE(torch::equal(item.value(), frozen[item.key()])) << item.key();
    }
  }
  // Files: metrics with one row per epoch, the config, and a loadable best model.
  const std::string csv = ReadFileToString(dir + "/metrics.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 26);
  EXPECT_TRUE(std::filesystem::exists(dir + "/denoiser.json"));
  MotionDenoiser loaded = LoadDenoiser(FindDenoiserCheckpoint(dir));
  SaveDenoiser(dir + "/again.npz", model, 0);
  MotionDenoiser last = LoadDenoiser(dir + "/again.npz");
  const auto a = model->named_parameters(), b = last->named_parameters();
  for (const auto& item : a) EXPECT_TRUE(torch::equal(item.value(), b[item.key()])) << item.key();
  EXPECT_EQ(loaded->config().window, 6);
}

TEST(Finetune, TrainsTheEncoderOfAResidualPrior) {
  // The posterior chain steps the frozen decoder and reads s_t - mu_x(t-1): fine-tuning moves
  // e_glob, leaves the decoder as it was, and the saved model keeps its posterior_state.
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser(12, "residual");
  const auto params = model->named_parameters();
  const auto e_glob = params["dvae.encoder.posterior.hidden1.weight"].clone();
  const auto d_h = params["dvae.decoder.lstm.weight_ih"].clone();
  const std::string dir = testing::TempDir() + "/residual-model";
  const FinetuneOptions options = SmallFinetuneOptions(dir, 3);
  const FinetuneResult r = FinetuneDenoiser(model, body, NoisyClips(body, 2), options);
  ASSERT_EQ(r.epochs.size(), 3u);
  for (const auto& e : r.epochs) EXPECT_TRUE(std::isfinite(e.train_loss) && std::isfinite(e.val_loss));
  EXPECT_FALSE(torch::equal(params["dvae.encoder.posterior.hidden1.weight"], e_glob));
  EXPECT_TRUE(torch::equal(params["dvae.decoder.lstm.weight_ih"], d_h));
  EXPECT_EQ(LoadDenoiser(FindDenoiserCheckpoint(dir))->dvae()->config().posterior_state, "residual");
}

TEST(Finetune, EarlyStoppingAndErrors) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser(6);
  FinetuneOptions options;
  options.max_epochs = 50;
  options.patience = 1;
  options.learning_rate = 0.0;  // nothing can improve: stops after patience epochs
  const FinetuneResult r = FinetuneDenoiser(model, body, NoisyClips(body, 2), options);
  EXPECT_EQ(r.epochs.size(), 2u);
  EXPECT_EQ(r.best_epoch, 0);
  EXPECT_DOUBLE_EQ(r.epochs[0].kl_weight, 1.0 / 20.0);  // default annealing over 20 epochs
  // The annealing ends at max_kl_weight: 0.4 * min(1, (epoch + 1) / 2).
  FinetuneOptions capped = options;
  capped.anneal_epochs = 2;
  capped.max_kl_weight = 0.4;
  capped.patience = 3;
  const FinetuneResult c = FinetuneDenoiser(model, body, NoisyClips(body, 2), capped);
  ASSERT_EQ(c.epochs.size(), 4u);  // lr 0: the best stays epoch 0, then 3 epochs of patience
  EXPECT_DOUBLE_EQ(c.epochs[0].kl_weight, 0.2);
  EXPECT_DOUBLE_EQ(c.epochs[1].kl_weight, 0.4);
  EXPECT_DOUBLE_EQ(c.epochs[3].kl_weight, 0.4);
  EXPECT_THROW(FinetuneDenoiser(model, body, {}, options), Error);
}

// Rows of metrics.csv without the seconds column (wall time differs between runs).
std::vector<std::string> MetricsWithoutSeconds(const std::string& csv) {
  std::vector<std::string> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

TEST(Finetune, AResumedRunContinuesExactlyWhereItStopped) {
  // Four epochs in one go against two, a stop, and two more resumed from checkpoint.npz into a
  // freshly built model: the same weights, the same metrics, the same best epoch. Without the
  // restored Adamax state (its bias correction restarts) or generator (another window order and
  // other samples) the weights would differ.
  const BodyModel body = TinyBody();
  const auto clips = NoisyClips(body, 3);
  const std::string whole = testing::TempDir() + "/resume-whole", parts = testing::TempDir() + "/resume-parts";
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(parts);
  MotionDenoiser a = TinyDenoiser(7);
  const FinetuneResult ra = FinetuneDenoiser(a, body, clips, SmallFinetuneOptions(whole, 4));

  MotionDenoiser b = TinyDenoiser(7);
  FinetuneOptions first = SmallFinetuneOptions(parts, 4);
  first.time_budget_minutes = 1e-9;  // reached by the first epoch
  const FinetuneResult rb1 = FinetuneDenoiser(b, body, clips, first);
  ASSERT_EQ(rb1.epochs.size(), 1u);
  EXPECT_EQ(rb1.stop_reason, "time budget");
  FinetuneOptions second = SmallFinetuneOptions(parts, 2);
  second.resume = true;
  MotionDenoiser c = TinyDenoiser(99);  // other initial weights: all of them come from the file
  const FinetuneResult rc1 = FinetuneDenoiser(c, body, clips, second);
  ASSERT_EQ(rc1.epochs.size(), 1u);
  EXPECT_EQ(rc1.first_epoch, 1);
  second.max_epochs = 4;
  MotionDenoiser d = TinyDenoiser(99);
  const FinetuneResult rd = FinetuneDenoiser(d, body, clips, second);
  ASSERT_EQ(rd.epochs.size(), 2u);
  EXPECT_EQ(rd.first_epoch, 2);
  EXPECT_EQ(rd.stop_reason, "max_epochs");
  EXPECT_EQ(rd.best_epoch, ra.best_epoch);
  EXPECT_DOUBLE_EQ(rd.epochs.back().val_loss, ra.epochs.back().val_loss);

  const auto pa = a->named_parameters(), pd = d->named_parameters();
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pd[item.key()])) << item.key();
  EXPECT_EQ(MetricsWithoutSeconds(ReadFileToString(whole + "/metrics.csv")),
            MetricsWithoutSeconds(ReadFileToString(parts + "/metrics.csv")));
  // The checkpoint is a denoiser file as well, and best.npz is the best epoch's.
  const MotionDenoiser loaded = LoadDenoiser(parts + "/checkpoint.npz");
  for (const auto& item : loaded->named_parameters()) EXPECT_TRUE(torch::equal(item.value(), pd[item.key()]));
}

TEST(Finetune, ResumeRefusesWhatItCannotContinue) {
  const BodyModel body = TinyBody();
  const auto clips = NoisyClips(body, 3);
  const std::string dir = testing::TempDir() + "/resume-refusals";
  std::filesystem::remove_all(dir);
  MotionDenoiser model = TinyDenoiser(3);
  FinetuneOptions options = SmallFinetuneOptions(dir, 1);
  options.resume = true;
  EXPECT_EQ(testing::ErrorOf([&] { FinetuneDenoiser(model, body, clips, options); }),
            dir + "/checkpoint.npz: checkpoint not found (nothing to resume)");
  options.resume = false;
  FinetuneDenoiser(model, body, clips, options);
  // A second run into the same folder would overwrite the first.
  EXPECT_EQ(testing::ErrorOf([&] { FinetuneDenoiser(model, body, clips, options); }),
            dir + "/checkpoint.npz: exists; pass --resume to continue it or choose another -o");
  // Other clips give another split.
  options.resume = true;
  options.max_epochs = 2;
  EXPECT_THAT(testing::ErrorOf([&] { FinetuneDenoiser(model, body, NoisyClips(body, 2), options); }),
              ::testing::HasSubstr("exact resume needs the same clips and stride"));
  // best.npz holds weights only, and a model of other sizes is refused with nothing changed.
  Adamax optimizer(model->TrainableParameters());
  EXPECT_EQ(testing::ErrorOf([&] { LoadFinetuneCheckpoint(dir + "/best.npz", model, &optimizer, nullptr, nullptr); }),
            dir + "/best.npz: holds no fine-tuning state (a best.npz, or written before runs could resume)");
  torch::manual_seed(4);
  DvaeConfig wider = TinyDvaeConfig();
  wider.lstm_hidden = 24;
  MotionDenoiser other(MotionDvae(wider), TinyDenoiserConfig());
  const auto before = other->named_parameters()["dvae.decoder.lstm.weight_ih"].clone();
  Adamax other_optimizer(other->TrainableParameters());
  EXPECT_THAT(
      testing::ErrorOf([&] { LoadFinetuneCheckpoint(dir + "/checkpoint.npz", other, &other_optimizer, nullptr, nullptr); }),
      ::testing::HasSubstr("has shape"));
  EXPECT_TRUE(torch::equal(other->named_parameters()["dvae.decoder.lstm.weight_ih"], before));
}

}  // namespace
}  // namespace mdvae
