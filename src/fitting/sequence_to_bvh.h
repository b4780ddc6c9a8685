// Writing a body-model motion sequence (AMASS layout: world z up, metres) back
// as a BVH take, so that any DCC tool can show a result.
//
//  - SequenceToBodyBvh: the body's own 22-joint skeleton (bodyfit/body_bvh.h,
//    which writes it from plain arrays for the LibTorch-free runtime too).
//  - SequenceToRigBvh: a studio's own skeleton, taken from one of its takes
//    (hierarchy, OFFSETs, channel orders, rate, unit, up axis); see the .cc for
//    how rotations are transferred when rest poses differ.
#pragma once

#include <string>

#include "bodyfit/body_bvh.h"  // RotationToBvhAngles, and the LibTorch-free body BVH
#include "bvh/bvh_clip.h"
#include "fitting/body_skeleton.h"
#include "motion/motion_sequence.h"

namespace mdvae {

// The body BVH of `seq` (betas beyond kFitBetas and hand poses are ignored).
// Throws mdvae::Error("sequence: ...") for an invalid sequence (ValidateSequence).
BvhClip SequenceToBodyBvh(const MotionSequence& seq, const BodySkeleton& skeleton);

struct RigExportOptions {
  std::string joint_map_path;  // JSON map (every entry must exist in the rig); "": built-in
  double unit_scale = 0.0;     // metres per rig unit; 0: guessed from the rig take
  std::string up_axis;         // rig up axis "x"/"y"/"z" (optional sign); "": guessed
};

// `seq` on the rig of `rig` (a take of it; its frames only serve the unit and
// up-axis guesses), resampled to the rig's rate when the rates differ. Mapped
// joints are driven so that the rig's bones point where the body's do;
// unmapped joints keep their rest rotation, and every position channel below
// the root keeps its OFFSET. The root's position channels place the rig where
// its mapped joints best fit their body joints (least squares, each frame), not
// its root on the pelvis: a studio's hips are centimetres from the body's. `rig_where` names the rig in errors (its path).
// Throws mdvae::Error for an invalid sequence, a rig no map fits (one line
// listing the unmapped names) or a map naming joints the rig lacks.
BvhClip SequenceToRigBvh(const MotionSequence& seq, const BodySkeleton& skeleton,
                         const BvhClip& rig, const std::string& rig_where,
                         const RigExportOptions& options = {});


}  // namespace mdvae
