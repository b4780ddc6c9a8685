#include "kernels/state_joints.h"

#include <algorithm>
#include <vector>

#include "kernels/joint_chain_fk.h"
#include "kernels/rotation_kernels.h"
#include "kernels/state_layout.h"

namespace mdvae {

void StateJointFrames(const RestJointBasis& basis, const double* x, int64_t n, const double* betas, int64_t rows,
                      int64_t k, double* out, const FrameRangeRunner& run) {
  constexpr int64_t J = StateLayout::kNumJoints;  // 22
  const int64_t used = std::min(k, basis.betas);
  std::vector<double> rest(static_cast<size_t>(rows * J * 3));
  for (int64_t r = 0; r < rows; ++r) {
    RestJointsAt(basis, k > 0 ? betas + r * k : nullptr, k > 0 ? used : 0, rest.data() + r * J * 3);
  }
  const int64_t per_row = n / rows;
  const std::function<void(int64_t, int64_t)> frames = [&](int64_t begin, int64_t end) {
    double rot[J * 9], global[J * 9], r6[6], trans[3];
    for (int64_t f = begin; f < end; ++f) {
      const double* s = x + f * StateLayout::kDim;
      for (int64_t j = 0; j < J; ++j) {
        const double* src = s + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
        for (int i = 0; i < 6; ++i) r6[i] = src[i] / kRotationScale;
        kernels::Rot6dToMatrix(r6, rot + 9 * j);
      }
      for (int d = 0; d < 3; ++d) trans[d] = s[StateLayout::kTrans.offset + d] / kStateUnitsPerMetre;
      double* o = out + f * 3 * J;
      ChainJointPositions(basis.parents, J, rest.data() + (f / per_row) * J * 3, rot, trans, o, global);
      for (int64_t i = 0; i < 3 * J; ++i) o[i] *= kStateUnitsPerMetre;
    }
  };
  if (run) {
    run(n, frames);
  } else {
    frames(0, n);
  }
}

}  // namespace mdvae
