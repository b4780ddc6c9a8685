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
#include "bodyfit/fit_targets.h"
#include "fitting/joint_map.h"
#include "motion/motion_sequence.h"

namespace mdvae {

struct RetargetOptions {
  double unit_scale = 0.0;     // metres per BVH unit; 0: guessed (GuessBvhUnit)
  std::string up_axis;         // "x", "y", "z" (optional sign, "-y"); "": guessed
  std::string joint_map_path;  // JSON map; "": the best built-in map
  int max_frames = 0;          // fit only the first max_frames frames (0: all)
  // Keep only the longest run of frames without a jump (bvh/bvh_discontinuities.h): drops
  // an inserted reference pose that the motion leaves in one frame.
  bool trim_jumps = true;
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
  int source_first_frame = 0;            // the take's frame that became frame 0 (trim_jumps)
  int jump_frames_dropped = 0;           // frames left out around jumps (trim_jumps)
  double mean_residual = 0.0;            // metres, over all frames and mapped joints
  double max_residual = 0.0;
  // Solver reports (Ceres BriefReport + totals) and wall time of the two stages.
  std::string shape_report, pose_report;
  double shape_seconds = 0.0, pose_seconds = 0.0;
};

// Loads a body model file (.npz) as the fitting skeleton.
BodySkeleton LoadBodySkeleton(const std::string& body_path);

// World (z up, metres) rotation for an up axis "x"/"y"/"z" with optional sign;
// throws "--up_axis: ..." for anything else.
Eigen::Matrix3d UpAxisToWorld(const std::string& up_axis);

// The joint map a take is fitted (or driven) with: the JSON map at
// `joint_map_path`, every entry of which must exist in the take, or for "" the
// built-in map chosen by SelectBuiltinJointMap (entries the take lacks skipped).
ResolvedJointMap ResolveTakeJointMap(const BvhClip& clip, const std::string& where,
                                     const std::string& joint_map_path);

// A take's length unit and up axis: the overrides when given (unit_scale > 0,
// up_axis non-empty), guessed otherwise: the up axis from the mapped spine
// (pelvis -> head/neck) when `map` has it and it is clear, else, like the unit,
// from bvh_skeleton_guess.h (an unknown unit logs a warning and scales the
// skeleton to 1.7 m).
struct TakeAxes {
  double unit_scale = 1.0;                                 // metres per BVH unit
  std::string up_axis;                                     // e.g. "y"
  Eigen::Matrix3d to_world = Eigen::Matrix3d::Identity();  // UpAxisToWorld(up_axis)
};
TakeAxes ResolveTakeAxes(const BvhClip& clip, const std::string& where, double unit_scale,
                         const std::string& up_axis, const ResolvedJointMap* map = nullptr);

// Throws "<where>: ..." unless the clip has frames, a positive finite frame
// time, one column per channel and only finite values (ReadBvh checks files;
// this guards clips built in memory).
void ValidateTake(const BvhClip& clip, const std::string& where);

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
