// mdvae sample: rolls the trained prior out from the first frame of a sequence and
// writes the motion as an AMASS .npz (poses from the decoded 6D rotations, trans),
// plus the decoded joint slots as `joints` [N,22,3] (metres, world).
// Rollouts longer than the model's window T continue from the last generated frame
// as a new x0, canonicalised from that frame.
#include <ATen/CPUGeneratorImpl.h>
#include <gflags/gflags.h>

#include <cmath>

#include <iostream>

#include "bvh/bvh_writer.h"
#include "bvh_export.h"
#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "eval/rollout_health.h"
#include "io_torch/npy_tensor.h"
#include "motion/canonical_frame.h"
#include "motion/motion_sequence.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "prior/checkpoint.h"
#include "smpl/body_model.h"

DEFINE_string(x0, "", "sample: AMASS .npz whose first frame starts the rollout");
DEFINE_int32(frames, 90, "sample: frames to write, x0 included (30 Hz)");

namespace mdvae::app {

MDVAE_COMMAND(sample, "sample", "--model RUN_DIR --x0 SEQ.npz -o OUT.npz [--frames 90] [--bvh OUT.bvh [--rig TAKE.bvh]]",
              "Draw a motion from the trained prior, starting at a sequence's first frame") {
  if (FLAGS_model.empty()) throw Error("--model", "a training run folder is required");
  if (FLAGS_x0.empty()) throw Error("--x0", "a sequence .npz is required");
  if (FLAGS_frames < 2) throw MakeError("--frames", "must be >= 2, got ", FLAGS_frames);
  const std::string out_path = RequireOutputFlag("sample");
  if (!FLAGS_bvh.empty()) CheckBvhExportFlags("sample");
  CheckNotAnInput(out_path, {FLAGS_x0});

  const std::string checkpoint = FindModelCheckpoint(FLAGS_model);
  MotionDvae model = LoadModelFromCheckpoint(checkpoint);
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  MotionSequence seq = ReadAmass(FLAGS_x0);
  if (std::abs(seq.fps - kDefaultTargetFps) > 1e-6) seq = ResampleSequence(seq, kDefaultTargetFps);

  torch::NoGradGuard no_grad;
  auto rng = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(FLAGS_seed));
  const int64_t T = model->config().window;
  // World states, frame 0 = the sequence's first frame.
  std::vector<torch::Tensor> world{StateFromSequence(SliceSequence(seq, 0, 1), body)};
  int64_t have = 1;
  while (have < FLAGS_frames) {
    const CanonicalState c = CanonicalizeState(world.back().narrow(0, world.back().size(0) - 1, 1));
    const int64_t steps = std::min<int64_t>(T, FLAGS_frames - have);
    const PriorRollout roll = model->SamplePrior(c.x, steps, rng);   // [1,steps,D], canonical
    world.push_back(TransformState(c.transform.Inverse(), roll.decoded.mu_x[0]));
    have += steps;
  }
  const torch::Tensor x = torch::cat(world, 0).to(torch::kFloat64);  // [frames, D]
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
  if (!FLAGS_bvh.empty()) {
    WriteBvh(FLAGS_bvh, take);
    std::cout << "sample: BVH on " << BvhTargetName() << " -> " << FLAGS_bvh << "\n";
  }
  return 0;
}

}  // namespace mdvae::app
