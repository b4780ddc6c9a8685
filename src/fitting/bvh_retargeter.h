// Retargeting a BVH take onto the SMPL-family body: map BVH joints to body joints
// (built-in map by name overlap, or a JSON map), convert the take to the world
// (z up, metres), fit the shape on a few frames, then every frame's pose, and
// report per-joint residuals. Output: an AMASS .npz plus fit_joints [N,22,3],
// target_joints [N,M,3] and joint_residuals [N,M] (metres, float32) and
// target_names (the M BVH joint names, comma-separated string).
#pragma once

#include <torch/torch.h>

#include <array>
#include <string>
#include <vector>

#include "bvh/bvh_clip.h"
#include "fitting/body_skeleton.h"
#include "fitting/fit_targets.h"
#include "motion/motion_sequence.h"

namespace mdvae {

struct RetargetOptions {
  double unit_scale = 0.0;     // metres per BVH unit; 0: guessed (GuessBvhUnit)
  std::string up_axis;         // "x", "y", "z" (optional sign, "-y"); "": guessed
  std::string joint_map_path;  // JSON map; "": the best built-in map
  int max_frames = 0;          // fit only the first max_frames frames (0: all)
  FitOptions fit;
};

struct RetargetResult {
  MotionSequence sequence;               // poses (hands zero, SMPL width), trans, betas, fps
  std::array<double, kFitBetas> betas{};
  std::vector<std::string> target_names; // [M] BVH joints fitted
  std::vector<int> target_body_joint;    // [M]
  torch::Tensor fit_joints;              // [N,22,3] float64
  torch::Tensor target_joints;           // [N,M,3] float64
  torch::Tensor joint_residuals;         // [N,M] float64, metres
  std::string joint_map_name;
  double unit_scale = 0.0;               // metres per BVH unit used
  std::string up_axis;                   // used, e.g. "y"
  double mean_residual = 0.0;            // metres, over all frames and mapped joints
  double max_residual = 0.0;
};

// Loads a body model file (.npz) as the fitting skeleton.
BodySkeleton LoadBodySkeleton(const std::string& body_path);

// World (z up, metres) rotation for an up axis "x"/"y"/"z" with optional sign;
// throws "--up_axis: ..." for anything else.
Eigen::Matrix3d UpAxisToWorld(const std::string& up_axis);

// `where` names the take in messages (its path).
RetargetResult RetargetBvh(const BvhClip& clip, const std::string& where,
                           const BodySkeleton& skeleton, const RetargetOptions& options);
RetargetResult RetargetBvhFile(const std::string& path, const BodySkeleton& skeleton,
                               const RetargetOptions& options);

// The same motion at `fps` (ResampleSequence for the parameters; targets
// interpolated linearly at the same times; joints and residuals recomputed).
RetargetResult ResampleRetargetResult(const RetargetResult& result, const BodySkeleton& skeleton,
                                      double fps);

// Writes the AMASS .npz with the extra arrays (atomic).
void WriteRetargetResult(const std::string& path, const RetargetResult& result);

}  // namespace mdvae
