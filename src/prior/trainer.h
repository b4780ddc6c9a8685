// Motion-DVAE training (seed Sec. 1.3-1.4): Adamax with HuMoR's step schedule scaled
// to the run's epochs, KL annealing 0 -> 1 over the first quarter, loss = DvaeLoss
// (reconstruction + KL + SMPL regulariser), per-epoch validation with posterior means,
// metrics.csv, checkpoints every epoch and on a stop request, exact resume, and
// optional data parallelism (prior/distributed.h).
//
// Exact resume: epoch e's data order is randperm from a generator seeded with seed + e;
// the sampling generator, Adamax state, epoch/batch position and the partial epoch sums
// are checkpointed, so on one thread a run stopped anywhere and resumed ends with
// bit-identical weights to one that never stopped.
#pragma once

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "prior/adamax.h"
#include "prior/body_regulariser.h"
#include "prior/checkpoint.h"
#include "prior/distributed.h"
#include "config/dvae_config.h"
#include "prior/dvae_loss.h"
#include "prior/motion_dvae.h"
#include "prior/trainer_options.h"
#include "smpl/body_model_data.h"

namespace mdvae {

struct EpochMetrics {
  int64_t epoch = 0;  // 0-based
  double lr = 0, kl_weight = 0;  // kl_weight at the end of the epoch
  double train_rec = 0, train_kl = 0, train_reg = 0, train_total = 0;  // means per window
  double val_total = NAN, val_joint_error_mm = NAN;  // NaN without validation data
  double seconds = 0;
};
// The metrics.csv header and one row.
std::string MetricsCsvHeader();
std::string MetricsCsvRow(const EpochMetrics& m);

struct ValidationResult {
  double total = 0;           // DvaeLoss with kl_weight 1, per window
  double joint_error_mm = 0;  // mean distance of the decoded joint slots, frames 1..T
                              // (NaN when the state is not the D = 201 motion state)
};
// Posterior means (no sampling), no gradients. windows [W,T+1,D], W >= 1.
ValidationResult Validate(MotionDvae& model, const torch::Tensor& windows,
                          const DvaeLossOptions& loss_options, int64_t batch_size);

struct TrainResult {
  bool finished = false;       // all epochs done (false: stopped early, checkpoint saved)
  std::string stop_reason;     // "finished", "signal", "time budget", "max_steps"
  TrainingProgress progress;   // where it stands now
  std::vector<EpochMetrics> epochs;  // epochs completed in this invocation
};

// How a training run reports its progress: one epoch at a time, step by step (the default
// is a ProgressBar on stderr, rank 0, when TrainerOptions::progress).
class TrainingProgressReporter {
 public:
  virtual ~TrainingProgressReporter() = default;
  // epoch is 0-based; num_batches steps make the epoch.
  virtual void StartEpoch(int64_t epoch, int64_t epochs, int64_t num_batches) = 0;
  // After each step: batches done in the epoch, windows processed, the running loss fields.
  virtual void Step(int64_t batches_done, int64_t windows, const std::string& fields) = 0;
  // The epoch's steps are over (finished or stopped).
  virtual void FinishEpoch(const std::string& fields) = 0;
};

// Asked after every step with the steps taken in this Train call and the minutes since it
// started; a non-empty reason ("signal", "time budget", "max_steps") stops the run with a
// checkpoint. With data parallelism any rank's reason stops every rank.
using TrainingStopCheck = std::function<std::string(int64_t steps_this_call, double minutes)>;

// What Train is given besides the data; a null reporter or empty stop check: the defaults.
struct TrainingHooks {
  TrainingProgressReporter* progress = nullptr;
  TrainingStopCheck stop;
};

// SIGINT / SIGTERM ask a running Train to stop after its current step (a second
// signal terminates at once). RequestTrainingStop does the same from code.
void InstallTrainingSignalHandlers();
void RequestTrainingStop();
void ClearTrainingStop();

class Trainer {
 public:
  // body: the regulariser's M_beta (empty: no regulariser). dist: null for one process.
  Trainer(const DvaeConfig& config, TrainerOptions options, StateToBody body = {},
          DistributedContext* dist = nullptr);

  // train [W,T+1,D] float32; val may be undefined or empty (no validation, no best.npz).
  // Throws mdvae::Error for mismatched data, an existing RUN_DIR/checkpoint.npz without
  // resume, or a checkpoint that does not fit (nothing in RUN_DIR is written then).
  // The stages: ResumeOrStart, then per epoch RunEpoch (its steps, until the epoch ends or a
  // stop check fires) and FinishEpoch (validation, metrics, checkpoints).
  TrainResult Train(const torch::Tensor& train, const torch::Tensor& val);
  TrainResult Train(const torch::Tensor& train, const torch::Tensor& val, const TrainingHooks& hooks);

  MotionDvae model() const { return model_; }
  const DvaeConfig& config() const { return config_; }  // with the effective epochs/batch/lr
  const TrainerOptions& options() const { return options_; }  // resolved (ResolveTrainerOptions)

 private:
  bool is_main() const { return dist_ == nullptr || dist_->is_main(); }
  int rank() const { return dist_ ? dist_->rank() : 0; }
  int world() const { return dist_ ? dist_->world_size() : 1; }
  void SaveLatest(const TrainingProgress& p);
  void AppendMetrics(const EpochMetrics& m);

  // Why RunEpoch returned: the epoch's last step was taken, or a stop check fired before it.
  enum class EpochStop { kEpochDone, kStopped };
  struct EpochRun {             // what RunEpoch hands to FinishEpoch
    EpochStop why = EpochStop::kEpochDone;
    std::string stop_reason;    // non-empty when a stop check fired (also on the last step)
    double lr = 0, kl_weight = 0;
    // The epoch's wall time: seconds_before (its resumed parts) + the time since start.
    double seconds_before = 0;
    std::chrono::steady_clock::time_point start;
    double Seconds() const {
      return seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  };
  struct RunState;              // the loop's fixed settings (trainer.cc)

  void CheckData(const torch::Tensor& train, const torch::Tensor& val) const;
  // A fresh run (state statistics from the training windows) or the exact resume of
  // RUN_DIR/checkpoint.npz; writes RUN_DIR/config.json.
  TrainingProgress ResumeOrStart(const torch::Tensor& train);
  EpochRun RunEpoch(const torch::Tensor& train, RunState& run, TrainingProgress* p);
  EpochMetrics FinishEpoch(const torch::Tensor& val, const RunState& run, const EpochRun& epoch,
                           TrainingProgress* p);

  DvaeConfig config_;
  TrainerOptions options_;
  StateToBody body_;
  DistributedContext* dist_;
  MotionDvae model_{nullptr};
  std::unique_ptr<Adamax> optimizer_;
  at::Generator rng_;  // reparameterisation noise
};

}  // namespace mdvae
