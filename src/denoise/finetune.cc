#include "denoise/finetune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <glog/logging.h>

#include "common/atomic_file.h"
#include "common/error.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/finetune_checkpoint.h"
#include "denoise/internal/elbo_terms.h"
#include "prior/adamax.h"
#include "common/progress_bar.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

// Motion-KL weight after `epochs` (fractional) of training: linear annealing to max_kl_weight.
double AnnealedKlWeight(const FinetuneOptions& options, double epochs) {
  const double ramp = options.anneal_epochs > 0 ? std::min(1.0, epochs / options.anneal_epochs) : 1.0;
  return options.max_kl_weight * ramp;
}

int64_t Windows(const DenoiserBatch& b) { return b.states.defined() ? b.states.size(0) : 0; }

void Split(std::vector<ClipWindows>& windows, int val_every, DenoiserBatch* train, DenoiserBatch* val) {
  std::vector<DenoiserBatch> tr, va;
  const size_t n = windows.size();
  for (size_t i = 0; i < n; ++i) {
    const bool is_val = n >= static_cast<size_t>(val_every)
                            ? (static_cast<int>(i % val_every) == val_every - 1)
                            : (n >= 2 && i == n - 1);
    (is_val ? va : tr).push_back(windows[i].batch);
  }
  if (n == 1) {  // one clip: its last 20% of windows validate
    const DenoiserBatch& b = windows[0].batch;
    const int64_t w = Windows(b);
    if (w < 2) throw MakeError("finetune", "one clip with ", w, " window(s): need >= 2 windows");
    const int64_t nv = std::max<int64_t>(1, w / 5);
    *train = SelectBatch(b, torch::arange(w - nv));
    *val = SelectBatch(b, torch::arange(w - nv, w));
    return;
  }
  *train = ConcatBatches(tr);
  *val = ConcatBatches(va);
}

std::string Format(double v) {
  std::ostringstream s;
  s << std::setprecision(8) << v;
  return s.str();
}

}  // namespace

double EvaluateDenoiserLoss(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                            int batch_size, std::vector<double>* terms) {
  torch::NoGradGuard no_grad;
  model->eval();
  const int64_t n = Windows(batch);
  double total = 0, data = 0, mkl = 0, nkl = 0;
  for (int64_t s = 0; s < n; s += batch_size) {
    const int64_t len = std::min<int64_t>(batch_size, n - s);
    const DenoiserBatch b = SelectBatch(batch, torch::arange(s, s + len));
    const auto out = model->Forward(b, false);
    const auto t = DenoiserLoss(out, b, body, model->config(), 1.0);
    total += t.total.item<double>() * len;
    data += (t.data_initial + t.data_motion).item<double>() * len;
    mkl += t.motion_kl.item<double>() * len;
    nkl += t.noise_kl.item<double>() * len;
  }
  if (terms) *terms = {data / n, mkl / n, nkl / n};
  return total / n;
}

FinetuneResult FinetuneDenoiser(MotionDenoiser& model, const BodyModel& body,
                                std::vector<ObservationClip> clips, const FinetuneOptions& options) {
  if (clips.empty()) throw MakeError("finetune", "no noisy clips");
  std::sort(clips.begin(), clips.end(),
            [](const ObservationClip& a, const ObservationClip& b) { return a.name < b.name; });
  const int64_t T = model->config().window;
  std::vector<ClipWindows> windows;
  for (const auto& clip : clips) {
    if (clip.num_frames() < T + 1) {
      throw MakeError(clip.name, "clip has ", clip.num_frames(), " frames at 30 Hz, fine-tuning needs >= ", T + 1);
    }
    windows.push_back(MakeClipWindows(clip, T, options.stride, false));
  }
  DenoiserBatch train, val;
  Split(windows, std::max(1, options.val_every), &train, &val);
  FinetuneResult result;
  result.train_windows = Windows(train);
  result.val_windows = Windows(val);

  Adamax optimizer(model->TrainableParameters(), AdamaxOptions(options.learning_rate));
  auto rng = at::make_generator<at::CPUGeneratorImpl>(options.seed);
  FinetuneProgress p;
  p.train_windows = result.train_windows;
  p.val_windows = result.val_windows;
  p.metrics_csv = "epoch,kl_weight,train_loss,val_loss,val_data,val_motion_kl,val_noise_kl,seconds\n";
  const std::filesystem::path dir(options.out_dir);
  if (options.resume && options.out_dir.empty()) throw MakeError("finetune", "resume needs an output folder");
  if (!options.out_dir.empty()) {
    const std::string latest = (dir / "checkpoint.npz").string();
    if (options.resume) {
      FinetuneProgress stored;
      LoadFinetuneCheckpoint(latest, model, &optimizer, &rng, &stored);
      if (stored.train_windows != p.train_windows || stored.val_windows != p.val_windows) {
        throw MakeError(latest, "was fine-tuned on ", stored.train_windows, " train / ", stored.val_windows,
                        " validation windows, these clips give ", p.train_windows, " / ", p.val_windows,
                        " (exact resume needs the same clips and stride)");
      }
      p = stored;
    } else if (std::filesystem::exists(latest)) {
      throw Error(latest, "exists; pass --resume to continue it or choose another -o");
    }
    // What a killed run's writes left behind (its checkpoint is whole: it is renamed into place).
    if (const int stale = RemoveStaleTemporaries(options.out_dir)) {
      LOG(WARNING) << options.out_dir << ": removed " << stale << " temporary file(s) of a killed run";
    }
    std::filesystem::create_directories(dir);
    // The config first: a folder of a run that is killed is already a loadable model folder.
    WriteFileAtomically((dir / "denoiser.json").string(), DenoiserConfigToJson(model->config()));
  }
  result.first_epoch = p.epochs_done;
  result.stop_reason = "max_epochs";

  const int64_t n = result.train_windows;
  const int64_t batches = (n + options.batch_size - 1) / options.batch_size;
  const auto run_start = std::chrono::steady_clock::now();
  for (int epoch = p.epochs_done; epoch < options.max_epochs; ++epoch) {
    if (p.since_best >= options.patience) {  // a resumed run that had already stopped
      result.stop_reason = "patience";
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    model->train(true);
    const auto perm = torch::randperm(n, rng, torch::kLong);
    ProgressBar bar("finetune " + std::to_string(epoch + 1), batches, options.progress);
    double sum = 0;
    for (int64_t b = 0; b < batches; ++b) {
      const int64_t s = b * options.batch_size, len = std::min<int64_t>(options.batch_size, n - s);
      const DenoiserBatch batch = SelectBatch(train, perm.narrow(0, s, len));
      const double klw = AnnealedKlWeight(options, epoch + static_cast<double>(b) / batches);
      optimizer.zero_grad();
      const auto out = model->Forward(batch, true, rng);
      const auto terms = DenoiserLoss(out, batch, body, model->config(), klw);
      terms.total.backward();
      optimizer.step();
      sum += terms.total.item<double>() * len;
      bar.Update(b + 1, s + len, "loss " + Format(terms.total.item<double>()));
    }
    bar.Finish("loss " + Format(sum / n));
    FinetuneEpoch e;
    e.epoch = epoch;
    e.kl_weight = AnnealedKlWeight(options, epoch + 1.0);
    e.train_loss = sum / n;
    std::vector<double> terms;
    e.val_loss = EvaluateDenoiserLoss(model, body, val, options.batch_size, &terms);
    e.data = terms[0];
    e.motion_kl = terms[1];
    e.noise_kl = terms[2];
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!std::isfinite(e.val_loss)) throw MakeError("finetune", "validation loss is not finite at epoch ", epoch + 1);
    result.epochs.push_back(e);
    std::ostringstream row;
    row << epoch + 1 << ',' << Format(e.kl_weight) << ',' << Format(e.train_loss) << ',' << Format(e.val_loss)
        << ',' << Format(e.data) << ',' << Format(e.motion_kl) << ',' << Format(e.noise_kl) << ','
        << Format(e.seconds) << '\n';
    p.metrics_csv += row.str();
    p.epochs_done = epoch + 1;
    const bool improved = e.val_loss < p.best_val_loss;
    if (improved) {
      p.best_val_loss = e.val_loss;
      p.best_epoch = epoch;
      p.since_best = 0;
    } else {
      ++p.since_best;
    }
    if (!options.out_dir.empty()) {
      // best.npz before checkpoint.npz: a run killed between the two resumes at the epoch before,
      // and that epoch's redo writes the same best.npz again.
      if (improved) SaveDenoiser((dir / "best.npz").string(), model, epoch + 1);
      SaveFinetuneCheckpoint((dir / "checkpoint.npz").string(), model, optimizer, rng, p);
      WriteFileAtomically((dir / "metrics.csv").string(), p.metrics_csv);
    }
    if (p.since_best >= options.patience) {
      result.stop_reason = "patience";
      break;
    }
    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count() / 60;
    if (options.time_budget_minutes > 0 && minutes >= options.time_budget_minutes && epoch + 1 < options.max_epochs) {
      result.stop_reason = "time budget";
      break;
    }
  }
  result.best_epoch = p.best_epoch;
  result.best_val_loss = p.best_val_loss;
  model->eval();
  return result;
}

}  // namespace mdvae
