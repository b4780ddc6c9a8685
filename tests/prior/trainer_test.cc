#include "prior/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"
#include "io/npz.h"
#include "motion/mirror_state.h"
#include "motion/motion_state.h"
#include "motion/motion_test_helpers.h"
#include "prior/mlp.h"
#include "prior/prior_test_util.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

// Single-threaded so that every reduction happens in the same order.
class TrainerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    threads_ = torch::get_num_threads();
    torch::set_num_threads(1);
    ClearTrainingStop();
  }
  void TearDown() override { torch::set_num_threads(threads_); }
  int threads_ = 1;
};

DvaeConfig Config() {
  DvaeConfig c = prior_test::TinyConfig(StateLayout::kDim);  // T = 6
  c.batch_size = 8;
  c.epochs = 3;
  c.learning_rate = 1e-2;
  return c;
}

// 20 windows: 3 batches (8, 8, 4) per epoch.
torch::Tensor Windows(int64_t n, uint64_t seed) {
  torch::manual_seed(seed);
  return torch::randn({n, 7, StateLayout::kDim});
}

TrainerOptions Options(const std::string& dir) {
  TrainerOptions o;
  o.run_dir = dir;
  o.seed = 5;
  o.progress = false;
  return o;
}

std::vector<std::string> Lines(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(ReadFileToString(path));
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void ExpectSameWeights(MotionDvae a, MotionDvae b) {
  const auto pb = b->named_parameters();
  for (const auto& item : a->named_parameters()) {
    EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
  }
}

torch::Tensor FirstWeight(MotionDvae m) { return m->parameters().front().clone(); }

// A run of `options` (in a fresh folder) stopped after 4 steps, in mid-epoch, and resumed
// ends with `uninterrupted`'s weights bit for bit.
void ExpectAStopAndResumeRepeats(TrainerOptions options, MotionDvae uninterrupted, const torch::Tensor& train,
                                 const torch::Tensor& val) {
  options.run_dir = testing::TempDir();
  options.max_steps = 4;
  Trainer(Config(), options).Train(train, val);
  options.max_steps = 0;
  options.resume = true;
  Trainer resumed(Config(), options);
  EXPECT_TRUE(resumed.Train(train, val).finished);
  ExpectSameWeights(uninterrupted, resumed.model());
}

TEST_F(TrainerTest, KillAndResumeGivesBitIdenticalWeights) {
  const auto train = Windows(20, 1), val = Windows(5, 2);
  const std::string full_dir = testing::TempDir();
  Trainer full(Config(), Options(full_dir));
  const TrainResult r = full.Train(train, val);
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.progress.step, 9);

  // Stopped at the end of epoch 2, resumed by a fresh trainer.
  const std::string two_dir = testing::TempDir();
  TrainerOptions o = Options(two_dir);
  o.max_steps = 6;
  const TrainResult first = Trainer(Config(), o).Train(train, val);
  EXPECT_FALSE(first.finished);
  EXPECT_EQ(first.stop_reason, "max_steps");
  EXPECT_EQ(first.progress.epoch, 2);
  o.max_steps = 0;
  o.resume = true;
  Trainer resumed(Config(), o);
  EXPECT_TRUE(resumed.Train(train, val).finished);
  ExpectSameWeights(full.model(), resumed.model());

  // Stopped in the middle of an epoch (after batch 2 of epoch 1), twice.
  const std::string mid_dir = testing::TempDir();
  o = Options(mid_dir);
  o.max_steps = 5;
  EXPECT_EQ(Trainer(Config(), o).Train(train, val).progress.batch, 2);
  o.resume = true;
  o.max_steps = 1;
  EXPECT_EQ(Trainer(Config(), o).Train(train, val).progress.epoch, 2);
  o.max_steps = 0;
  Trainer mid(Config(), o);
  mid.Train(train, val);
  ExpectSameWeights(full.model(), mid.model());

  // metrics.csv of the resumed runs matches the uninterrupted one except for the seconds.
  auto strip_seconds = [](std::vector<std::string> lines) {
    for (auto& l : lines) l = l.substr(0, l.rfind(','));
    return lines;
  };
  EXPECT_EQ(strip_seconds(Lines(mid_dir + "/metrics.csv")),
            strip_seconds(Lines(full_dir + "/metrics.csv")));
}

TEST_F(TrainerTest, MirrorAugmentationFlipsWindowsAndResumesExactly) {
  const auto train = Windows(20, 1), val = Windows(5, 2);
  // Probability 1 mirrors every window: the same run as one on mirrored windows without it.
  // Both continue one checkpoint, so that they share the state statistics (taken from the
  // data a run starts on).
  const std::string start_dir = testing::TempDir();
  TrainerOptions o = Options(start_dir);
  o.max_steps = 1;
  Trainer(Config(), o).Train(train, val);
  const auto continued = [&](const torch::Tensor& windows, double probability) {
    const std::string dir = testing::TempDir();
    std::filesystem::copy(start_dir, dir, std::filesystem::copy_options::recursive);
    TrainerOptions c = Options(dir);
    c.resume = true;
    c.mirror_probability = probability;
    Trainer t(Config(), c);
    t.Train(windows, val);
    return t.model();
  };
  ExpectSameWeights(continued(train, 1.0), continued(MirrorStates(train), 0.0));
  Trainer always(Config(), [&] {
    TrainerOptions a = Options(testing::TempDir());
    a.mirror_probability = 1.0;
    return a;
  }());
  always.Train(train, val);
  // Probability 0.5 mirrors some windows of each batch: a different run from both...
  o = Options(testing::TempDir());
  o.mirror_probability = 0.5;
  Trainer half(Config(), o);
  half.Train(train, val);
  Trainer plain(Config(), Options(testing::TempDir()));
  plain.Train(train, val);
  EXPECT_FALSE(torch::equal(FirstWeight(half.model()), FirstWeight(plain.model())));
  EXPECT_FALSE(torch::equal(FirstWeight(half.model()), FirstWeight(always.model())));
  // ...and one that a stop and resume in mid-epoch repeats bit for bit.
  ExpectAStopAndResumeRepeats(o, half.model(), train, val);
  // Out of range, or states that are not the motion state, are refused.
  o = Options(testing::TempDir());
  o.mirror_probability = 1.5;
  EXPECT_NE(ErrorOf([&] { Trainer refused(Config(), o); }).find("--train_mirror"), std::string::npos);
  o.mirror_probability = 0.5;
  EXPECT_NE(ErrorOf([&] { Trainer refused(prior_test::TinyConfig(12), o); }).find("state_dim 12"),
            std::string::npos);
}

TEST_F(TrainerTest, DropoutChangesTheRunAndResumesExactly) {
  const auto train = Windows(20, 1), val = Windows(5, 2);
  TrainerOptions o = Options(testing::TempDir());
  o.dropout = 0.3;
  Trainer dropped(Config(), o);
  EXPECT_EQ(SetMlpDropout(*dropped.model(), 0.3), 5);  // d_ini, d_x, d_z, e_ini, e_glob
  const TrainResult r = dropped.Train(train, val);
  EXPECT_TRUE(r.finished);
  Trainer plain(Config(), Options(testing::TempDir()));
  plain.Train(train, val);
  EXPECT_FALSE(torch::equal(FirstWeight(dropped.model()), FirstWeight(plain.model())));
  // A stop in mid-epoch and a resume redraw the same masks: the same weights bit for bit.
  ExpectAStopAndResumeRepeats(o, dropped.model(), train, val);
  o = Options(testing::TempDir());
  o.dropout = -0.1;
  EXPECT_NE(ErrorOf([&] { Trainer refused(Config(), o); }).find("--train_dropout"), std::string::npos);
}

TEST_F(TrainerTest, RecipeKnobsShapeTheKlWeightAndRefuseBadValues) {
  // beta 0.5 with 50/200 of the run annealed: 0.5 * (2/3)/0.75 after epoch 0, then 0.5.
  const std::string dir = testing::TempDir() + "/knobs";
  std::filesystem::remove_all(dir);
  TrainerOptions o = Options(dir);
  o.kl_max = 0.5;
  o.grad_clip_norm = 1e-3;  // tiny: every step is clipped, the run still trains
  Trainer t(Config(), o);
  const TrainResult r = t.Train(Windows(20, 1), Windows(5, 2));
  ASSERT_EQ(r.epochs.size(), 3u);
  EXPECT_NEAR(r.epochs[0].kl_weight, 0.5 * (2.0 / 3.0) / 0.75, 1e-12);
  EXPECT_EQ(r.epochs[2].kl_weight, 0.5);
  // No annealing: the full weight from the first step.
  o.kl_max = 1.0;
  o.kl_anneal_epochs_of_200 = 0;
  std::filesystem::remove_all(dir);
  Trainer flat(Config(), o);
  EXPECT_EQ(flat.Train(Windows(20, 1), Windows(5, 2)).epochs[0].kl_weight, 1.0);
  TrainerOptions bad = Options(dir);
  bad.kl_max = 0;
  EXPECT_THROW({ Trainer refused(Config(), bad); }, Error);
  bad = Options(dir);
  bad.adamax_beta2 = 1.0;
  EXPECT_THROW({ Trainer refused(Config(), bad); }, Error);
  bad = Options(dir);
  bad.grad_clip_norm = -1;
  EXPECT_THROW({ Trainer refused(Config(), bad); }, Error);
}

TEST_F(TrainerTest, WritesMetricsWithTheScaledScheduleAndCheckpoints) {
  const std::string dir = testing::TempDir();
  Trainer t(Config(), Options(dir));
  const TrainResult r = t.Train(Windows(20, 1), Windows(5, 2));
  const auto lines = Lines(dir + "/metrics.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], MetricsCsvHeader());
  // 3 epochs: milestones 50, 80, 140 of 200 become epochs 1, 1, 2.
  ASSERT_EQ(r.epochs.size(), 3u);
  EXPECT_DOUBLE_EQ(r.epochs[0].lr, 1e-2);
  EXPECT_DOUBLE_EQ(r.epochs[1].lr, 2.5e-3);
  EXPECT_DOUBLE_EQ(r.epochs[2].lr, 1.25e-3);
  // KL weight at the last batch of each epoch (0.75 epochs of annealing).
  EXPECT_NEAR(r.epochs[0].kl_weight, (2.0 / 3.0) / 0.75, 1e-12);
  EXPECT_EQ(r.epochs[1].kl_weight, 1.0);
  for (const auto& m : r.epochs) {
    EXPECT_TRUE(std::isfinite(m.train_total));
    EXPECT_GT(m.train_rec, 0);
    EXPECT_TRUE(std::isfinite(m.val_total));
    EXPECT_GT(m.val_joint_error_mm, 0);
  }
  EXPECT_EQ(lines[1].substr(0, 2), "0,");
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.npz"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/best.npz"));
  EXPECT_EQ(LoadDvaeConfig(dir + "/config.json").epochs, 3);

  // A second run into the same folder without resume is refused.
  Trainer again(Config(), Options(dir));
  EXPECT_EQ(ErrorOf([&] { again.Train(Windows(20, 1), Windows(5, 2)); }),
            dir + "/checkpoint.npz: exists; pass --resume to continue it or choose another --out");
  // Resuming on other data is refused too.
  TrainerOptions o = Options(dir);
  o.resume = true;
  Trainer other(Config(), o);
  EXPECT_EQ(ErrorOf([&] { other.Train(Windows(21, 1), Windows(5, 2)); }),
            dir + "/checkpoint.npz: was trained on 20 windows but the data gives 21 (exact resume "
                  "needs the same data)");
}

TEST_F(TrainerTest, ResumingOnNewDataContinuesTheRunFromTheStartOfItsEpoch) {
  const std::string dir = testing::TempDir() + "/new-data";
  std::filesystem::remove_all(dir);
  TrainerOptions o = Options(dir);
  o.max_steps = 4;  // epoch 0 (3 batches) and one batch of epoch 1
  Trainer first(Config(), o);
  const TrainResult stopped = first.Train(Windows(20, 1), Windows(5, 2));
  ASSERT_EQ(stopped.progress.step, 4);
  ASSERT_EQ(stopped.progress.batch, 1);
  // 28 windows (batches 8, 8, 8, 4): epoch 1 is run again whole on them, then epoch 2.
  o.max_steps = 0;
  o.resume = true;
  o.resume_on_new_data = true;
  Trainer more(Config(), o);
  const TrainResult r = more.Train(Windows(28, 3), Windows(5, 2));
  ASSERT_EQ(r.epochs.size(), 2u);
  EXPECT_EQ(r.epochs[0].epoch, 1);
  EXPECT_EQ(r.progress.step, 4 + 2 * 4);
  EXPECT_EQ(r.progress.num_windows, 28);
  // The schedule is the run's: epoch 1's rate (milestones at epochs 1, 1, 2) as in one run.
  EXPECT_DOUBLE_EQ(r.epochs[0].lr, 2.5e-3);
  EXPECT_DOUBLE_EQ(r.epochs[1].lr, 1.25e-3);
  // From here on it resumes exactly on the new data, and refuses the old.
  o.resume_on_new_data = false;
  EXPECT_NE(ErrorOf([&] { Trainer(Config(), o).Train(Windows(20, 1), Windows(5, 2)); })
                .find("was trained on 28 windows but the data gives 20"),
            std::string::npos);
}

TEST_F(TrainerTest, ExtendingAFinishedRunKeepsItsScheduleAndRunsAtTheFinalRate) {
  const std::string dir = testing::TempDir() + "/extended";
  std::filesystem::remove_all(dir);
  Trainer first(Config(), Options(dir));
  ASSERT_EQ(first.Train(Windows(20, 1), Windows(5, 2)).epochs.size(), 3u);
  // Two more epochs on the 3-epoch schedule: lr 1e-2 halved at epochs 1, 1, 2 stays 1.25e-3,
  // the annealed KL weight stays 1.
  TrainerOptions o = Options(dir);
  o.resume = true;
  o.epochs = 5;
  o.schedule_epochs = 3;
  Trainer extended(Config(), o);
  const TrainResult r = extended.Train(Windows(20, 1), Windows(5, 2));
  ASSERT_EQ(r.epochs.size(), 2u);
  for (const auto& m : r.epochs) {
    EXPECT_DOUBLE_EQ(m.lr, 1.25e-3);
    EXPECT_EQ(m.kl_weight, 1.0);
  }
  EXPECT_EQ(extended.options().schedule_epochs, 3);
  // Without it, the schedule follows epochs (5: milestones at epochs 1, 2, 4).
  TrainerOptions rescaled = Options(dir);
  rescaled.epochs = 5;
  EXPECT_EQ(Trainer(Config(), rescaled).options().schedule_epochs, 5);
}

TEST_F(TrainerTest, ResumingWithAnotherKlWeightChoosesTheBestCheckpointAnew) {
  const std::string dir = testing::TempDir() + "/beta";
  std::filesystem::remove_all(dir);
  TrainerOptions o = Options(dir);
  o.kl_anneal_epochs_of_200 = 0;
  DvaeConfig c = Config();
  c.epochs = 2;
  Trainer(c, o).Train(Windows(20, 1), Windows(5, 2));
  const auto step_of = [](const std::string& path) {
    return static_cast<int64_t>(ReadNpz(path).Get("step").ScalarAsDouble(path));
  };
  ASSERT_EQ(step_of(dir + "/best.npz"), step_of(dir + "/checkpoint.npz"));
  // One more epoch with the KL counted four times: its validation loss is on another scale, so
  // it is the best of the new objective whatever the old best was.
  o.resume = true;
  o.kl_max = 4.0;
  c.epochs = 3;
  const TrainResult r = Trainer(c, o).Train(Windows(20, 1), Windows(5, 2));
  ASSERT_EQ(r.epochs.size(), 1u);
  EXPECT_EQ(step_of(dir + "/best.npz"), step_of(dir + "/checkpoint.npz"));
  EXPECT_EQ(ReadNpz(dir + "/best.npz").Get("best_val_kl_weight").ScalarAsDouble("best"), 4.0);
  EXPECT_EQ(r.progress.best_val_loss, r.epochs[0].val_total);
}

TEST_F(TrainerTest, StopRequestSavesAndReturns) {
  const std::string dir = testing::TempDir();
  RequestTrainingStop();
  const TrainResult r = Trainer(Config(), Options(dir)).Train(Windows(20, 1), torch::Tensor());
  ClearTrainingStop();
  EXPECT_EQ(r.stop_reason, "signal");
  EXPECT_EQ(r.progress.step, 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.npz"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/best.npz"));  // no validation data
}

// RunEpoch's progress and stop check come from the caller: a reporter sees every epoch and
// step, and a stop check's reason ends the run mid-epoch with a checkpoint.
class CountingReporter : public TrainingProgressReporter {
 public:
  void StartEpoch(int64_t, int64_t epochs, int64_t num_batches) override {
    ++epochs_started;
    last_epochs = epochs;
    last_num_batches = num_batches;
  }
  void Step(int64_t, int64_t, const std::string&) override { ++steps; }
  void FinishEpoch(const std::string&) override { ++epochs_finished; }
  int epochs_started = 0, epochs_finished = 0, steps = 0;
  int64_t last_epochs = 0, last_num_batches = 0;
};

TEST_F(TrainerTest, HooksReportEveryStepAndStopWhereTheyAsk) {
  const std::string dir = testing::TempDir();
  CountingReporter reporter;
  TrainingHooks hooks;
  hooks.progress = &reporter;
  hooks.stop = [](int64_t steps, double) { return steps >= 4 ? std::string("test stop") : std::string(); };
  const TrainResult r = Trainer(Config(), Options(dir)).Train(Windows(20, 1), torch::Tensor(), hooks);
  EXPECT_EQ(r.stop_reason, "test stop");
  EXPECT_FALSE(r.finished);
  EXPECT_EQ(r.progress.step, 4);  // epoch 0's 3 batches, then one of epoch 1
  EXPECT_EQ(r.progress.epoch, 1);
  EXPECT_EQ(r.epochs.size(), 1u);
  EXPECT_EQ(reporter.steps, 4);
  EXPECT_EQ(reporter.epochs_started, 2);
  EXPECT_EQ(reporter.epochs_finished, 2);
  EXPECT_EQ(reporter.last_epochs, 3);
  EXPECT_EQ(reporter.last_num_batches, 3);
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.npz"));
}

TEST_F(TrainerTest, ValidationJointErrorIsTheMeanJointDistanceInMillimetres) {
  // A model whose every output is zero: the error is the mean norm of the target joints.
  DvaeConfig c = prior_test::TinyConfig(StateLayout::kDim);
  MotionDvae m(c);
  {
    torch::NoGradGuard g;
    m->decoder()->output()->named_parameters()["output.weight"].zero_();
    m->decoder()->output()->named_parameters()["output.bias"].zero_();
  }
  torch::manual_seed(3);
  const auto w = torch::randn({3, c.window + 1, c.state_dim});
  const ValidationResult v = Validate(m, w, DvaeLossOptions{}, 2);
  const auto joints = StateLayout::kJoints.Of(w.slice(1, 1)).reshape({3, c.window, 22, 3});
  const double expected = joints.square().sum(-1).sqrt().mean().item<double>() * 10.0;  // cm -> mm
  EXPECT_NEAR(v.joint_error_mm, expected, 1e-4 * expected);
}

}  // namespace
}  // namespace mdvae
