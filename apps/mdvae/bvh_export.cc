#include "bvh_export.h"

#include "bvh/bvh_reader.h"
#include "common/error.h"
#include "common_flags.h"
#include "fitting/bvh_retargeter.h"
#include "fitting/sequence_to_bvh.h"
#include "retarget_flags.h"

DEFINE_string(rig, "", "export-bvh, denoise --bvh: a BVH take of the target rig (its skeleton, rate, "
                       "unit and up axis); default: the body's own skeleton");

DEFINE_string(bvh, "", "denoise, sample: also write the motion as BVH (a file, or a folder for several "
                       "inputs); --rig TAKE.bvh puts it on a studio's skeleton as export-bvh does");

namespace mdvae::app {

void CheckBvhExportFlags(const std::string& command) {
  if (FLAGS_rig.empty() && (!FLAGS_joint_map.empty() || FLAGS_unit_scale != 0.0 || !FLAGS_up_axis.empty())) {
    throw Error(command, "--joint_map, --unit_scale and --up_axis describe a --rig; pass --rig TAKE.bvh");
  }
  if (!FLAGS_up_axis.empty()) UpAxisToWorld(FLAGS_up_axis);  // throws for a bad axis
  if (!(FLAGS_unit_scale >= 0.0)) throw MakeError("--unit_scale", FLAGS_unit_scale, " is not positive");
}

BvhClip SequenceToBvhFromFlags(const MotionSequence& seq, const std::string& body_path) {
  const BodySkeleton skeleton = LoadBodySkeleton(body_path);
  if (FLAGS_rig.empty()) return SequenceToBodyBvh(seq, skeleton);
  RigExportOptions options;
  options.joint_map_path = FLAGS_joint_map;
  options.unit_scale = FLAGS_unit_scale;
  options.up_axis = FLAGS_up_axis;
  return SequenceToRigBvh(seq, skeleton, ReadBvh(FLAGS_rig), FLAGS_rig, options);
}

std::string BvhTargetName() { return FLAGS_rig.empty() ? "the body's skeleton" : FLAGS_rig; }

}  // namespace mdvae::app
