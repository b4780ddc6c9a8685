#include "motion/mirror_state.h"

#include <vector>

#include "common/error.h"
#include "kernels/state_layout.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

// Source index and sign of every output component: x'[k] = sign[k] * x[source[k]].
struct MirrorMap {
  std::vector<int64_t> source;
  std::vector<double> sign;
};

MirrorMap BuildMirrorMap() {
  using L = StateLayout;
  MirrorMap m;
  m.source.resize(L::kDim);
  m.sign.assign(L::kDim, 1.0);
  for (int64_t k = 0; k < L::kDim; ++k) m.source[k] = k;
  // trans keeps its source and sign; trans_x also takes -2 p_0x, added in MirrorStates.
  // 6D = (c0, c1): M R M has columns (-M c0, M c1).
  const double six_sign[6] = {1, -1, -1, -1, 1, 1};
  for (int k = 0; k < 6; ++k) m.sign[L::kRootOrient.offset + k] = six_sign[k];
  const auto& twin = MirrorJointTwins();
  for (int64_t j = 1; j < L::kNumJoints; ++j) {  // pose_body holds joints 1..21
    for (int k = 0; k < 6; ++k) {
      m.source[L::kPoseBody.offset + 6 * (j - 1) + k] = L::kPoseBody.offset + 6 * (twin[j] - 1) + k;
      m.sign[L::kPoseBody.offset + 6 * (j - 1) + k] = six_sign[k];
    }
  }
  for (int64_t j = 0; j < L::kNumJoints; ++j) {
    for (int k = 0; k < 3; ++k) {
      m.source[L::kJoints.offset + 3 * j + k] = L::kJoints.offset + 3 * twin[j] + k;
      m.sign[L::kJoints.offset + 3 * j + k] = k == 0 ? -1.0 : 1.0;
    }
  }
  return m;
}

}  // namespace

const std::array<int64_t, 22>& MirrorJointTwins() {
  using namespace smpl_joint;
  static const std::array<int64_t, 22> twins = [] {
    std::array<int64_t, 22> t{};
    for (int64_t j = 0; j < 22; ++j) t[j] = j;
    const int pairs[][2] = {{kLHip, kRHip},         {kLKnee, kRKnee},         {kLAnkle, kRAnkle},
                            {kLFoot, kRFoot},       {kLCollar, kRCollar},     {kLShoulder, kRShoulder},
                            {kLElbow, kRElbow},     {kLWrist, kRWrist}};
    for (const auto& p : pairs) t[p[0]] = p[1], t[p[1]] = p[0];
    return t;
  }();
  return twins;
}

torch::Tensor MirrorStates(const torch::Tensor& x) {
  if (!x.defined() || x.dim() < 1 || x.size(-1) != StateLayout::kDim) {
    throw MakeError("MirrorStates", "states must be [..., ", StateLayout::kDim, "], got ",
                    x.defined() ? x.sizes() : c10::IntArrayRef{});
  }
  // Built once: the trainer mirrors on every step.
  static const MirrorMap map = BuildMirrorMap();
  static const torch::Tensor source = torch::tensor(map.source, torch::kInt64);
  static const torch::Tensor sign64 = torch::tensor(map.sign, torch::kFloat64);
  const torch::Tensor sign = sign64.to(x.options());
  torch::Tensor y = x.index_select(-1, source) * sign;
  const int64_t tx = StateLayout::kTrans.offset, p0x = StateLayout::kJoints.offset;
  y.select(-1, tx).sub_(x.select(-1, p0x), 2.0);
  return y;
}

}  // namespace mdvae
