// Scores one predicted motion against its ground truth with every metric of
// docs/evaluation.md. NaN marks a metric that does not apply (printed "n/a").
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "eval/foot_skating.h"

namespace mdvae {

struct ScoredMotion {
  torch::Tensor joints;    // [N,22,3] float64 metres, NaN where missing
  torch::Tensor vertices;  // [N,V,3] or undefined (then V2V is n/a)
};

struct MotionMetrics {
  int64_t frames = 0;
  double mpjpe_mm, pa_mpjpe_mm, v2v_mm;
  double accel_error_m_s2, accel_error_mm_frame2;  // ||a_pred - a_gt||
  double accel_m_s2;                               // HuMoR's Accel: mean ||a_pred||
  double skate_m_s;                                // foot skating of the prediction
  double runtime_ms_per_frame;                     // NaN unless the prediction timed itself
};

// Foot contacts come from the ground truth (so all methods are scored on the same
// foot plants). `runtime_s` is the prediction's total run time, NaN when unknown.
// Throws for mismatched shapes or a non-positive fps.
MotionMetrics ScoreMotion(const ScoredMotion& pred, const ScoredMotion& gt, double fps,
                          const FootContactOptions& contact, double runtime_s);

}  // namespace mdvae
