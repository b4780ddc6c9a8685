// Joint names of the SMPL 24-joint tree and its SMPL-H 52-joint extension.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

// The 22 body joints (0..21) shared by SMPL and SMPL-H; HuMoR/AMASS evaluate on these.
constexpr int kNumBodyJoints = 22;
constexpr int kNumSmplJoints = 24;
constexpr int kNumSmplhJoints = 52;

// SMPL joint indices by name (subject's left = L).
namespace smpl_joint {
enum Joint {
  kPelvis, kLHip, kRHip, kSpine1, kLKnee, kRKnee, kSpine2, kLAnkle, kRAnkle, kSpine3,
  kLFoot, kRFoot, kNeck, kLCollar, kRCollar, kHead, kLShoulder, kRShoulder, kLElbow,
  kRElbow, kLWrist, kRWrist, kLHand, kRHand
};
}  // namespace smpl_joint

// "pelvis", "left_hip", ... "right_hand" (24 names).
const std::vector<std::string>& SmplJointNames();
// SMPL's parents, parents[0] = -1 (24 entries).
const std::vector<int64_t>& SmplParents();
// Index of a SMPL joint name, or -1.
int SmplJointIndex(const std::string& name);

}  // namespace mdvae
