// BVH output shared by `export-bvh` and `denoise --bvh`: the body's own skeleton, or with
// --rig TAKE.bvh a studio's skeleton and rate (fitting/sequence_to_bvh.h). The rig is
// described by --rig, --joint_map, --unit_scale and --up_axis.
#pragma once

#include <gflags/gflags.h>

#include <string>

#include "bvh/bvh_clip.h"
#include "motion/motion_sequence.h"

DECLARE_string(rig);
DECLARE_string(bvh);  // optional BVH output of denoise and sample

namespace mdvae::app {

// Throws "<command>: ..." for rig flags without --rig, a bad --up_axis or --unit_scale.
void CheckBvhExportFlags(const std::string& command);

// The sequence on the body's skeleton (body_path) or on --rig. Throws mdvae::Error.
BvhClip SequenceToBvhFromFlags(const MotionSequence& seq, const std::string& body_path);

// "the body's skeleton" or the --rig path, for log lines.
std::string BvhTargetName();

}  // namespace mdvae::app
