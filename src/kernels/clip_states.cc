#include "kernels/clip_states.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/error.h"
#include "kernels/gap_fill.h"
#include "kernels/gaussian_kernel.h"
#include "kernels/state_layout.h"

namespace mdvae {
namespace {

constexpr int64_t kIkJoints = 22;

// x as the body's dtype holds it.
double InBodyDtype(bool to_float, double x) { return to_float ? static_cast<double>(static_cast<float>(x)) : x; }

// RestJointsAt with the betas first converted to the body's dtype (as BodyModel reads them).
std::vector<double> RestOf(const RestJointBasis& basis, const double* betas, int64_t k) {
  std::vector<double> b(betas, betas + k);
  for (double& v : b) v = InBodyDtype(basis.round_to_float, v);
  std::vector<double> rest(static_cast<size_t>(basis.joints * 3));
  RestJointsAt(basis, b.data(), k, rest.data());
  return rest;
}

void CheckBasis(const RestJointBasis& basis) {
  if (basis.joints < kIkJoints) throw MakeError("joint IK", "body model has ", basis.joints, " joints, need >= 22");
}

}  // namespace

std::vector<float> AnalyticIkStateFrames(const RestJointBasis& basis, const double* joints, const double* weights,
                                         int64_t n, const double* betas, int64_t k, const FrameRangeRunner& run) {
  CheckBasis(basis);
  const bool to_float = basis.round_to_float;
  const std::vector<double> rest = RestOf(basis, betas, k);
  // FitJointsIk hands the IK (joints in the body's dtype * 100) / 100.
  std::vector<double> y(joints, joints + n * kIkJoints * 3);
  for (double& v : y) {
    if (to_float) {
      float f = static_cast<float>(v);
      f = f * 100.0f;
      f = f / 100.0f;
      v = f;
    } else {
      v = v * 100.0 / 100.0;
    }
  }
  std::vector<double> w(weights, weights + n * kIkJoints);
  if (to_float) for (double& v : w) v = InBodyDtype(true, v);
  std::vector<double> rot(static_cast<size_t>(n * kIkJoints * 9)), trans(static_cast<size_t>(n * 3)),
      pos(static_cast<size_t>(n * kIkJoints * 3));
  AnalyticJointIkFrames(basis.parents, rest.data(), y.data(), w.data(), n, false, rot.data(), trans.data(), pos.data(),
                        run);
  std::vector<float> states(static_cast<size_t>(n * StateLayout::kDim));
  float* x = states.data();
  for (int64_t f = 0; f < n; ++f, x += StateLayout::kDim) {
    for (int d = 0; d < 3; ++d) x[StateLayout::kTrans.offset + d] = static_cast<float>(trans[3 * f + d] * kStateUnitsPerMetre);
    for (int64_t j = 0; j < kIkJoints; ++j) {
      const double* R = rot.data() + 9 * (f * kIkJoints + j);
      float* r6 = x + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
      for (int i = 0; i < 3; ++i) {
        r6[i] = static_cast<float>(R[3 * i] * kRotationScale);
        r6[3 + i] = static_cast<float>(R[3 * i + 1] * kRotationScale);
      }
      for (int d = 0; d < 3; ++d) {
        x[StateLayout::kJoints.offset + 3 * j + d] =
            static_cast<float>(pos[3 * (f * kIkJoints + j) + d] * kStateUnitsPerMetre);
      }
    }
  }
  return states;
}

std::vector<CanonicalTransform> SmoothedRootCanonicalTransformFrames(const RestJointBasis& basis,
                                                                     const double* joints, const double* weights,
                                                                     int64_t n, const double* betas, int64_t k,
                                                                     double sigma_frames, const FrameRangeRunner& run) {
  CheckBasis(basis);
  if (!(sigma_frames > 0)) throw MakeError("GaussianSmoothJoints", "sigma_frames must be > 0, got ", sigma_frames);
  const int64_t C = kIkJoints * 3;
  const bool to_float = basis.round_to_float;
  std::vector<double> w(weights, weights + n * kIkJoints);
  if (to_float) for (double& v : w) v = InBodyDtype(true, v);
  // GaussianSmoothJoints' fill (a joint observed in no frame becomes NaN there).
  std::unique_ptr<bool[]> observed(new bool[static_cast<size_t>(n * kIkJoints)]);
  for (int64_t i = 0; i < n * kIkJoints; ++i) {
    observed[i] = w[i] != 0 && std::isfinite(joints[3 * i]) && std::isfinite(joints[3 * i + 1]) &&
                  std::isfinite(joints[3 * i + 2]);
  }
  std::vector<double> filled(joints, joints + n * C);
  FillGapsLinear(filled.data(), observed.get(), n, kIkJoints);
  std::vector<double> smoothed(filled.size());
  GaussianSmoothRows(filled.data(), n, C, sigma_frames, kDefaultGaussianTruncate, smoothed.data());
  // Never-observed joints keep their values; then the IK's input in the body's dtype.
  for (size_t i = 0; i < smoothed.size(); ++i) {
    smoothed[i] = InBodyDtype(to_float, std::isfinite(smoothed[i]) ? smoothed[i] : joints[i]);
  }
  const std::vector<double> rest = RestOf(basis, betas, k);
  std::vector<double> rot(static_cast<size_t>(n * kIkJoints * 9)), trans(static_cast<size_t>(n * 3));
  AnalyticJointIkFrames(basis.parents, rest.data(), smoothed.data(), w.data(), n, true, rot.data(), trans.data(),
                        nullptr, run);
  std::vector<CanonicalTransform> out;
  out.reserve(static_cast<size_t>(n));
  for (int64_t f = 0; f < n; ++f) {
    const double* R = rot.data() + 9 * f * kIkJoints;
    // The pelvis: trans + J_0(beta) (SMPL rotates about it).
    out.push_back(CanonicalTransformFromAxes(R[2], R[5], R[0], R[3], trans[3 * f] + rest[0], trans[3 * f + 1] + rest[1]));
  }
  return out;
}

}  // namespace mdvae
