#include "prior/checkpoint.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "common/atomic_file.h"
#include "io_torch/npy_tensor.h"
#include "prior/dvae_loss.h"
#include "motion/motion_test_helpers.h"
#include "prior/prior_test_util.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

// A model, an optimiser that has taken one step, and a used generator.
struct Trained {
  MotionDvae model;
  std::unique_ptr<Adamax> optim;
  at::Generator rng = at::make_generator<at::CPUGeneratorImpl>(7);
  explicit Trained(const DvaeConfig& c) : model(c) {
    optim = std::make_unique<Adamax>(model->parameters(), AdamaxOptions(1e-2));
    const auto w = torch::randn({4, c.window + 1, c.state_dim});
    const auto out = model->Forward(w, true, rng);
    DvaeLoss(out, w, DvaeLossOptions{}).total.backward();
    optim->step();
  }
};

TrainingProgress SomeProgress() {
  TrainingProgress p;
  p.epoch = 3;
  p.batch = 2;
  p.step = 41;
  p.seed = 9;
  p.num_windows = 123;
  p.best_val_loss = 12.5;
  p.best_val_kl_weight = 4.0;
  p.epoch_sums = {1, 2, 3, 4, 5};
  p.epoch_seconds = 6.25;
  return p;
}

TEST(CheckpointTest, RoundTripRestoresWeightsOptimiserGeneratorAndProgress) {
  const DvaeConfig c = prior_test::TinyConfig();
  Trained a(c);
  const std::string path = testing::TempDir() + "/checkpoint.npz";
  SaveCheckpoint(path, a.model, a.optim.get(), &a.rng, SomeProgress());

  torch::manual_seed(123);  // different initial weights
  MotionDvae b(c);
  Adamax optim(b->parameters(), AdamaxOptions(1e-2));
  auto rng = at::make_generator<at::CPUGeneratorImpl>(1);
  TrainingProgress p;
  LoadCheckpoint(path, b, &optim, &rng, &p);

  const auto pa = a.model->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  int with_state = 0;
  for (const auto& item : pa) {
    EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
    const AdamaxParamState* sa = a.optim->StateOf(item.value());
    const AdamaxParamState* sb = optim.StateOf(pb[item.key()]);
    if (sa == nullptr) {  // no gradient reached it (h^lat_T's LSTM step is never run)
      EXPECT_EQ(sb, nullptr) << item.key();
      continue;
    }
    ++with_state;
    ASSERT_NE(sb, nullptr) << item.key();
    EXPECT_EQ(sb->step(), 1);
    EXPECT_TRUE(torch::equal(sa->exp_avg(), sb->exp_avg()));
    EXPECT_TRUE(torch::equal(sa->exp_inf(), sb->exp_inf()));
  }
  EXPECT_GT(with_state, static_cast<int>(pa.size()) - 4);
  // The generator continues where the saved one was.
  EXPECT_TRUE(torch::equal(torch::randn({5}, a.rng), torch::randn({5}, rng)));
  EXPECT_EQ(p.epoch, 3);
  EXPECT_EQ(p.batch, 2);
  EXPECT_EQ(p.step, 41);
  EXPECT_EQ(p.seed, 9);
  EXPECT_EQ(p.num_windows, 123);
  EXPECT_EQ(p.best_val_loss, 12.5);
  EXPECT_EQ(p.best_val_kl_weight, 4.0);
  EXPECT_EQ(p.epoch_sums, (std::vector<double>{1, 2, 3, 4, 5}));
  EXPECT_EQ(p.epoch_seconds, 6.25);
}

TEST(CheckpointTest, KeysAreTheDocumentedOnes) {
  const DvaeConfig c = prior_test::TinyConfig();
  Trained a(c);
  const std::string path = testing::TempDir() + "/checkpoint.npz";
  SaveCheckpoint(path, a.model, a.optim.get(), &a.rng, SomeProgress());
  const Npz npz = ReadNpz(path);
  for (const char* key : {"model/decoder.lstm.weight_ih", "model/encoder.posterior.output.bias",
                          "optim/decoder.lstm.weight_ih/exp_avg",
                          "optim/decoder.lstm.weight_ih/exp_inf", "optim/decoder.lstm.weight_ih/step",
                          "rng/torch", "epoch", "batch", "step", "data/seed", "data/num_windows",
                          "best_val_loss", "best_val_kl_weight", "train/sums", "train/seconds", "config"}) {
    EXPECT_TRUE(npz.Has(key)) << key;
  }
  EXPECT_EQ(npz.Get("rng/torch").dtype, DType::kUInt8);
  EXPECT_EQ(npz.Get("config").dtype, DType::kUnicode);
  EXPECT_EQ(npz.Get("epoch").shape, std::vector<int64_t>{});
  EXPECT_EQ(DvaeConfigFromJson(npz.Get("config").text, "config").lstm_hidden, c.lstm_hidden);
  EXPECT_EQ(ReadCheckpointConfig(path).name, c.name);
}

TEST(CheckpointTest, RefusesAnotherConfigWithOneLineAndChangesNothing) {
  DvaeConfig small = prior_test::TinyConfig();
  small.name = "cpu";
  small.lstm_hidden = 8;
  Trained a(small);
  const std::string path = testing::TempDir() + "/checkpoint.npz";
  SaveCheckpoint(path, a.model, a.optim.get(), &a.rng, SomeProgress());
  const std::string before = ReadFileToString(path);

  DvaeConfig big = small;
  big.name = "paper";
  big.lstm_hidden = 16;
  MotionDvae b(big);
  const auto w0 = b->named_parameters()["decoder.lstm.weight_ih"].clone();
  EXPECT_EQ(ErrorOf([&] { LoadCheckpoint(path, b, nullptr, nullptr, nullptr); }),
            path + ": checkpoint config 'cpu' (lstm_hidden 8) does not match the requested "
                   "config 'paper' (lstm_hidden 16)");
  EXPECT_TRUE(torch::equal(w0, b->named_parameters()["decoder.lstm.weight_ih"]));
  EXPECT_EQ(ReadFileToString(path), before);

  // Same sizes but another output form: the weights would mean something else.
  DvaeConfig offset = small;
  offset.decoder_output = "offset";
  MotionDvae o(offset);
  EXPECT_EQ(ErrorOf([&] { LoadCheckpoint(path, o, nullptr, nullptr, nullptr); }),
            path + ": checkpoint config 'cpu' (decoder_output absolute) does not match the requested "
                   "config 'cpu' (decoder_output offset)");

  // Same sizes under another name are accepted; training settings may differ.
  DvaeConfig renamed = small;
  renamed.name = "mine";
  renamed.epochs = 99;
  MotionDvae c(renamed);
  LoadCheckpoint(path, c, nullptr, nullptr, nullptr);
  EXPECT_TRUE(torch::equal(c->named_parameters()["decoder.lstm.weight_ih"],
                           a.model->named_parameters()["decoder.lstm.weight_ih"]));
}

TEST(CheckpointTest, TruncatedFileIsRefusedAndModelUntouched) {
  const DvaeConfig c = prior_test::TinyConfig();
  Trained a(c);
  const std::string dir = testing::TempDir();
  SaveCheckpoint(dir + "/full.npz", a.model, a.optim.get(), &a.rng, SomeProgress());
  const std::string bytes = ReadFileToString(dir + "/full.npz");
  WriteFileAtomically(dir + "/cut.npz", bytes.substr(0, bytes.size() / 2));
  MotionDvae b(c);
  const auto w0 = b->named_parameters()["prior.head.output.weight"].clone();
  const std::string msg = ErrorOf([&] { LoadCheckpoint(dir + "/cut.npz", b, nullptr, nullptr, nullptr); });
  EXPECT_EQ(msg.rfind(dir + "/cut.npz: ", 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  EXPECT_TRUE(torch::equal(w0, b->named_parameters()["prior.head.output.weight"]));
  EXPECT_EQ(ErrorOf([&] { LoadCheckpoint(dir + "/none.npz", b, nullptr, nullptr, nullptr); }),
            dir + "/none.npz: checkpoint not found");
}

TEST(CheckpointTest, FindModelCheckpointPrefersBest) {
  const std::string dir = testing::TempDir();
  EXPECT_EQ(ErrorOf([&] { FindModelCheckpoint(dir); }),
            dir + ": no best.npz or checkpoint.npz (not a training run folder?)");
  MotionDvae m(prior_test::TinyConfig());
  SaveCheckpoint(dir + "/checkpoint.npz", m, nullptr, nullptr, {});
  EXPECT_EQ(FindModelCheckpoint(dir), dir + "/checkpoint.npz");
  SaveCheckpoint(dir + "/best.npz", m, nullptr, nullptr, {});
  EXPECT_EQ(FindModelCheckpoint(dir), dir + "/best.npz");
  const MotionDvae loaded = LoadModelFromCheckpoint(dir + "/best.npz");
  EXPECT_TRUE(torch::equal(loaded->named_parameters()["decoder.output.output.weight"],
                           m->named_parameters()["decoder.output.output.weight"]));
}

}  // namespace
}  // namespace mdvae
