// Acceleration metrics from second differences of joint positions.
//  - error against ground truth: mean ||a_pred - a_gt|| (the VIBE/TCMR-style
//    "Accel Err", usually printed in mm/frame^2; here in both units);
//  - HuMoR's "Accel": the mean magnitude ||a|| of the motion itself, x fps^2 (m/s^2),
//    a smoothness measure that is NOT an error against ground truth.
#pragma once

#include <torch/torch.h>

namespace mdvae {

// a_t = p_{t+1} - 2 p_t + p_{t-1} for t = 1..N-2: [N-2,P,3] (metres / frame^2) from
// [N,P,3]. An entry is NaN when any of its three frames is. N < 3 -> [0,P,3].
torch::Tensor SecondDifference(const torch::Tensor& points);

struct AccelerationError {
  double m_per_s2;        // mean ||a_pred - a_gt|| * fps^2
  double mm_per_frame2;   // the same mean in millimetres per frame^2 (x 1000, no fps)
};

// Over joints 0..21 of [N,J>=22,3] and every (frame, joint) whose second difference is
// finite in both; NaN fields when there is none (N < 3 or all masked).
AccelerationError AccelerationErrorVsGt(const torch::Tensor& pred_joints,
                                        const torch::Tensor& gt_joints, double fps);

// Mean ||a|| * fps^2 in m/s^2 over joints 0..21 and the finite second differences.
double MeanAccelerationMagnitude(const torch::Tensor& joints, double fps);

}  // namespace mdvae
