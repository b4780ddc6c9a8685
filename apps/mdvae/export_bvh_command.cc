// mdvae export-bvh: write a sequence (AMASS .npz) as a BVH take, on the body's
// own skeleton or, with --rig, on a studio's skeleton (docs/joint_maps.md).
#include <gflags/gflags.h>

#include <cstdio>

#include "bvh/bvh_writer.h"
#include "bvh_export.h"
#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "motion/motion_sequence.h"

MDVAE_COMMAND(export_bvh, "export-bvh",
              "SEQ.npz -o OUT.bvh [--body BODY.npz] [--rig TAKE.bvh [--joint_map MAP.json] "
              "[--unit_scale S] [--up_axis y]]",
              "Write a motion sequence as BVH (the body's skeleton, or a studio rig's)") {
  using namespace mdvae;
  if (args.size() != 1) throw Error("export-bvh", "expected one SEQ.npz argument");
  const std::string out = app::RequireOutputFlag("export-bvh");
  const std::string body = app::BodyPathFromFlags();
  CheckNotAnInput(out, {args[0], body, FLAGS_rig, FLAGS_joint_map});
  app::CheckBvhExportFlags("export-bvh");
  const MotionSequence seq = ReadAmass(args[0]);
  const BvhClip clip = app::SequenceToBvhFromFlags(seq, body);
  WriteBvh(out, clip);  // atomic: a temporary file renamed into place
  std::printf("%s: %lld frames at %g fps on %s (%d joints) -> %s\n", args[0].c_str(),
              static_cast<long long>(clip.num_frames()), clip.nominal_fps(),
              app::BvhTargetName().c_str(), clip.num_joints(),
              out.c_str());
  return 0;
}
