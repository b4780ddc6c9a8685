// mdvae sample: rolls the trained prior out from the first frame of a sequence and
// writes the motion as an AMASS .npz (poses from the decoded 6D rotations, trans),
// plus the decoded joint slots as `joints` [N,22,3] (metres, world).
// Rollouts longer than the model's window T continue from the last generated frame
// as a new x0, canonicalised from that frame.
#include <ATen/CPUGeneratorImpl.h>
#include <gflags/gflags.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "bvh/bvh_writer.h"
#include "bvh_export.h"
#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "eval/rollout_health.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "prior/checkpoint.h"
#include "prior/prior_motion_sampler.h"
#include "smpl/body_model.h"

DEFINE_string(x0, "", "sample: AMASS .npz whose first frame starts the rollout");
DEFINE_int32(frames, 90, "sample: frames to write, x0 included (30 Hz)");
DEFINE_int32(sample_candidates, 8,
             "sample: prior draws per 1-s window; the one whose lowest foot stays closest to the first "
             "frame's floor is kept (1: the plain draw)");

namespace mdvae::app {

MDVAE_COMMAND(sample, "sample", "--model RUN_DIR --x0 SEQ.npz -o OUT.npz [--frames 90] [--bvh OUT.bvh [--rig TAKE.bvh]]",
              "Draw a motion from the trained prior, starting at a sequence's first frame") {
  if (FLAGS_model.empty()) throw Error("--model", "a training run folder is required");
  if (FLAGS_x0.empty()) throw Error("--x0", "a sequence .npz is required");
  if (FLAGS_frames < 2) throw MakeError("--frames", "must be >= 2, got ", FLAGS_frames);
  if (FLAGS_sample_candidates < 1) {
    throw MakeError("--sample_candidates", "must be >= 1, got ", FLAGS_sample_candidates);
  }
  const std::string out_path = RequireOutputFlag("sample");
  if (!FLAGS_bvh.empty()) CheckBvhExportFlags("sample");
  CheckNotAnInput(out_path, {FLAGS_x0});

  const std::string checkpoint = FindModelCheckpoint(FLAGS_model);
  MotionDvae model = LoadModelFromCheckpoint(checkpoint);
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  MotionSequence seq = ReadAmass(FLAGS_x0);
  if (std::abs(seq.fps - kDefaultTargetFps) > 1e-6) seq = ResampleSequence(seq, kDefaultTargetFps);

  auto rng = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(FLAGS_seed));
  PriorMotionSamplerOptions options;
  options.frames = FLAGS_frames;
  options.candidates = FLAGS_sample_candidates;
  PriorMotionSamplerSummary summary;
  const torch::Tensor x0 = StateFromSequence(SliceSequence(seq, 0, 1), body);  // [1,D] world
  const torch::Tensor x = SampleMotionFromPrior(model, x0, options, rng, &summary).to(torch::kFloat64);
  const UnpackedState u = UnpackState(x);

  MotionSequence out;
  out.root_orient = u.root_orient.contiguous();
  out.pose_body = u.pose_body.contiguous();
  out.trans = u.trans.contiguous();
  out.betas = seq.betas;
  out.fps = kDefaultTargetFps;
  out.gender = seq.gender;
  Npz extra;
  extra.Set("joints", u.joints.contiguous());
  BvhClip take;
  if (!FLAGS_bvh.empty()) {
    CheckNotAnInput(FLAGS_bvh, {FLAGS_x0, out_path});
    take = SequenceToBvhFromFlags(out, BodyPathFromFlags());
  }
  WriteAmass(out_path, out, &extra);
  std::cout << "sample: " << FLAGS_frames << " frames from " << checkpoint << " -> " << out_path << "\n";
  // Does the drawn motion stay alive and on the ground? One row per second.
  std::cout << RolloutHealthTable(RolloutHealthPerSecond(u.joints, kDefaultTargetFps));
  double kept = 0.0, mean = 0.0;
  for (int64_t w = 0; w < summary.windows; ++w) {
    kept += summary.kept_floor_distance_m[w] / summary.windows;
    mean += summary.mean_floor_distance_m[w] / summary.windows;
  }
  // What the choice of draws bought: the kept windows' floor distance against one draw's.
  std::cout << std::fixed << std::setprecision(3) << "sample: lowest foot from the floor, mean of "
            << summary.windows << " window(s): " << kept << " m kept, " << mean << " m a single draw's ("
            << FLAGS_sample_candidates << " draw(s) per window)\n";
  if (!FLAGS_bvh.empty()) {
    WriteBvh(FLAGS_bvh, take);
    std::cout << "sample: BVH on " << BvhTargetName() << " -> " << FLAGS_bvh << "\n";
  }
  return 0;
}

}  // namespace mdvae::app
