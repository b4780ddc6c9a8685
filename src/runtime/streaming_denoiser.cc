#include "runtime/streaming_denoiser.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/error.h"
#include "kernels/resample_grid.h"
#include "kernels/shape_from_joints.h"
#include "nn/half_gemv.h"
#include "runtime/observation_arrays.h"
#include "runtime/runtime_denoise.h"

namespace mdvae {
namespace {

constexpr int64_t kJoints = 22;
constexpr double kModelFps = 30.0;

// Frames at 30 Hz that n input frames at fps resample to (MakeResampleGrid's count).
int64_t FramesAt30Hz(int64_t n, double fps) {
  return n < 1 ? 0 : MakeResampleGrid(n, fps, kModelFps).size();
}

}  // namespace

void StreamingDenoiserOptions::Validate(const std::string& where) const {
  if (lookahead < 0) throw MakeError(where, "look-ahead must be >= 0 frames, got ", lookahead);
  if (hop < 1) throw MakeError(where, "hop must be >= 1 frame, got ", hop);
  if (context != 0 && context < 2) throw MakeError(where, "context must be >= 2 frames (or 0: the model's window), got ", context);
  if (!std::isfinite(fps) || fps <= 0) throw MakeError(where, "frame rate must be > 0, got ", fps);
  if (shape_frames < 2) throw MakeError(where, "shape frames must be >= 2, got ", shape_frames);
  if (network_threads < 1) throw MakeError(where, "network threads must be >= 1, got ", network_threads);
  if (inference) inference->Validate(where);
}

StreamingDenoiser::StreamingDenoiser(const RuntimeModel& model, const BodyArrays& body,
                                     const StreamingDenoiserOptions& options)
    : model_(model), body_(body), options_(options) {
  options_.Validate("stream");
  CheckRuntimeModelMatchesBody(model_, body_, "stream");
  basis_ = body_.Basis(kJoints);
  const int64_t context = options_.context > 0 ? options_.context : model_.prior.window + 1;
  // The input frames that span `context` frames at 30 Hz.
  segment_frames_ = static_cast<int64_t>(std::floor((context - 1) * options_.fps / kModelFps + 1e-9)) + 1;
  if (options_.lookahead + options_.hop > segment_frames_) {
    throw MakeError("stream", "look-ahead ", options_.lookahead, " + hop ", options_.hop, " frames must fit the segment of ",
                    segment_frames_, " input frames (context ", context, " at 30 Hz); raise the context");
  }
  if (!options_.betas.empty()) {
    if (static_cast<int64_t>(options_.betas.size()) > body_.num_betas) {
      throw MakeError("stream", options_.betas.size(), " betas given, the body has ", body_.num_betas);
    }
    betas_ = options_.betas;
    shape_frozen_ = true;
  }
  if (options_.half_precision_weights && HalfGemvIsVectorised()) {
    half_model_ = model_;
    auto network = std::make_shared<RegressionNetwork>(*model_.network);
    network->UseHalfPrecisionForOneRow();
    half_model_.network = std::move(network);
  }
}

std::vector<StreamedFrame> StreamingDenoiser::Push(const double* joints, const char* mask) {
  std::vector<double> frame(joints, joints + kJoints * 3);
  std::vector<char> observed(kJoints);
  for (int64_t j = 0; j < kJoints; ++j) {
    const double* p = joints + 3 * j;
    observed[j] = (mask == nullptr || mask[j]) && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    if (!observed[j]) std::fill_n(frame.begin() + 3 * j, 3, NAN);
  }
  if (!shape_frozen_) {
    shape_joints_.insert(shape_joints_.end(), frame.begin(), frame.end());
    shape_mask_.insert(shape_mask_.end(), observed.begin(), observed.end());
  }
  joints_.push_back(std::move(frame));
  masks_.push_back(std::move(observed));
  if (static_cast<int64_t>(joints_.size()) > segment_frames_) {
    joints_.pop_front();
    masks_.pop_front();
  }
  ++pushed_;
  UpdateShape();
  const int64_t last_due = pushed_ - 1 - options_.lookahead;
  if (last_due - next_ + 1 < options_.hop) return {};
  return Emit(last_due);
}

std::vector<StreamedFrame> StreamingDenoiser::PushDropped() {
  const std::vector<double> missing(kJoints * 3, NAN);
  return Push(missing.data(), nullptr);
}

std::vector<StreamedFrame> StreamingDenoiser::Finish() {
  std::vector<StreamedFrame> out;
  if (pushed_ > next_) out = Emit(pushed_ - 1);
  pushed_ = next_ = 0;
  joints_.clear();
  masks_.clear();
  if (options_.betas.empty()) {
    betas_.clear();
    shape_frozen_ = false;
    shape_joints_.clear();
    shape_mask_.clear();
  }
  return out;
}

// The shape of the frames seen so far, refitted with each frame until shape_frames frames
// have been seen (the fit is a few Gauss-Newton steps on 21 bone lengths, cheap beside a
// forward pass); a segment with no fitted shape yet fits its own (RuntimeDenoise).
void StreamingDenoiser::UpdateShape() {
  if (shape_frozen_) return;
  const int64_t n = static_cast<int64_t>(shape_mask_.size()) / kJoints;
  ObservationArrays seen;
  seen.frames = n;
  seen.joints = shape_joints_;
  seen.mask = shape_mask_;
  seen.fps = options_.fps;
  if (std::find(seen.mask.begin(), seen.mask.end(), 1) != seen.mask.end()) {
    const ObservationArrays filled = PrepareObservationArrays(seen, "stream");
    std::vector<char> m(filled.mask);
    betas_ = FitBetasToBoneLengthsFrames(basis_, filled.joints.data(),
                                         reinterpret_cast<const bool*>(m.data()), n);
  }
  if (n >= options_.shape_frames) {
    shape_frozen_ = true;
    shape_joints_.clear();
    shape_mask_.clear();
  }
}

std::vector<StreamedFrame> StreamingDenoiser::Emit(int64_t last) {
  const int64_t held = static_cast<int64_t>(joints_.size());
  const int64_t first_held = pushed_ - held;  // the input index of joints_[0]
  ObservationArrays segment;
  segment.frames = held;
  segment.fps = options_.fps;
  segment.betas = betas_;
  for (int64_t i = 0; i < held; ++i) {
    segment.joints.insert(segment.joints.end(), joints_[i].begin(), joints_[i].end());
    segment.mask.insert(segment.mask.end(), masks_[i].begin(), masks_[i].end());
  }
  std::vector<double> joints, decoded, variance;
  const bool any_observed = std::find(segment.mask.begin(), segment.mask.end(), 1) != segment.mask.end();
  if (!any_observed) {
    // Nothing observed in the whole segment: nothing to estimate from.
    joints.assign(static_cast<size_t>(held * kJoints * 3), NAN);
    decoded = joints;
    variance.assign(static_cast<size_t>(held * kJoints), NAN);
  } else if (FramesAt30Hz(held, options_.fps) < 2) {
    // The first frames of a stream, shorter than two model frames: the gap-filled observation.
    joints = PrepareObservationArrays(segment, "stream").joints;
    decoded = joints;
    variance.assign(static_cast<size_t>(held * kJoints), NAN);
  } else {
    RuntimeDenoiseOptions run;
    run.stride = model_.prior.window;
    InferenceOptions inference = options_.inference.value_or(InferenceOptionsOf(model_.config));
    inference.fusion_local_linear = options_.local_linear_fusion;
    run.inference = inference;
    run.network_threads = options_.network_threads;
    run.export_fit.enabled = false;
    ResultArrays r = RuntimeDenoise(Model(), body_, segment, "stream", run);
    joints = std::move(r.joints);
    decoded = std::move(r.decoded_joints);
    variance = std::move(r.noise_variance);
  }
  std::vector<StreamedFrame> out;
  for (int64_t t = next_; t <= last; ++t) {
    const int64_t row = t - first_held;
    StreamedFrame f;
    f.index = t;
    f.joints.assign(joints.begin() + row * kJoints * 3, joints.begin() + (row + 1) * kJoints * 3);
    f.decoded_joints.assign(decoded.begin() + row * kJoints * 3, decoded.begin() + (row + 1) * kJoints * 3);
    f.noise_variance.assign(variance.begin() + row * kJoints, variance.begin() + (row + 1) * kJoints);
    out.push_back(std::move(f));
  }
  next_ = last + 1;
  return out;
}

}  // namespace mdvae
