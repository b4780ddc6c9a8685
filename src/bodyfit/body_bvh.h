// A body motion on the body's own 22-joint skeleton as a BVH take, from plain arrays: what
// fitting/sequence_to_bvh.h's SequenceToBodyBvh writes for a MotionSequence, and what the
// LibTorch-free runtime writes for `mdvae-denoise --bvh`. Joint names are the SMPL names (so
// import-bvh picks the built-in "smpl" map), OFFSETs the rest joints of the motion's shape in
// centimetres, Y up (BVH (x, y, z) = world (x, z, -y)), the motion's rate. Root "pelvis": 6
// channels, the others "Zrotation Yrotation Xrotation". The BVH local rotations ARE the body's
// (SMPL and BVH compose child-to-parent the same way), so the BVH joints are the body's joints
// exactly; End Sites (head, wrists, feet) are display-only.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bvh/bvh_clip.h"
#include "kernels/motion_arrays.h"

namespace mdvae {

// The body BVH of `motion` at `fps` (its frames are root_orient's; betas beyond kFitBetas must
// be 0 or are ignored). Throws mdvae::Error("sequence: ...") for sizes that disagree, no frames,
// a rate that is not positive or values that are not finite.
BvhClip BodyPoseToBvh(const MotionArrays& motion, double fps, const BodySkeleton& skeleton);

// The body's joints at one frame: local and world rotations and world positions (the same
// forward kinematics as body_skeleton_fk.h, in Eigen), rest = SkeletonRestJoints of its betas.
struct BodyFramePose {
  std::array<Eigen::Matrix3d, kFitJoints> local;
  std::array<Eigen::Matrix3d, kFitJoints> global;
  std::array<Eigen::Vector3d, kFitJoints> position;
};
BodyFramePose PoseBodyFrame(const BodySkeleton& skeleton, const std::vector<double>& rest,
                            const MotionArrays& motion, int64_t frame);

// The first kFitBetas of `betas` (zeros after). Throws for a value that is not finite; logs a
// warning when a non-zero beta beyond them is dropped.
std::array<double, kFitBetas> FitBetasOf(const std::vector<double>& betas);

// Euler angles (degrees, in `channels` order; rotation channels only, any of
// them) whose BvhChannelRotation is `rotation`: exact for three distinct or
// proper-Euler axes, the nearest representable rotation for fewer. Among the
// equivalent solutions, the one nearest `previous` (pass nullptr for none), so
// that consecutive frames do not jump by 360 degrees.
std::vector<double> RotationToBvhAngles(const Eigen::Matrix3d& rotation, const std::vector<BvhChannel>& channels,
                                        const double* previous);

}  // namespace mdvae
