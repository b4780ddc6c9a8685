// Foot skating: how fast the feet slide horizontally while they are on the ground.
//
// Foot joints: 7 left_ankle, 8 right_ankle, 10 left_foot, 11 right_foot (SMPL order).
// Ground contact of foot joint j over the step t -> t+1 (z up, metres):
//   z_j(t) - floor_j <= height_margin  AND  z_j(t+1) - floor_j <= height_margin  AND
//   |z_j(t+1) - z_j(t)| * fps <= max_vertical_speed,
// where floor_j is the lowest height joint j reaches in the clip (per joint, because an
// ankle rests several centimetres higher than the toes). Skate speed of a contact step:
//   ||(p_j(t+1) - p_j(t))_xy|| * fps   (m/s),
// averaged over every contact step of the four foot joints.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "motion/motion_state.h"  // kFootJoints

namespace mdvae {

struct FootContactOptions {
  double height_margin = 0.05;       // metres above the joint's lowest height
  double max_vertical_speed = 0.10;  // m/s
};

// [N-1,4] bool contact per step and foot joint (kFootJoints order) of joints
// [N,J>=22,3]; non-finite entries are never in contact.
torch::Tensor FootContacts(const torch::Tensor& joints, double fps, const FootContactOptions& options);

struct FootSkating {
  double mean_speed_m_s;  // NaN when there is no contact step
  int64_t contact_steps;  // steps (x foot joints) averaged
};

// Skating of `joints` measured over the contact steps of `contact_joints` (pass the
// ground truth so that every method is scored on the same foot plants, or the motion
// itself); both [N,J>=22,3]. Steps where `joints` is not finite are skipped.
FootSkating MeasureFootSkating(const torch::Tensor& joints, const torch::Tensor& contact_joints,
                               double fps, const FootContactOptions& options);

}  // namespace mdvae
