#include "motion/windows.h"

#include <algorithm>

#include "common/error.h"
#include "kernels/cross_fade.h"
#include "motion/motion_state.h"

namespace mdvae {

std::vector<int64_t> WindowStarts(int64_t num_frames, const WindowOptions& options) {
  if (options.frames < 1) throw MakeError("windows", "window length T must be >= 1, got ", options.frames);
  if (options.stride < 1) throw MakeError("windows", "stride must be >= 1, got ", options.stride);
  const int64_t length = options.frames + 1;
  std::vector<int64_t> starts;
  for (int64_t s = 0; s + length <= num_frames; s += options.stride) starts.push_back(s);
  if (options.cover_end && !starts.empty() && starts.back() + length < num_frames) {
    starts.push_back(num_frames - length);
  }
  return starts;
}

StateWindows MakeStateWindows(const torch::Tensor& x, const WindowOptions& options,
                              const std::vector<CanonicalTransform>& frame_transforms) {
  if (!x.defined() || x.dim() != 2 || x.size(1) != StateLayout::kDim) {
    throw MakeError("windows", "states must be [N,", StateLayout::kDim, "]");
  }
  if (!frame_transforms.empty() && static_cast<int64_t>(frame_transforms.size()) != x.size(0)) {
    throw MakeError("windows", frame_transforms.size(), " frame transforms for ", x.size(0), " states");
  }
  StateWindows w;
  w.starts = WindowStarts(x.size(0), options);
  const int64_t length = options.frames + 1;
  if (w.starts.empty()) {
    w.x = torch::zeros({0, length, StateLayout::kDim}, x.options());
    return w;
  }
  // All windows at once: frame indices [W, L], the first frames' transforms, one batched transform.
  const auto starts = torch::tensor(w.starts, torch::kInt64);
  const auto index = (starts.unsqueeze(1) + torch::arange(length, torch::kInt64)).reshape({-1});
  if (frame_transforms.empty()) {
    w.transforms = CanonicalTransformsOfStates(x.index_select(0, starts));
  } else {
    for (int64_t s : w.starts) w.transforms.push_back(frame_transforms[s]);
  }
  w.x = TransformStates(w.transforms, x.index_select(0, index).view({-1, length, StateLayout::kDim}));
  return w;
}

std::vector<SequenceWindow> MakeSequenceWindows(const MotionSequence& seq,
                                                const torch::Tensor& rest_pelvis,
                                                const WindowOptions& options) {
  ValidateSequence(seq, "sequence");
  std::vector<SequenceWindow> out;
  for (int64_t s : WindowStarts(seq.num_frames(), options)) {
    CanonicalSequence c =
        CanonicalizeSequence(SliceSequence(seq, s, s + options.frames + 1), rest_pelvis);
    out.push_back({s, std::move(c.seq), c.transform});
  }
  return out;
}

torch::Tensor CrossFadeWeights(const std::vector<int64_t>& starts, int64_t window_length) {
  const int64_t w = static_cast<int64_t>(starts.size());
  const std::vector<double> rows = CrossFadeWeightRows(starts, window_length);
  torch::Tensor weights = torch::empty({w, window_length}, torch::kFloat64);
  std::copy(rows.begin(), rows.end(), weights.data_ptr<double>());
  return weights;
}

torch::Tensor StitchWindows(const torch::Tensor& values, const std::vector<int64_t>& starts,
                            int64_t num_frames) {
  if (!values.defined() || values.dim() < 2 ||
      values.size(0) != static_cast<int64_t>(starts.size())) {
    throw MakeError("stitch", "values must be [W, L, ...] with W = ", starts.size(), " windows");
  }
  if (!std::is_sorted(starts.begin(), starts.end())) throw MakeError("stitch", "window starts must be sorted");
  const int64_t length = values.size(1);
  const auto dtype = values.scalar_type();
  std::vector<int64_t> out_shape = values.sizes().slice(1).vec();
  out_shape[0] = num_frames;
  torch::Tensor sum = torch::zeros(out_shape, values.options());
  torch::Tensor total = torch::zeros({num_frames}, torch::kFloat64);
  const torch::Tensor weights = CrossFadeWeights(starts, length);
  std::vector<int64_t> wshape(values.dim() - 1, 1);
  wshape[0] = length;
  for (size_t k = 0; k < starts.size(); ++k) {
    const int64_t s = starts[k];
    if (s < 0 || s + length > num_frames) {
      throw MakeError("stitch", "window ", k, " (frames ", s, "..", s + length - 1,
                      ") runs past the ", num_frames, " frames");
    }
    sum.narrow(0, s, length).add_(values[k] * weights[k].to(dtype).reshape(wshape));
    total.narrow(0, s, length).add_(weights[k]);
  }
  if ((total == 0).any().item<bool>()) {
    const int64_t f = (total == 0).nonzero()[0][0].item<int64_t>();
    throw MakeError("stitch", "frame ", f, " is covered by no window");
  }
  std::vector<int64_t> tshape(values.dim() - 1, 1);
  tshape[0] = num_frames;
  return sum / total.to(dtype).reshape(tshape);
}

torch::Tensor StitchStateWindows(const torch::Tensor& x, const std::vector<int64_t>& starts,
                                 const std::vector<CanonicalTransform>& transforms,
                                 int64_t num_frames) {
  if (!x.defined() || x.dim() != 3 || x.size(2) != StateLayout::kDim ||
      x.size(0) != static_cast<int64_t>(transforms.size())) {
    throw MakeError("stitch", "states must be [W, L, ", StateLayout::kDim, "] with one transform per window");
  }
  return StitchWindows(TransformStates(InverseTransforms(transforms), x), starts, num_frames);
}

}  // namespace mdvae
