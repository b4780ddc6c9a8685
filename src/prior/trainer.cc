#include "prior/trainer.h"

#include <glog/logging.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "common/atomic_file.h"
#include "prior/state_normalizer.h"
#include "common/error.h"
#include "geometry/rotations.h"
#include "motion/mirror_state.h"
#include "prior/window_sampling.h"
#include "motion/motion_state.h"
#include "kernels/state_units.h"
#include "common/progress_bar.h"
#include "prior/internal/training_schedule.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

std::atomic<int> g_stop_signals{0};

void OnStopSignal(int sig) {
  if (g_stop_signals.fetch_add(1) >= 1) {  // second signal: the user insists
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

// Sums kept per epoch (and in checkpoints): window-weighted loss terms and the count.
enum EpochSum { kRec, kKl, kReg, kTotal, kWindows, kNumSums };

std::string Fields(const std::vector<double>& sums) {
  const double n = std::max(1.0, sums[kWindows]);
  char buf[160];
  std::snprintf(buf, sizeof(buf), "rec %.2f kl %.2f reg %.2f total %.2f", sums[kRec] / n,
                sums[kKl] / n, sums[kReg] / n, sums[kTotal] / n);
  return buf;
}

std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

void InstallTrainingSignalHandlers() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}
void RequestTrainingStop() { g_stop_signals.store(1); }
void ClearTrainingStop() { g_stop_signals.store(0); }

std::string MetricsCsvHeader() {
  return "epoch,lr,kl_weight,train_rec,train_kl,train_reg,train_total,val_total,val_joint_error_mm,"
         "seconds";
}

std::string MetricsCsvRow(const EpochMetrics& m) {
  std::ostringstream s;
  s << m.epoch << "," << Num(m.lr) << "," << Num(m.kl_weight) << "," << Num(m.train_rec) << ","
    << Num(m.train_kl) << "," << Num(m.train_reg) << "," << Num(m.train_total) << ","
    << Num(m.val_total) << "," << Num(m.val_joint_error_mm) << "," << Num(m.seconds);
  return s.str();
}

// The augmentation of TrainerOptions::mirror_probability: each window of the (shard of the)
// batch is mirrored with that probability. The draws come from a generator seeded by the
// run's seed, the step and the rank, not from the sampler's, so that switching the
// augmentation on or off leaves the latent sampling of a run unchanged, and a resumed run
// repeats them.
torch::Tensor MirrorSomeWindows(const torch::Tensor& windows, double probability, int64_t seed,
                                int64_t step, int rank) {
  if (probability <= 0) return windows;
  auto gen = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(seed) * 1000003ull +
                                                      static_cast<uint64_t>(step) * 7919ull +
                                                      static_cast<uint64_t>(rank) + 17ull);
  const torch::Tensor flip =
      torch::rand({windows.size(0)}, gen, torch::TensorOptions().dtype(torch::kFloat64)) < probability;
  const auto shape = std::vector<int64_t>{windows.size(0), 1, 1};
  return torch::where(flip.reshape(shape), MirrorStates(windows), windows);
}

ValidationResult Validate(MotionDvae& model, const torch::Tensor& windows,
                          const DvaeLossOptions& loss_options, int64_t batch_size) {
  torch::NoGradGuard no_grad;
  const int64_t W = windows.size(0);
  double total = 0, joint_error = 0;
  for (int64_t b = 0; b < W; b += batch_size) {
    const auto batch = windows.slice(0, b, std::min(W, b + batch_size));
    const DvaeOutput out = model->Forward(batch, /*sample=*/false);
    const DvaeLossTerms t = DvaeLoss(out, batch, loss_options);
    const double n = static_cast<double>(batch.size(0));
    total += t.total.item<double>() * n;
    if (out.mu_x.size(-1) != StateLayout::kDim) continue;  // not the motion state: no joints
    // Joint slots [B,T,22,3] in cm; mean per-joint distance per window, in mm.
    const auto d = (StateLayout::kJoints.Of(out.mu_x) - StateLayout::kJoints.Of(batch.slice(1, 1)))
                       .reshape({batch.size(0), -1, StateLayout::kNumJoints, 3})
                       .square()
                       .sum(-1)
                       .sqrt();
    joint_error += d.mean({1, 2}).sum().item<double>() * (1000.0 / kStateUnitsPerMetre);
  }
  const bool has_joints = windows.size(-1) == StateLayout::kDim;
  return {total / W, has_joints ? joint_error / W : NAN};
}

Trainer::Trainer(const DvaeConfig& config, TrainerOptions options, StateToBody body,
                 DistributedContext* dist)
    : config_(config), options_(std::move(options)), body_(std::move(body)), dist_(dist),
      rng_(at::make_generator<at::CPUGeneratorImpl>(0)) {
  // The run's settings are resolved once, here; from now on only options_ is read for them.
  // config_ carries the same values into the config.json and checkpoints the run writes.
  options_ = ResolveTrainerOptions(std::move(options_), config_);
  config_.epochs = options_.epochs;
  config_.batch_size = options_.batch_size;
  config_.learning_rate = options_.learning_rate;
  config_.Validate("config '" + config_.name + "'");
  if (options_.batch_size < world()) {
    throw MakeError("--batch_size", options_.batch_size, " is smaller than WORLD_SIZE ", world());
  }
  // The recipe knobs are checked before any model is built.
  if (!(options_.adamax_beta2 > 0 && options_.adamax_beta2 < 1)) {
    throw MakeError("--train_beta2", "must be in (0, 1), got ", options_.adamax_beta2);
  }
  if (options_.grad_clip_norm < 0) throw MakeError("--train_grad_clip", "must be >= 0, got ", options_.grad_clip_norm);
  if (!(options_.kl_max > 0)) throw MakeError("--train_kl_max", "must be positive, got ", options_.kl_max);
  if (!(options_.mirror_probability >= 0 && options_.mirror_probability <= 1)) {
    throw MakeError("--train_mirror", "must be a probability in [0, 1], got ", options_.mirror_probability);
  }
  if (options_.mirror_probability > 0 && config_.state_dim != StateLayout::kDim) {
    throw MakeError("--train_mirror", "mirrors states of ", StateLayout::kDim, " numbers; config '",
                    config_.name, "' has state_dim ", config_.state_dim);
  }
  if (options_.kl_anneal_epochs_of_200 < 0) {
    throw MakeError("--train_kl_anneal", "must be >= 0, got ", options_.kl_anneal_epochs_of_200);
  }
  torch::manual_seed(static_cast<uint64_t>(options_.seed));
  model_ = MotionDvae(config_);
  SetMlpDropout(*model_, options_.dropout);  // checks the probability too
  if (dist_) dist_->Broadcast(model_->parameters());
  optimizer_ = std::make_unique<Adamax>(
      model_->parameters(),
      AdamaxOptions(options_.learning_rate).betas(std::make_tuple(0.9, options_.adamax_beta2)));
  // Each rank draws its own noise (its shard differs anyway).
  rng_ = at::make_generator<at::CPUGeneratorImpl>(
      static_cast<uint64_t>(options_.seed) * 1000003ull + 17ull * static_cast<uint64_t>(rank()) + 1);
}

void Trainer::SaveLatest(const TrainingProgress& p) {
  if (!is_main()) return;
  SaveCheckpoint((std::filesystem::path(options_.run_dir) / "checkpoint.npz").string(), model_,
                 optimizer_.get(), &rng_, p);
}

void Trainer::AppendMetrics(const EpochMetrics& m) {
  if (!is_main()) return;
  const std::string path = (std::filesystem::path(options_.run_dir) / "metrics.csv").string();
  // Rows of earlier epochs survive (a resumed run), later ones are replaced.
  std::string text = MetricsCsvHeader() + "\n";
  if (std::filesystem::exists(path)) {
    std::istringstream in(ReadFileToString(path));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      try {
        if (std::stoll(line.substr(0, line.find(','))) < m.epoch) text += line + "\n";
      } catch (const std::exception&) {
      }
    }
  }
  text += MetricsCsvRow(m) + "\n";
  WriteFileAtomically(path, text);
}

// The default progress: one ProgressBar per epoch.
class ProgressBarReporter : public TrainingProgressReporter {
 public:
  explicit ProgressBarReporter(bool enabled) : enabled_(enabled) {}
  void StartEpoch(int64_t epoch, int64_t epochs, int64_t num_batches) override {
    bar_ = std::make_unique<ProgressBar>("epoch " + std::to_string(epoch + 1) + "/" + std::to_string(epochs),
                                         num_batches, enabled_);
  }
  void Step(int64_t batches_done, int64_t windows, const std::string& fields) override {
    bar_->Update(batches_done, windows, fields);
  }
  void FinishEpoch(const std::string& fields) override { bar_->Finish(fields); }

 private:
  bool enabled_;
  std::unique_ptr<ProgressBar> bar_;
};

// The settings every step of one Train call reads.
struct Trainer::RunState {
  TrainingProgressReporter* progress = nullptr;
  TrainingStopCheck stop;
  MultiStepSchedule schedule;
  DvaeLossOptions loss_options, val_options;
  int64_t num_windows = 0, num_batches = 0;
  std::vector<torch::Tensor> params;
  std::chrono::steady_clock::time_point start;
  int64_t steps_here = 0;  // steps taken in this Train call
  bool has_val = false;
};

void Trainer::CheckData(const torch::Tensor& train, const torch::Tensor& val) const {
  const std::string where = options_.run_dir.empty() ? "--out" : options_.run_dir;
  if (options_.run_dir.empty()) throw Error("--out", "a run folder is required");
  if (!train.defined() || train.dim() != 3 || train.size(0) == 0 || train.size(1) < 2 ||
      train.size(2) != config_.state_dim) {
    throw MakeError(where, "training windows must be [W>0, T+1>=2, ", config_.state_dim, "], got ",
                    train.defined() ? train.sizes() : c10::IntArrayRef{});
  }
  const bool has_val = val.defined() && val.numel() > 0;
  if (has_val && (val.dim() != 3 || val.size(2) != config_.state_dim)) {
    throw MakeError(where, "validation windows must be [V, T+1, ", config_.state_dim, "], got ",
                    val.sizes());
  }
}

TrainingProgress Trainer::ResumeOrStart(const torch::Tensor& train) {
  const auto latest = std::filesystem::path(options_.run_dir) / "checkpoint.npz";
  const int64_t W = train.size(0);
  TrainingProgress p;
  p.seed = options_.seed;
  p.num_windows = W;
  if (is_main()) {
    if (const int stale = RemoveStaleTemporaries(options_.run_dir)) {
      LOG(WARNING) << options_.run_dir << ": removed " << stale << " temporary file(s) of a killed run";
    }
  }
  if (std::filesystem::exists(latest)) {
    if (!options_.resume) {
      throw Error(latest.string(), "exists; pass --resume to continue it or choose another --out");
    }
    LoadCheckpoint(latest.string(), model_, optimizer_.get(), &rng_, &p);
    if (p.num_windows != W && !options_.resume_on_new_data) {
      throw MakeError(latest.string(), "was trained on ", p.num_windows,
                      " windows but the data gives ", W, " (exact resume needs the same data)");
    }
    if (p.num_windows != W) {
      if (is_main()) {
        LOG(INFO) << "continuing on new data: " << p.num_windows << " -> " << W << " windows; epoch "
                  << p.epoch << " starts again from its first batch";
      }
      p.num_windows = W;
      p.batch = 0;
      p.epoch_sums.assign(kNumSums, 0.0);
      p.epoch_seconds = 0.0;
    }
    if (rank() != 0) {  // only rank 0's generator is saved; others restart theirs
      rng_ = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(p.seed) * 7919ull +
                                                      static_cast<uint64_t>(p.step) * 31ull + rank());
    }
    if (is_main()) LOG(INFO) << "resuming " << latest.string() << " at epoch " << p.epoch << " batch " << p.batch;
    if (p.best_val_kl_weight != options_.kl_max) {
      // Another objective: its losses would never beat (or always beat) the old best.
      if (is_main()) {
        LOG(INFO) << "the validation objective changed (KL weight " << p.best_val_kl_weight << " -> "
                  << options_.kl_max << "): best.npz is chosen anew from here";
      }
      p.best_val_loss = std::numeric_limits<double>::infinity();
    }
  } else {
    if (options_.resume && is_main()) LOG(INFO) << latest.string() << " not found; starting a new run";
    // Every rank derives the same statistics from rank 0's copy (broadcast below).
    model_->SetStateStatistics(ComputeStateStatistics(train));
    if (dist_) dist_->Broadcast(model_->buffers());
  }
  p.best_val_kl_weight = options_.kl_max;
  if (p.epoch_sums.size() != kNumSums) p.epoch_sums.assign(kNumSums, 0.0);
  if (is_main()) {
    std::filesystem::create_directories(options_.run_dir);
    SaveDvaeConfig((std::filesystem::path(options_.run_dir) / "config.json").string(), config_);
  }
  return p;
}

TrainResult Trainer::Train(const torch::Tensor& train, const torch::Tensor& val) {
  return Train(train, val, TrainingHooks{});
}

TrainResult Trainer::Train(const torch::Tensor& train, const torch::Tensor& val, const TrainingHooks& hooks) {
  CheckData(train, val);
  TrainingProgress p = ResumeOrStart(train);

  RunState run;
  ProgressBarReporter default_progress(options_.progress && is_main());
  run.progress = hooks.progress ? hooks.progress : &default_progress;
  run.stop = hooks.stop ? hooks.stop : [this](int64_t steps, double minutes) -> std::string {
    if (g_stop_signals.load() > 0) return "signal";
    if (options_.time_budget_minutes > 0 && minutes >= options_.time_budget_minutes) return "time budget";
    if (options_.max_steps > 0 && steps >= options_.max_steps) return "max_steps";
    return "";
  };
  run.schedule.base_lr = options_.learning_rate;
  run.schedule.total_epochs = options_.schedule_epochs;
  run.loss_options.reg_weight = options_.reg_weight;
  run.loss_options.body = body_;
  run.val_options = run.loss_options;
  run.val_options.kl_weight = options_.kl_max;  // the run's own objective, annealing done
  run.num_windows = train.size(0);
  run.num_batches = (run.num_windows + options_.batch_size - 1) / options_.batch_size;
  run.params = model_->parameters();
  run.has_val = val.defined() && val.numel() > 0;
  run.start = std::chrono::steady_clock::now();

  TrainResult result;
  while (p.epoch < options_.epochs) {
    const EpochRun epoch = RunEpoch(train, run, &p);
    if (!epoch.stop_reason.empty()) result.stop_reason = epoch.stop_reason;
    if (epoch.why == EpochStop::kStopped) {  // mid-epoch: RunEpoch saved the position
      result.progress = p;
      return result;
    }
    result.epochs.push_back(FinishEpoch(val, run, epoch, &p));
    if (!result.stop_reason.empty() && p.epoch < options_.epochs) {
      result.progress = p;
      return result;
    }
  }
  result.finished = true;
  result.stop_reason = "finished";
  result.progress = p;
  return result;
}

Trainer::EpochRun Trainer::RunEpoch(const torch::Tensor& train, RunState& run, TrainingProgress* pp) {
  TrainingProgress& p = *pp;
  const int e = static_cast<int>(p.epoch);
  const int64_t W = run.num_windows, B = options_.batch_size, num_batches = run.num_batches;
  EpochRun epoch;
  epoch.lr = run.schedule.LearningRate(e);
  SetLearningRate(*optimizer_, epoch.lr);
  const auto order = EpochWindowOrder(W, options_.window_weights, p.seed, e);
  run.progress->StartEpoch(e, options_.epochs, num_batches);
  epoch.start = std::chrono::steady_clock::now();
  epoch.seconds_before = p.epoch_seconds;
  DvaeLossOptions& loss_options = run.loss_options;
  model_->train();
  while (p.batch < num_batches) {
    const int64_t b0 = p.batch * B, n = std::min(W, b0 + B) - b0;
    const auto [s0, s1] = ShardOfBatch(n, rank(), world());
    epoch.kl_weight = options_.kl_max * KlAnnealingWeight(e + static_cast<double>(p.batch) / num_batches,
                                                          options_.schedule_epochs, options_.kl_anneal_epochs_of_200);
    loss_options.kl_weight = epoch.kl_weight;
    optimizer_->zero_grad();
    if (s1 > s0) {
      const auto window = MirrorSomeWindows(train.index_select(0, order.slice(0, b0 + s0, b0 + s1)),
                                            options_.mirror_probability, p.seed, p.step, rank());
      // Dropout masks come from torch's global generator: seeded per step, a resumed run redraws them.
      if (options_.dropout > 0) {
        torch::manual_seed(static_cast<uint64_t>(p.seed) * 7919ull + 104729ull * static_cast<uint64_t>(p.step) +
                           static_cast<uint64_t>(rank()));
      }
      const DvaeOutput out = model_->Forward(window, options_.sample_latents, rng_);
      const DvaeLossTerms t = DvaeLoss(out, window, loss_options);
      // Each rank's loss is a mean over its shard; weigh it so that the averaged
      // gradient is the mean over the whole batch, whatever the shard sizes.
      (t.total * (static_cast<double>((s1 - s0) * world()) / n)).backward();
      const double m = static_cast<double>(s1 - s0);
      p.epoch_sums[kRec] += t.reconstruction.item<double>() * m;
      p.epoch_sums[kKl] += t.kl.item<double>() * m;
      p.epoch_sums[kReg] += t.regulariser.item<double>() * m;
      p.epoch_sums[kTotal] += t.total.item<double>() * m;
      p.epoch_sums[kWindows] += m;
    }
    if (dist_) dist_->AverageGradients(run.params);
    if (options_.grad_clip_norm > 0) torch::nn::utils::clip_grad_norm_(run.params, options_.grad_clip_norm);
    optimizer_->step();
    ++p.batch;
    ++p.step;
    ++run.steps_here;
    run.progress->Step(p.batch, p.batch * B, Fields(p.epoch_sums));

    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - run.start).count() / 60.0;
    const std::string reason = run.stop(run.steps_here, minutes);
    const bool stop = dist_ ? dist_->AnyRank(!reason.empty()) : !reason.empty();
    if (!stop) continue;
    // Another rank's reason is not known here; a signal is the usual one.
    epoch.stop_reason = reason.empty() ? "signal" : reason;
    if (p.batch < num_batches) {
      p.epoch_seconds = epoch.Seconds();
      SaveLatest(p);
      run.progress->FinishEpoch(Fields(p.epoch_sums));
      epoch.why = EpochStop::kStopped;
      return epoch;
    }
  }
  run.progress->FinishEpoch(Fields(p.epoch_sums));
  return epoch;
}

EpochMetrics Trainer::FinishEpoch(const torch::Tensor& val, const RunState& run, const EpochRun& epoch,
                                  TrainingProgress* pp) {
  TrainingProgress& p = *pp;
  // Reduce the sums, validate, write metrics and checkpoints.
  const std::vector<double> sums = dist_ ? dist_->SumOverRanks(p.epoch_sums) : p.epoch_sums;
  EpochMetrics m;
  m.epoch = p.epoch;
  m.lr = epoch.lr;
  m.kl_weight = epoch.kl_weight;
  const double nw = std::max(1.0, sums[kWindows]);
  m.train_rec = sums[kRec] / nw;
  m.train_kl = sums[kKl] / nw;
  m.train_reg = sums[kReg] / nw;
  m.train_total = sums[kTotal] / nw;
  bool improved = false;
  if (run.has_val && is_main()) {
    model_->eval();
    const ValidationResult v = Validate(model_, val, run.val_options, options_.eval_batch_size);
    m.val_total = v.total;
    m.val_joint_error_mm = v.joint_error_mm;
    improved = v.total < p.best_val_loss;
    if (improved) p.best_val_loss = v.total;
  }
  m.seconds = epoch.Seconds();  // validation included
  ++p.epoch;
  p.batch = 0;
  p.epoch_sums.assign(kNumSums, 0.0);
  p.epoch_seconds = 0;
  AppendMetrics(m);
  SaveLatest(p);
  if (improved) {
    SaveCheckpoint((std::filesystem::path(options_.run_dir) / "best.npz").string(), model_,
                   optimizer_.get(), &rng_, p);
  }
  if (is_main()) {
    LOG(INFO) << "epoch " << m.epoch + 1 << "/" << options_.epochs << ": train " << m.train_total
              << ", val " << m.val_total << ", val joints " << m.val_joint_error_mm << " mm, "
              << m.seconds << " s";
  }
  return m;
}

}  // namespace mdvae
