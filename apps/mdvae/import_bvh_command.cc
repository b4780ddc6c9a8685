// mdvae import-bvh: retarget one BVH take onto the body model (AMASS .npz out).
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>

#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "fitting/bvh_retargeter.h"
#include "retarget_flags.h"

DEFINE_double(resample_fps, 0.0, "Resample the fitted motion to this rate (0: keep the take's)");

MDVAE_COMMAND(import_bvh, "import-bvh",
              "TAKE.bvh -o OUT.npz [--body BODY.npz] [--joint_map MAP.json] [--unit_scale S] "
              "[--up_axis y] [--resample_fps 30]",
              "Retarget a BVH mocap take onto the body model (AMASS .npz)") {
  using namespace mdvae;
  if (args.size() != 1) throw Error("import-bvh", "expected one TAKE.bvh argument");
  const std::string out = app::RequireOutputFlag("import-bvh");
  CheckNotAnInput(out, {args[0]});
  const BodySkeleton skeleton = LoadBodySkeleton(app::BodyPathFromFlags());
  RetargetResult r = RetargetBvhFile(args[0], skeleton, app::RetargetOptionsFromFlags());
  if (FLAGS_resample_fps < 0.0) throw MakeError("--resample_fps", FLAGS_resample_fps, " is negative");
  if (FLAGS_resample_fps > 0.0) r = ResampleRetargetResult(r, skeleton, FLAGS_resample_fps);
  WriteRetargetResult(out, r);
  std::printf("%s: %lld frames at %g fps, joint map '%s' (%zu joints), %g m/unit, up %s; "
              "joint residual mean %.1f mm, max %.1f mm -> %s\n",
              args[0].c_str(), static_cast<long long>(r.sequence.num_frames()), r.sequence.fps,
              r.joint_map_name.c_str(), r.target_names.size(), r.unit_scale, r.up_axis.c_str(),
              1000.0 * r.mean_residual, 1000.0 * r.max_residual, out.c_str());
  return 0;
}
