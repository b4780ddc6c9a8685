// A denoised clip as plain arrays: what DenoiseResult (denoise/denoise_result.h) holds,
// without LibTorch, and the .npz it is written as.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/motion_arrays.h"

namespace mdvae {

struct ResultArrays {
  int64_t frames = 0;
  double fps = 30.0;                   // the input's rate
  std::vector<double> joints;          // [N*22*3] fused estimate, metres world
  std::vector<double> decoded_joints;  // [N*22*3] M_beta(decoded states)
  std::vector<double> noise_variance;  // [N*22] m^2
  std::vector<char> mask;              // [N*22] the prepared observation's
  MotionArrays motion;                 // written: fitted to `joints` (or the decoded ones)
  MotionArrays decoded_motion;         // the decoder's parameters (set by the export)
  std::vector<double> motion_joints;   // [N*22*3] FK of `motion` (set by the export)
  double runtime_s = NAN;              // wall seconds (key 'runtime_s' when set)
};

class Npz;

// Frames [begin, end) of every per-frame array of a result (a segment's core); fps, betas and
// runtime kept. Throws mdvae::Error("result: ...") for a range outside its frames.
ResultArrays SliceResultArrays(const ResultArrays& r, int64_t begin, int64_t end);

// WriteDenoiseResult's .npz (docs/denoising.md): poses (N x 156, hands zero) / trans / betas /
// gender / mocap_framerate of `motion` (none when `motion` is empty), then joints, motion_joints, decoded_joints,
// decoded_poses / decoded_trans / decoded_betas, noise_variance, mask, fps, runtime_s; keys of
// fields not set are left out. Atomic (io/npz.h). ResultArraysNpz builds it (throws
// "<where>: result of N frames has ..." for arrays of other lengths).
void WriteResultArrays(const std::string& path, const ResultArrays& result);
Npz ResultArraysNpz(const ResultArrays& result, const std::string& where);

}  // namespace mdvae
