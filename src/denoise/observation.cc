#include "denoise/observation.h"

#include <cmath>

#include "common/error.h"
#include "io/npz.h"

namespace mdvae {
namespace {

double ReadFps(const Npz& npz, const std::string& path) {
  for (const char* key : {"fps", "mocap_framerate", "mocap_frame_rate"}) {
    if (npz.Has(key)) {
      const double fps = npz.Get(key).ScalarAsDouble(path + ": " + key);
      if (!(fps > 0.0) || !std::isfinite(fps)) throw MakeError(path, "frame rate must be > 0, got ", fps);
      return fps;
    }
  }
  throw MakeError(path, "missing key 'fps'");
}

torch::Tensor Optional(const Npz& npz, const std::string& key) {
  return npz.Has(key) ? npz.Tensor(key).to(torch::kFloat64) : torch::Tensor();
}

}  // namespace

Observation ReadObservation(const std::string& path) {
  const Npz npz = ReadNpz(path);
  Observation obs;
  const torch::Tensor joints = npz.Tensor("joints");
  if (joints.dim() != 3 || joints.size(1) != kObservedJoints || joints.size(2) != 3) {
    throw MakeError(path, "joints must be [N,", kObservedJoints, ",3], got ", joints.sizes());
  }
  if (joints.size(0) == 0) throw MakeError(path, "empty clip (0 frames)");
  obs.joints = joints.to(torch::kFloat64);
  const int64_t n = joints.size(0);
  if (npz.Has("mask")) {
    const torch::Tensor mask = npz.Tensor("mask");
    if (mask.dim() != 2 || mask.size(0) != n || mask.size(1) != kObservedJoints) {
      throw MakeError(path, "mask must be [", n, ",", kObservedJoints, "], got ", mask.sizes());
    }
    obs.mask = mask.to(torch::kFloat64).ne(0);
  } else {
    obs.mask = torch::ones({n, kObservedJoints}, torch::kBool);
  }
  obs.fps = ReadFps(npz, path);
  obs.betas = Optional(npz, "betas");
  if (obs.betas.defined()) obs.betas = obs.betas.reshape({-1});
  obs.gt_joints = Optional(npz, "gt_joints");
  obs.gt_poses = Optional(npz, "gt_poses");
  obs.gt_trans = Optional(npz, "gt_trans");
  obs.gt_betas = Optional(npz, "gt_betas");
  if (npz.Has("protocol")) obs.protocol = npz.Get("protocol").text;
  return obs;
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
  Observation out = obs;
  const torch::Tensor finite = torch::isfinite(obs.joints).all(-1);  // [N,22]
  out.mask = (obs.mask.to(torch::kBool) & finite).contiguous();
  if (!out.mask.any().item<bool>()) throw MakeError(where, "no observed joint in ", n, " frames");

  // Per joint, from one forward and one backward sweep: linear in time between the observed
  // frames either side of a gap, held from the nearest one before the first or after the last.
  torch::Tensor joints = obs.joints.clone().contiguous();
  auto j = joints.accessor<double, 3>();
  auto m = out.mask.accessor<bool, 2>();
  std::vector<bool> seen(kObservedJoints, false);
  for (int64_t k = 0; k < kObservedJoints; ++k) {
    std::vector<int64_t> prev(n, -1), next(n, -1);
    for (int64_t t = 0, last = -1; t < n; ++t) prev[t] = last = m[t][k] ? t : last;
    for (int64_t t = n - 1, last = -1; t >= 0; --t) next[t] = last = m[t][k] ? t : last;
    seen[k] = prev[n - 1] >= 0;
    if (!seen[k]) continue;
    for (int64_t t = 0; t < n; ++t) {
      if (m[t][k]) continue;
      const int64_t a = prev[t] >= 0 ? prev[t] : next[t], b = next[t] >= 0 ? next[t] : prev[t];
      const double w = a == b ? 0.0 : static_cast<double>(t - a) / static_cast<double>(b - a);
      for (int d = 0; d < 3; ++d) j[t][k][d] = (1.0 - w) * j[a][k][d] + w * j[b][k][d];
    }
  }
  // Joints never observed: the mean of the frame's (filled) other joints.
  std::vector<int64_t> seen_ids;
  for (int64_t k = 0; k < kObservedJoints; ++k) if (seen[k]) seen_ids.push_back(k);
  if (static_cast<int64_t>(seen_ids.size()) < kObservedJoints) {
    const torch::Tensor mean = joints.index_select(1, torch::tensor(seen_ids)).mean(1);  // [N,3]
    for (int64_t k = 0; k < kObservedJoints; ++k) {
      if (!seen[k]) joints.select(1, k).copy_(mean);
    }
  }
  out.joints = joints;
  return out;
}

}  // namespace mdvae
