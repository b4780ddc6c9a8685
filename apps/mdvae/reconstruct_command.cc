// mdvae reconstruct: how well a trained prior reconstructs clean held-out motion.
// Each window of a dataset split (canonical, clean x0) goes through the encoder
// (posterior means) and the decoder; the joints are compared with the window's own
// joint slots in two ways: the decoder's joint slots, and M_beta of the decoded
// rotations and translation (what a denoised SMPL sequence shows). A prior rollout
// from the same x0 (latents drawn from the prior) gives the scale of "no data at all".
// Errors are reported per window (mean over frames and joints), then averaged.
#include <ATen/CPUGeneratorImpl.h>
#include <gflags/gflags.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <utility>

#include "command.h"
#include "prior/dvae_loss.h"
#include "common/error.h"
#include "common_flags.h"
#include "denoise/observation_clip.h"
#include "denoise/state_joints.h"
#include "fitting/take_split.h"
#include "geometry/rotations.h"
#include "kernels/joint_names.h"
#include "motion/motion_state.h"
#include "prior/checkpoint.h"
#include "prior/motion_dataset.h"
#include "smpl/body_model.h"

DECLARE_string(data);
DECLARE_int64(max_windows);
DEFINE_string(reconstruct_split, "val", "reconstruct: dataset split to score (train, val or test)");
DEFINE_bool(reconstruct_ik, false,
            "reconstruct: also score windows whose states come from the denoiser's joint IK of the "
            "clean FK joints (what a joint observation gives the encoder), with the take's betas and with betas fitted to the joints (denoise/internal/shape_from_joints.h)");

DEFINE_bool(reconstruct_joints, false,
            "reconstruct: also print the joint-slot error of each joint, over all windows and per source folder");

namespace mdvae::app {
namespace {

// Mean over frames of |a - b| per joint for joint blocks [W,T,66] in cm -> [W,22] in mm.
torch::Tensor PerJointErrorMm(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).reshape({a.size(0), a.size(1), -1, 3}).square().sum(-1).sqrt().mean(1) * 10.0;
}

// Mean over frames and joints of |a - b| for joint blocks [W,T,66] in cm -> [W] in mm.
torch::Tensor JointErrorMm(const torch::Tensor& a, const torch::Tensor& b) { return PerJointErrorMm(a, b).mean(1); }

// Geodesic angle (degrees) between the 6D rotation blocks of two states [W,T,D], averaged
// over frames and the 22 rotations (root + body) -> [W].
torch::Tensor RotationErrorDeg(const torch::Tensor& a, const torch::Tensor& b) {
  const auto six = [](const torch::Tensor& x) {
    const auto r = torch::cat({StateLayout::kRootOrient.Of(x), StateLayout::kPoseBody.Of(x)}, -1);
    return Rot6dToMatrix((r / kRotationScale).reshape({x.size(0), x.size(1), 22, 6}));
  };
  const auto rel = torch::matmul(six(a).transpose(-1, -2), six(b));
  const auto cos = ((rel.diagonal(0, -2, -1).sum(-1) - 1.0) / 2.0).clamp(-1.0, 1.0);
  return torch::acos(cos).mean({1, 2}) * (180.0 / M_PI);
}

// The IK route: clean FK joints of each take -> ClipFromObservation (per-frame IK, as for a
// joint observation) -> non-overlapping windows canonical from the IK'd first frame -> the
// prior (posterior means, x0 = the IK'd first state). Prints the IK floor (M_beta of the IK
// states vs the joints) and the reconstruction, against the observed joints of each window.
void ReportIkRoute(MotionDvae& model, const BodyModel& body, const std::vector<MotionSequence>& takes,
                   const std::vector<std::string>& paths, bool with_betas) {
  std::vector<double> floor_mm, rec_mm;
  for (size_t k = 0; k < takes.size(); ++k) {
    const MotionSequence& seq = takes[k];
    const std::string& path = paths[k];
    if (seq.num_frames() < model->config().window + 1) continue;
    Observation obs;
    obs.joints = SequenceJoints(seq, body).to(torch::kFloat64);
    obs.mask = torch::ones({obs.num_frames(), kObservedJoints}, torch::kBool);
    obs.fps = seq.fps;
    if (with_betas) obs.betas = seq.betas.to(torch::kFloat64);
    const ObservationClip clip = ClipFromObservation(obs, body, path);
    const bool has_betas = clip.betas.defined() && clip.betas.numel() > 0;
    const auto betas = has_betas ? clip.betas.to(torch::kFloat32) : torch::Tensor();
    const auto ik = StateJointsCm(body, clip.states, betas);
    floor_mm.push_back(JointErrorMm(ik.unsqueeze(0), (clip.joints * kStateUnitsPerMetre).to(torch::kFloat32)
                                                         .reshape({1, -1, 66})).item<double>());
    const int64_t T = model->config().window;
    const ClipWindows w = MakeClipWindows(clip, T, T, false);
    const DvaeOutput out = model->Forward(w.batch.states, /*sample=*/false);
    rec_mm.push_back(JointErrorMm(StateJointsCm(body, out.mu_x, betas), w.batch.y.slice(1, 1)).mean().item<double>());
  }
  const auto avg = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  };
  const std::string tag = with_betas ? "IK with the take's betas" : "IK with betas fitted to the joints";
  std::cout << "| " << tag << ": M_beta(IK states) vs the joints (mm, per take) | " << avg(floor_mm) << " |\n";
  std::cout << "| " << tag << ": M_beta(mu_x) vs the joints (mm, per take) | " << avg(rec_mm) << " |\n";
}

// The windows of each source folder (TakeFolderLabel of the manifest's source column, the BVH
// each take was imported from), folders in name order.
std::map<std::string, torch::Tensor> WindowsBySourceFolder(const MotionDataset& data) {
  std::map<std::string, std::vector<int64_t>> windows;
  for (int64_t w = 0; w < data.size(); ++w) {
    windows[TakeFolderLabel(data.take_sources[data.take_index[w]])].push_back(w);
  }
  std::map<std::string, torch::Tensor> out;
  for (const auto& [folder, list] : windows) out[folder] = torch::tensor(list, torch::kInt64);
  return out;
}

// "| first | name... |" and its separator row, to start a table of 1 + names.size() columns.
void PrintTableHeader(const std::string& first, const std::vector<std::string>& names) {
  std::cout << "\n| " << first << " |";
  for (const auto& n : names) std::cout << " " << n << " |";
  std::cout << "\n|---|";
  for (size_t i = 0; i < names.size(); ++i) std::cout << "---|";
  std::cout << "\n";
}

// The errors again by source folder: a mean over all windows hides a studio or rig that the
// prior fits badly. columns: a name and one value per window [W] each. Printed when the split
// holds takes of more than one folder.
void ReportBySourceFolder(const std::map<std::string, torch::Tensor>& folders,
                          const std::vector<std::pair<std::string, torch::Tensor>>& columns) {
  if (folders.size() < 2) return;
  std::vector<std::string> names = {"windows"};
  for (const auto& col : columns) names.push_back(col.first);
  PrintTableHeader("source folder", names);
  for (const auto& [folder, index] : folders) {
    std::cout << "| " << folder << " | " << index.numel() << " |";
    for (const auto& c : columns) std::cout << " " << c.second.index_select(0, index).mean().item<double>() << " |";
    std::cout << "\n";
  }
}

// --reconstruct_joints: the joint-slot error of each of the 22 joints (mm, mean over frames and
// windows [W,22]), over all windows and per source folder, to tell a joint (or a rig's mapping of
// it) that the prior cannot follow from an error spread over the body.
void ReportPerJoint(const std::map<std::string, torch::Tensor>& folders, const torch::Tensor& per_joint) {
  std::vector<std::string> columns = {"all"};
  for (const auto& f : folders) columns.push_back(f.first);
  PrintTableHeader("joint slot error (mm)", columns);
  const auto& names = SmplJointNames();
  for (int64_t j = 0; j < per_joint.size(1); ++j) {
    const auto column = per_joint.select(1, j);
    std::cout << "| " << names[j] << " | " << column.mean().item<double>() << " |";
    for (const auto& f : folders) std::cout << " " << column.index_select(0, f.second).mean().item<double>() << " |";
    std::cout << "\n";
  }
}

}  // namespace

MDVAE_COMMAND(reconstruct, "reconstruct",
              "--model RUN_DIR --data DATASET_DIR [--reconstruct_split val] [--max_windows N]",
              "Score a trained prior's reconstruction of clean windows (joint slots and M_beta)") {
  if (FLAGS_model.empty()) throw Error("--model", "a training run folder is required");
  if (FLAGS_data.empty()) throw Error("--data", "a dataset folder is required");
  const std::string checkpoint = FindModelCheckpoint(FLAGS_model);
  MotionDvae model = LoadModelFromCheckpoint(checkpoint);
  model->eval();
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  MotionDatasetOptions options;
  options.split = FLAGS_reconstruct_split;
  options.body_path = BodyPathFromFlags();
  options.window = model->config().window;
  options.stride = model->config().window;  // non-overlapping: each frame scored once
  options.max_windows = FLAGS_max_windows;
  options.use_cache = false;
  const MotionDataset data = LoadMotionDataset(FLAGS_data, options);
  const int64_t W = data.size();

  // Each take read once: its betas (the joint slots were computed with them, padded to the
  // body's count so that windows of different takes stack) and, with --reconstruct_ik, its motion.
  std::vector<MotionSequence> takes;
  std::vector<std::string> paths;
  std::vector<torch::Tensor> take_betas;
  for (const std::string& take : data.takes) {
    paths.push_back((std::filesystem::path(FLAGS_data) / (take + ".npz")).string());
    takes.push_back(ReadAmass(paths.back()));
    auto b = torch::zeros({body.num_betas()}, torch::kFloat32);
    const int64_t n = std::min<int64_t>(takes.back().betas.numel(), body.num_betas());
    if (n > 0) b.narrow(0, 0, n).copy_(takes.back().betas.reshape({-1}).narrow(0, 0, n));
    take_betas.push_back(b);
  }
  std::vector<torch::Tensor> rows;
  for (int64_t w = 0; w < W; ++w) rows.push_back(take_betas[data.take_index[w]]);
  const auto betas = torch::stack(rows);

  torch::NoGradGuard no_grad;
  auto rng = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(FLAGS_seed));
  std::vector<torch::Tensor> mbeta_sq, slot, per_joint, mbeta, gt_mbeta, rot, trans, first, last, prior_slot;
  std::vector<torch::Tensor> posterior_means, kl_per_dim;  // [n*T, Z] each
  const int64_t B = 256;
  for (int64_t s = 0; s < W; s += B) {
    const int64_t n = std::min(B, W - s);
    const auto x = data.windows.narrow(0, s, n);
    const auto gt = x.slice(1, 1);
    const auto b = betas.narrow(0, s, n);
    const DvaeOutput out = model->Forward(x, /*sample=*/false);
    const auto gt_joints = StateLayout::kJoints.Of(gt);
    per_joint.push_back(PerJointErrorMm(StateLayout::kJoints.Of(out.mu_x), gt_joints));
    slot.push_back(per_joint.back().mean(1));
    const auto decoded_joints = StateJointsCm(body, out.mu_x, b);
    mbeta.push_back(JointErrorMm(decoded_joints, gt_joints));
    mbeta_sq.push_back((decoded_joints - gt_joints).square().mean({1, 2}));
    gt_mbeta.push_back(JointErrorMm(StateJointsCm(body, gt, b), gt_joints));
    rot.push_back(RotationErrorDeg(out.mu_x, gt));
    trans.push_back((StateLayout::kTrans.Of(out.mu_x) - StateLayout::kTrans.Of(gt)).norm(2, -1).mean(1) * 10.0);
    first.push_back(JointErrorMm(StateLayout::kJoints.Of(out.mu_x).narrow(1, 0, 1), gt_joints.narrow(1, 0, 1)));
    const int64_t T = gt.size(1);
    last.push_back(JointErrorMm(StateLayout::kJoints.Of(out.mu_x).narrow(1, T - 1, 1),
                                gt_joints.narrow(1, T - 1, 1)));
    const int64_t Z = out.mu_q.size(-1);
    posterior_means.push_back(out.mu_q.reshape({-1, Z}));
    kl_per_dim.push_back(GaussianKlPerEntry(out.mu_q, out.logvar_q, out.mu_p, out.logvar_p).reshape({-1, Z}));
    const PriorRollout roll = model->SamplePrior(x.select(1, 0), T, rng);
    prior_slot.push_back(JointErrorMm(StateLayout::kJoints.Of(roll.decoded.mu_x), gt_joints));
  }
  const auto mean = [](std::vector<torch::Tensor>& v) { return torch::cat(v).mean().item<double>(); };
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "reconstruct: " << W << " windows of " << options.window << " frames from "
            << data.takes.size() << " " << options.split << " takes; model " << checkpoint << "\n\n";
  std::cout << "| quantity (mean per window) | value |\n|---|---|\n";
  std::cout << "| joint slots, posterior mean (mm) | " << mean(slot) << " |\n";
  std::cout << "| joint slots, frame 1 (mm) | " << mean(first) << " |\n";
  std::cout << "| joint slots, frame T (mm) | " << mean(last) << " |\n";
  std::cout << "| M_beta of decoded rotations + trans (mm) | " << mean(mbeta) << " |\n";
  std::cout << "| root translation (mm) | " << mean(trans) << " |\n";
  std::cout << "| rotations, root + 21 body (deg) | " << mean(rot) << " |\n";
  std::cout << "| M_beta of the clean window vs its slots (mm, should be ~0) | " << mean(gt_mbeta) << " |\n";
  std::cout << "| joint slots, prior rollout from x0 (mm) | " << mean(prior_slot) << " |\n";
  std::cout << "| M_beta per-coordinate mean squared error (cm^2): finetune --decoder_variance_cm2 | "
            << mean(mbeta_sq) << " |\n";
  {
    // Active units (Burda et al. 2016): a latent dimension whose posterior mean varies over the
    // data (variance > 0.01) carries information; the rest have collapsed onto the prior.
    const auto mu = torch::cat(posterior_means).to(torch::kFloat64);
    const auto activity = mu.var(0, /*unbiased=*/false);
    const auto kl = torch::cat(kl_per_dim).to(torch::kFloat64).mean(0);  // per frame
    std::cout << "| KL per frame, all latent dimensions (nats) | " << kl.sum().item<double>() << " |\n";
    std::cout << "| active latent dimensions (posterior-mean variance > 0.01) | "
              << (activity > 0.01).sum().item<int64_t>() << " of " << mu.size(1) << " |\n";
    const auto sorted = std::get<0>(kl.sort(0, /*descending=*/true));
    std::cout << "| KL per frame of the 8 most used dimensions (nats) |";
    for (int64_t i = 0; i < std::min<int64_t>(8, sorted.numel()); ++i) std::cout << " " << sorted[i].item<double>();
    std::cout << " |\n";
  }
  const auto folders = WindowsBySourceFolder(data);
  ReportBySourceFolder(folders,
                       {{"joint slots (mm)", torch::cat(slot)},
                        {"frame 1 (mm)", torch::cat(first)},
                        {"M_beta (mm)", torch::cat(mbeta)},
                        {"prior rollout (mm)", torch::cat(prior_slot)}});
  if (FLAGS_reconstruct_joints) ReportPerJoint(folders, torch::cat(per_joint));
  if (FLAGS_reconstruct_ik) {
    ReportIkRoute(model, body, takes, paths, true);
    ReportIkRoute(model, body, takes, paths, false);
  }
  return 0;
}

}  // namespace mdvae::app
