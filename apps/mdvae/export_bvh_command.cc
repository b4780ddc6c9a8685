// mdvae export-bvh: write a sequence (AMASS .npz) as a BVH take, on the body's
// own skeleton or, with --rig, on a studio's skeleton (docs/joint_maps.md).
#include <gflags/gflags.h>

#include <cstdio>

#include "bvh/bvh_reader.h"
#include "bvh/bvh_writer.h"
#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "fitting/bvh_retargeter.h"
#include "fitting/sequence_to_bvh.h"
#include "motion/motion_sequence.h"
#include "retarget_flags.h"

DEFINE_string(rig, "", "export-bvh: a BVH take of the target rig (its skeleton, rate, unit and "
                       "up axis); default: the body's own skeleton");

MDVAE_COMMAND(export_bvh, "export-bvh",
              "SEQ.npz -o OUT.bvh [--body BODY.npz] [--rig TAKE.bvh [--joint_map MAP.json] "
              "[--unit_scale S] [--up_axis y]]",
              "Write a motion sequence as BVH (the body's skeleton, or a studio rig's)") {
  using namespace mdvae;
  if (args.size() != 1) throw Error("export-bvh", "expected one SEQ.npz argument");
  const std::string out = app::RequireOutputFlag("export-bvh");
  const std::string body = app::BodyPathFromFlags();
  CheckNotAnInput(out, {args[0], body, FLAGS_rig, FLAGS_joint_map});
  if (FLAGS_rig.empty() && (!FLAGS_joint_map.empty() || FLAGS_unit_scale != 0.0 || !FLAGS_up_axis.empty())) {
    throw Error("export-bvh", "--joint_map, --unit_scale and --up_axis describe a --rig; pass --rig TAKE.bvh");
  }
  if (!FLAGS_up_axis.empty()) UpAxisToWorld(FLAGS_up_axis);  // throws for a bad axis
  if (!(FLAGS_unit_scale >= 0.0)) throw MakeError("--unit_scale", FLAGS_unit_scale, " is not positive");
  const MotionSequence seq = ReadAmass(args[0]);
  const BodySkeleton skeleton = LoadBodySkeleton(body);
  BvhClip clip;
  if (FLAGS_rig.empty()) {
    clip = SequenceToBodyBvh(seq, skeleton);
  } else {
    RigExportOptions options;
    options.joint_map_path = FLAGS_joint_map;
    options.unit_scale = FLAGS_unit_scale;
    options.up_axis = FLAGS_up_axis;
    clip = SequenceToRigBvh(seq, skeleton, ReadBvh(FLAGS_rig), FLAGS_rig, options);
  }
  WriteBvh(out, clip);  // atomic: a temporary file renamed into place
  std::printf("%s: %lld frames at %g fps on %s (%d joints) -> %s\n", args[0].c_str(),
              static_cast<long long>(clip.num_frames()), clip.nominal_fps(),
              FLAGS_rig.empty() ? "the body's skeleton" : FLAGS_rig.c_str(), clip.num_joints(),
              out.c_str());
  return 0;
}
