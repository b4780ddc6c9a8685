#include "denoise/internal/regression_denoise.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.h"
#include "common/worker_threads.h"
#include "denoise/denoise_result_assembly.h"
#include "denoise/state_joints.h"
#include "denoise/variance_fusion.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

WindowEstimates RunWindows(const MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                           const InferenceOptions& inference, int64_t batch_size, int network_threads) {
  const int64_t count = batch.states.size(0), length = batch.states.size(1);
  std::vector<torch::Tensor> states, decoded, fused, variance;
  // The temporal fusion replaces the windows' own Eq. 11 estimate: only computed when used.
  const bool per_frame = FusionOptionsOf(inference).PerFrame();
  // Passes of equal size (80 windows: 2 x 40, not 64 + 16): a small last pass runs its
  // GEMMs at a fraction of the rate.
  const int64_t passes = (count + batch_size - 1) / batch_size;
  const int64_t per_pass = (count + passes - 1) / passes;
  for (int64_t s = 0; s < count; s += per_pass) {
    const int64_t len = std::min<int64_t>(per_pass, count - s);
    const DenoiserBatch b = len == count ? batch
                                         : DenoiserBatch{batch.states.narrow(0, s, len), batch.y.narrow(0, s, len),
                                                         batch.mask.narrow(0, s, len), batch.betas.narrow(0, s, len)};
    const DenoiserOutput out = model->ForwardRegression(b, network_threads);
    const auto x = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);  // [B,L,D] frames 0..T
    const auto m = StateJointsCm(body, x, b.betas);                    // [B,L,66]
    const auto v = InverseGammaMean(out.noise.alpha, out.noise.beta);  // cm^2
    states.push_back(x);
    decoded.push_back(m);
    if (per_frame) fused.push_back(FuseEstimate(m, b.y, b.mask, v, inference.decoder_variance_cm2));
    variance.push_back(v.reshape({len, length, 22, 3}).mean(-1));
  }
  const auto cat = [](std::vector<torch::Tensor>& v) {
    return v.empty() ? torch::Tensor() : v.size() == 1 ? v[0] : torch::cat(v);
  };
  return {cat(states), cat(decoded), cat(fused), cat(variance)};
}

// RegressionDenoiseObservations over options.workers contiguous groups of the clips, balanced by frames.
std::vector<DenoiseResult> DenoiseOnWorkers(const MotionDenoiser& model, const BodyModel& body,
                                            const std::vector<Observation>& observations,
                                            const std::vector<std::string>& where, const DenoiseOptions& options,
                                            const InferenceOptions& inference) {
  const int64_t count = static_cast<int64_t>(observations.size());
  const int64_t parts = std::min<int64_t>(options.workers, count);
  // prefix[k]: frames of clips 0..k-1. Group p starts at the first clip whose prefix reaches p
  // shares of the total (every group keeps at least one clip).
  std::vector<double> prefix{0};
  for (const auto& o : observations) prefix.push_back(prefix.back() + static_cast<double>(o.num_frames()));
  std::vector<int64_t> bounds{0};
  for (int64_t p = 1; p < parts; ++p) {
    const double share = prefix.back() * static_cast<double>(p) / static_cast<double>(parts);
    const auto k = static_cast<int64_t>(std::lower_bound(prefix.begin(), prefix.end(), share) - prefix.begin());
    bounds.push_back(std::clamp<int64_t>(k, bounds.back() + 1, count - (parts - p)));
  }
  bounds.push_back(count);
  DenoiseOptions one = options;
  one.workers = 1;
  one.network_threads = 1;  // the pipelines themselves fill the cores
  std::vector<std::vector<DenoiseResult>> results(bounds.size() - 1);
  RunWorkers(static_cast<int64_t>(results.size()), [&](int64_t p) {
    torch::NoGradGuard no_grad;  // thread-local
    const auto begin = bounds[p], end = bounds[p + 1];
    const std::vector<Observation> obs(observations.begin() + begin, observations.begin() + end);
    const std::vector<std::string> names(where.begin() + begin, where.begin() + end);
    results[p] = RegressionDenoiseObservations(model, body, obs, names, one, inference);
  });
  std::vector<DenoiseResult> all;
  for (auto& r : results) {
    for (auto& x : r) all.push_back(std::move(x));
  }
  return all;
}

}  // namespace

std::vector<DenoiseResult> RegressionDenoiseClips(const MotionDenoiser& model, const BodyModel& body,
                                                  const std::vector<ObservationClip>& clips,
                                                  const DenoiseOptions& options, const InferenceOptions& inference) {
  // NoGradGuard rather than InferenceMode: results may feed autograd later (latent_fit's
  // warm start), and inference tensors cannot be saved for backward.
  torch::NoGradGuard no_grad;
  // The per-clip work around the forward passes (windows, stitching) is many small ops:
  // clips run on the intra-op threads side by side (their torch ops then run inline).
  const int64_t count = static_cast<int64_t>(clips.size());
  std::vector<ClipWindows> windows(clips.size());
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    torch::NoGradGuard worker_no_grad;  // thread-local
    for (int64_t c = begin; c < end; ++c) {
      windows[c] = MakeClipWindows(clips[c], model->config().window, options.stride, true);
    }
  });
  // Clips of one window length share forward passes (a clip shorter than a window has a
  // window of its own length).
  std::map<int64_t, std::vector<size_t>> by_length;
  for (size_t c = 0; c < clips.size(); ++c) by_length[windows[c].length].push_back(c);
  std::vector<DenoiseResult> results(clips.size());
  const TemporalFusionOptions fusion = FusionOptionsOf(inference);
  for (const auto& [length, members] : by_length) {
    std::vector<DenoiserBatch> batches;
    for (size_t c : members) batches.push_back(windows[c].batch);
    const DenoiserBatch batch = batches.size() == 1 ? batches[0] : ConcatBatches(batches);
    const WindowEstimates out = RunWindows(model, body, batch, inference, std::max<int64_t>(1, options.batch_size),
                                           std::max(1, options.network_threads));
    std::vector<int64_t> first(members.size() + 1, 0);
    for (size_t m = 0; m < members.size(); ++m) {
      first[m + 1] = first[m] + static_cast<int64_t>(windows[members[m]].starts.size());
    }
    at::parallel_for(0, static_cast<int64_t>(members.size()), 1, [&](int64_t begin, int64_t end) {
      torch::NoGradGuard worker_no_grad;
      for (int64_t m = begin; m < end; ++m) {
        results[members[m]] = AssembleDenoiseResult(clips[members[m]], windows[members[m]], out, fusion, first[m]);
      }
    });
  }
  return results;
}

std::vector<DenoiseResult> RegressionDenoiseObservations(const MotionDenoiser& model, const BodyModel& body,
                                                         const std::vector<Observation>& observations,
                                                         const std::vector<std::string>& where,
                                                         const DenoiseOptions& options,
                                                         const InferenceOptions& inference) {
  if (options.workers > 1 && observations.size() > 1) {
    return DenoiseOnWorkers(model, body, observations, where, options, inference);
  }
  // Clips are independent: the IK and packing of each run on the intra-op threads side by
  // side (an error in any clip is rethrown here).
  const int64_t count = static_cast<int64_t>(observations.size());
  std::vector<ObservationClip> clips(observations.size());
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) {
      clips[k] = ClipFromObservation(observations[k], body, where[k], options.ik, inference.canonical_sigma_frames);
    }
  });
  std::vector<DenoiseResult> results = RegressionDenoiseClips(model, body, clips, options, inference);
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    torch::NoGradGuard worker_no_grad;
    for (int64_t k = begin; k < end; ++k) {
      const Observation& obs = observations[k];
      results[k] = ToInputRate(results[k], obs.fps, obs.num_frames());
      // At 30 Hz the clip's mask is the prepared observation's (resampling is the identity).
      results[k].mask = std::abs(obs.fps - kDefaultTargetFps) < 1e-9 && obs.num_frames() == clips[k].num_frames()
                            ? clips[k].mask
                            : PrepareObservation(obs, where[k]).mask;
    }
  });
  return results;
}

}  // namespace mdvae
