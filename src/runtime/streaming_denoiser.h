// Live denoising: push one observed frame, get the denoised frame L frames later (L = the
// look-ahead). Each denoised frame comes from regression mode run on the last few frames only
// (a segment of `context` frames at 30 Hz ending at the newest frame, in the model's windows),
// with the offline pipeline's own stages (RuntimeDenoise: preparation and gap filling, IK,
// canonical frame, the networks, Eq. 11 and the temporal fusion); a frame's estimate therefore
// sees L frames of the future where the offline run sees the whole clip, and L trades latency
// for accuracy (docs/denoising.md, "Streaming").
//
//   StreamingDenoiser s(model, body, options);
//   for each captured frame: for (const StreamedFrame& f : s.Push(joints, mask)) use(f);
//   at the end:             for (const StreamedFrame& f : s.Finish()) use(f);
//
// Missing joints are NaN or mask 0; a frame that never arrived is PushDropped() (all joints
// missing), so that frame indices stay on the capture's clock. Memory is bounded: the
// denoiser keeps only the last segment's frames. Each push runs one window, whose matrices are
// too small for BLAS threads to pay: run it with SetBlasThreads(1) (common/blas_threads.h;
// OpenBLAS's spinning threads beside another busy core made a push take ~1 s instead of ~5 ms).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "config/inference_options.h"
#include "kernels/rest_joints.h"
#include "runtime/body_arrays.h"
#include "runtime/runtime_model.h"

namespace mdvae {

struct StreamingDenoiserOptions {
  // L: frame t is returned once frame t + L has been pushed (input frames).
  int64_t lookahead = 3;
  // A segment is denoised once `hop` frames are due, and all of them are returned at once:
  // the per-frame cost falls as 1/hop, the latency of the earliest of them grows by hop - 1.
  int64_t hop = 1;
  // Frames of each segment at 30 Hz; 0: the model's window (T + 1). Must hold the look-ahead
  // and the hop: (lookahead + hop) input frames at most. 21 (two thirds of the shipped
  // model's window) was the most accurate of 11, 16, 21 and 31 on the validation split with
  // both noise protocols at L = 3, and costs two thirds of a whole window (docs/denoising.md
  // "Streaming"): the frames a push returns sit at the end of its segment, where the anti-causal
  // encoder has seen only the look-ahead, so a longer past adds cost and little else.
  int64_t context = 21;
  double fps = 30.0;  // the capture's rate; segments are resampled to 30 Hz and back
  // The performer's betas; empty: fitted to the bone lengths of the frames seen so far, then
  // frozen once shape_frames frames have been seen (the shape does not change within a take).
  std::vector<double> betas;
  int64_t shape_frames = 90;
  std::optional<InferenceOptions> inference;  // unset: the model's (denoiser.json)
  // The fusion fits a line, not a constant, to the residuals near each frame (the newest frame
  // of a segment has only past neighbours). Off: measured worse on the validation split at
  // L = 0 and 3 (docs/denoising.md, "Streaming"), the line's noise outweighing the lag it removes.
  bool local_linear_fusion = false;
  // The networks' one-row products (each push runs one window, ~120 recurrent steps) on
  // half-precision weights (RegressionNetwork::UseHalfPrecisionForOneRow, nn/half_gemv.h): a
  // third less per push, the frames moved by hundredths of a millimetre (docs/denoising.md
  // "Streaming"). Where the CPU has no vector half-precision kernel (HalfGemvIsVectorised)
  // the float32 weights run instead, since the portable loop would be slower.
  bool half_precision_weights = true;
  int network_threads = 1;

  // Throws "<where>: ..." for values out of range.
  void Validate(const std::string& where) const;
};

struct StreamedFrame {
  int64_t index = 0;                   // the input frame this is (0-based, on the capture's clock)
  std::vector<double> joints;          // [22*3] metres, the fused estimate (NaN: nothing observed yet)
  std::vector<double> decoded_joints;  // [22*3] M_beta(decoded state)
  std::vector<double> noise_variance;  // [22] m^2, q_gamma's E[v]
};

class StreamingDenoiser {
 public:
  // `model` and `body` must outlive the denoiser. Throws for bad options or a model that does
  // not match the body.
  StreamingDenoiser(const RuntimeModel& model, const BodyArrays& body, const StreamingDenoiserOptions& options);

  // Frame t: joints [22*3] metres (NaN entries are missing), mask [22] or null (all observed).
  // Returns the frames now due, oldest first (empty until L frames have arrived, or while
  // fewer than `hop` are due).
  std::vector<StreamedFrame> Push(const double* joints, const char* mask = nullptr);
  // A frame that never arrived (every joint missing).
  std::vector<StreamedFrame> PushDropped();
  // The frames still held back by the look-ahead; the stream then starts again at frame 0.
  std::vector<StreamedFrame> Finish();

  int64_t frames_pushed() const { return pushed_; }
  int64_t segment_frames() const { return segment_frames_; }  // input frames per segment
  const std::vector<double>& betas() const { return betas_; }

 private:
  // Denoises the held segment and returns its frames [next_, last].
  std::vector<StreamedFrame> Emit(int64_t last);
  void UpdateShape();

  // The model whose network each push runs: the caller's, or its copy on half-precision
  // weights (options.half_precision_weights).
  const RuntimeModel& Model() const { return half_model_.network ? half_model_ : model_; }

  const RuntimeModel& model_;
  RuntimeModel half_model_;
  const BodyArrays& body_;
  StreamingDenoiserOptions options_;
  RestJointBasis basis_;  // the body's first 22 joints, for the shape fit
  int64_t segment_frames_ = 0;
  int64_t pushed_ = 0;  // frames pushed so far
  int64_t next_ = 0;    // the next frame to return
  std::deque<std::vector<double>> joints_;  // the last segment_frames_ frames, [66] each
  std::deque<std::vector<char>> masks_;     // [22] each
  std::vector<double> betas_;
  bool shape_frozen_ = false;
  std::vector<double> shape_joints_;  // the first shape_frames frames, for the shape fit
  std::vector<char> shape_mask_;
};

}  // namespace mdvae
