#include "denoise/observation.h"

#include <cmath>

#include "common/error.h"
#include "motion/plausible_values.h"
#include "io_torch/npy_tensor.h"
#include "runtime/observation_arrays.h"

namespace mdvae {
namespace {

torch::Tensor Optional(const Npz& npz, const std::string& key) {
  return npz.Has(key) ? npz.Tensor(key).to(torch::kFloat64) : torch::Tensor();
}

}  // namespace

Observation ReadObservation(const std::string& path) {
  const Npz npz = ReadNpz(path);
  Observation obs;
  obs.joints = npz.Tensor("joints").to(torch::kFloat64);  // integer files too
  const int64_t frames = obs.joints.dim() > 0 ? obs.joints.size(0) : 0;  // a 0-d one is refused below
  obs.mask = npz.Has("mask") ? npz.Tensor("mask") : torch::ones({frames, kObservedJoints}, torch::kBool);
  obs.betas = Optional(npz, "betas");
  if (obs.betas.defined()) obs.betas = obs.betas.reshape({-1});
  ValidateObservation(obs, path);
  obs.mask = obs.mask.to(torch::kFloat64).ne(0);
  obs.fps = ReadObservationFps(npz, path);
  obs.gt_joints = Optional(npz, "gt_joints");
  obs.gt_poses = Optional(npz, "gt_poses");
  obs.gt_trans = Optional(npz, "gt_trans");
  obs.gt_betas = Optional(npz, "gt_betas");
  if (npz.Has("protocol")) obs.protocol = npz.Get("protocol").text;
  return obs;
}

void ValidateObservation(const Observation& obs, const std::string& where, int64_t first_frame) {
  const torch::Tensor& joints = obs.joints;
  if (!joints.defined()) throw MakeError(where, "joints must be [N,", kObservedJoints, ",3], got none");
  if (joints.dim() != 3 || joints.size(1) != kObservedJoints || joints.size(2) != 3) {
    throw MakeError(where, "joints must be [N,", kObservedJoints, ",3], got ", joints.sizes());
  }
  if (joints.scalar_type() != torch::kFloat64 && joints.scalar_type() != torch::kFloat32) {
    throw MakeError(where, "joints must be float32 or float64, got ", joints.scalar_type());
  }
  const int64_t n = joints.size(0);
  if (n == 0) throw MakeError(where, "empty clip (0 frames)");
  CheckCoordinatesWithinReach(joints, "joints", where, first_frame);
  if (!obs.mask.defined()) throw MakeError(where, "mask must be [", n, ",", kObservedJoints, "], got none");
  if (obs.mask.dim() != 2 || obs.mask.size(0) != n || obs.mask.size(1) != kObservedJoints) {
    throw MakeError(where, "mask must be [", n, ",", kObservedJoints, "], got ", obs.mask.sizes());
  }
  if (!(obs.fps > 0.0) || !std::isfinite(obs.fps)) throw MakeError(where, "frame rate must be > 0, got ", obs.fps);
  CheckBetasPlausible(obs.betas, "betas", where);
}

void WriteObservation(const std::string& path, const Observation& obs) {
  if (!obs.joints.defined() || obs.joints.dim() != 3 || obs.joints.size(1) != kObservedJoints) {
    throw MakeError(path, "observation joints must be [N,", kObservedJoints, ",3]");
  }
  Npz npz;
  npz.Set("joints", obs.joints.contiguous());
  const torch::Tensor mask = obs.mask.defined()
                                 ? obs.mask
                                 : torch::ones({obs.num_frames(), kObservedJoints}, torch::kBool);
  npz.Set("mask", mask.to(torch::kUInt8).contiguous());
  npz.Set("fps", torch::tensor(obs.fps, torch::kFloat64));
  const std::pair<const char*, const torch::Tensor*> optional[] = {
      {"betas", &obs.betas},       {"gt_joints", &obs.gt_joints}, {"gt_poses", &obs.gt_poses},
      {"gt_trans", &obs.gt_trans}, {"gt_betas", &obs.gt_betas}};
  for (const auto& [key, t] : optional) {
    if (t->defined()) npz.Set(key, t->contiguous());
  }
  if (!obs.protocol.empty()) npz.Set("protocol", NpyArray::FromString(obs.protocol));
  WriteNpz(path, npz);
}

Observation PrepareObservation(const Observation& obs, const std::string& where) {
  const int64_t n = obs.num_frames();
  if (n == 0) throw MakeError(where, "empty clip (0 frames)");
  if (obs.joints.dim() != 3 || obs.joints.size(1) != kObservedJoints || obs.joints.size(2) != 3 ||
      !obs.mask.defined() || obs.mask.sizes() != obs.joints.sizes().slice(0, 2)) {
    throw MakeError(where, "joints must be [N,", kObservedJoints, ",3] with an [N,", kObservedJoints, "] mask");
  }
  // Plain loops on the buffers (a 1-s clip is 660 entries, cheaper than one torch op each),
  // the runtime's own preparation.
  Observation out = obs;
  torch::Tensor joints = obs.joints.to(torch::kFloat64, /*non_blocking=*/false, /*copy=*/true).contiguous();
  const torch::Tensor in_mask = obs.mask.to(torch::kBool).contiguous();
  out.mask = torch::empty({n, kObservedJoints}, torch::kBool);
  PrepareObservationFrames(joints.data_ptr<double>(), in_mask.data_ptr<bool>(), n, where, out.mask.data_ptr<bool>());
  out.joints = joints;
  return out;
}

}  // namespace mdvae
