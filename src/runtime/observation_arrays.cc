#include "runtime/observation_arrays.h"

#include <cmath>
#include <memory>

#include "common/error.h"
#include "io/npz.h"
#include "kernels/gap_fill.h"
#include "kernels/plausible_values.h"

namespace mdvae {
namespace {

constexpr int64_t kObservationJoints = 22;

std::string ObservationShapeText(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}


}  // namespace

double ReadObservationFps(const Npz& npz, const std::string& path) {
  for (const char* key : {"fps", "mocap_framerate", "mocap_frame_rate"}) {
    if (npz.Has(key)) {
      const double fps = npz.Get(key).ScalarAsDouble(path + ": " + key);
      if (!(fps > 0.0) || !std::isfinite(fps)) throw MakeError(path, "frame rate must be > 0, got ", fps);
      return fps;
    }
  }
  throw MakeError(path, "missing key 'fps'");
}


ObservationArrays ReadObservationArrays(const std::string& path) {
  const Npz npz = ReadNpz(path);
  ObservationArrays obs;
  const NpyArray& joints = npz.Numeric("joints");
  if (joints.shape.size() != 3 || joints.shape[1] != kObservationJoints || joints.shape[2] != 3) {
    throw MakeError(path, "joints must be [N,", kObservationJoints, ",3], got ", ObservationShapeText(joints.shape));
  }
  if (joints.shape[0] == 0) throw MakeError(path, "empty clip (0 frames)");
  obs.frames = joints.shape[0];
  obs.joints = joints.ToDoubles(path);
  CheckCoordinatesWithinReach(obs.joints.data(), obs.frames, kObservationJoints * 3, "joints", path);
  const int64_t n = obs.frames;
  if (npz.Has("mask")) {
    const NpyArray& mask = npz.Numeric("mask");
    if (mask.shape.size() != 2 || mask.shape[0] != n || mask.shape[1] != kObservationJoints) {
      throw MakeError(path, "mask must be [", n, ",", kObservationJoints, "], got ", ObservationShapeText(mask.shape));
    }
    const std::vector<double> m = mask.ToDoubles(path);
    obs.mask.resize(m.size());
    for (size_t i = 0; i < m.size(); ++i) obs.mask[i] = m[i] != 0;
  } else {
    obs.mask.assign(static_cast<size_t>(n * kObservationJoints), 1);
  }
  obs.fps = ReadObservationFps(npz, path);
  if (npz.Has("betas")) {
    obs.betas = npz.Numeric("betas").ToDoubles(path);
    CheckBetasPlausible(obs.betas.data(), static_cast<int64_t>(obs.betas.size()), "betas", path);
  }
  return obs;
}

void PrepareObservationFrames(double* j, const bool* mi, int64_t n, const std::string& where, bool* m) {
  bool any = false;
  for (int64_t i = 0; i < n * kObservationJoints; ++i) {
    m[i] = mi[i] && std::isfinite(j[3 * i]) && std::isfinite(j[3 * i + 1]) && std::isfinite(j[3 * i + 2]);
    any = any || m[i];
  }
  if (!any) throw MakeError(where, "no observed joint in ", n, " frames");
  // Gaps: kernels/gap_fill.h's linear fill (held before the first and after the last observed
  // frame); a joint never observed comes out NaN and is replaced below.
  FillGapsLinear(j, m, n, kObservationJoints);
  const auto at = [&](int64_t t, int64_t k) { return j + 3 * (t * kObservationJoints + k); };
  std::vector<bool> seen(kObservationJoints, false);
  for (int64_t i = 0; i < n * kObservationJoints; ++i) {
    if (m[i]) seen[i % kObservationJoints] = true;
  }
  // Joints never observed: the mean of the frame's (filled) other joints.
  int64_t seen_count = 0;
  for (int64_t k = 0; k < kObservationJoints; ++k) seen_count += seen[k];
  if (seen_count < kObservationJoints) {
    for (int64_t t = 0; t < n; ++t) {
      double mean[3] = {0, 0, 0};
      for (int64_t k = 0; k < kObservationJoints; ++k) {
        if (seen[k]) for (int d = 0; d < 3; ++d) mean[d] += at(t, k)[d];
      }
      for (int64_t k = 0; k < kObservationJoints; ++k) {
        if (!seen[k]) for (int d = 0; d < 3; ++d) at(t, k)[d] = mean[d] / static_cast<double>(seen_count);
      }
    }
  }
}

ObservationArrays PrepareObservationArrays(const ObservationArrays& obs, const std::string& where) {
  if (obs.frames == 0) throw MakeError(where, "empty clip (0 frames)");
  ObservationArrays out = obs;
  const int64_t count = obs.frames * kObservationJoints;
  std::unique_ptr<bool[]> in(new bool[static_cast<size_t>(count)]), observed(new bool[static_cast<size_t>(count)]);
  for (int64_t i = 0; i < count; ++i) in[i] = obs.mask[i] != 0;
  PrepareObservationFrames(out.joints.data(), in.get(), obs.frames, where, observed.get());
  for (int64_t i = 0; i < count; ++i) out.mask[i] = observed[i];
  return out;
}

}  // namespace mdvae
