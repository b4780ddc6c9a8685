#include "kernels/rotation_kernels.h"

#include <gtest/gtest.h>

#include <vector>

#include "geometry/rotations.h"
#include "test_support.h"

namespace mdvae {
namespace {

// Axis-angles covering both branches: tiny (Taylor), ordinary, and angles near pi (Shepperd's
// other candidates).
torch::Tensor KernelTestAxisAngles() {
  torch::manual_seed(7);
  const auto axis = torch::randn({40, 3}, kF64);
  const auto unit = axis / axis.norm(2, -1, true);
  const auto angle = torch::cat({torch::full({8, 1}, 1e-5, kF64), torch::rand({24, 1}, kF64) * 3.0,
                                 M_PI - torch::rand({8, 1}, kF64) * 1e-3},
                                0);
  return unit * angle;
}

TEST(RotationKernels, AxisAngleToMatrixMatchesTheTorchFormula) {
  const auto aa = KernelTestAxisAngles();
  const auto expected = AxisAngleToMatrix(aa).contiguous();
  for (int64_t i = 0; i < aa.size(0); ++i) {
    double R[9];
    kernels::AxisAngleToMatrix(aa[i].contiguous().data_ptr<double>(), R);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(R[k], expected.data_ptr<double>()[9 * i + k], 1e-14) << i;
  }
}

TEST(RotationKernels, MatrixToAxisAngleAndQuaternionMatchTheTorchFormulas) {
  const auto R = AxisAngleToMatrix(KernelTestAxisAngles()).contiguous();
  const auto q = MatrixToQuaternion(R).contiguous();
  const auto aa = MatrixToAxisAngle(R).contiguous();
  for (int64_t i = 0; i < R.size(0); ++i) {
    double qk[4], ak[3];
    kernels::MatrixToQuaternion(R.data_ptr<double>() + 9 * i, qk);
    kernels::MatrixToAxisAngle(R.data_ptr<double>() + 9 * i, ak);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(qk[k], q.data_ptr<double>()[4 * i + k], 1e-14) << i;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ak[k], aa.data_ptr<double>()[3 * i + k], 1e-12) << i;
  }
}

TEST(RotationKernels, Rot6dRoundTripsAndGramSchmidtMatchesTorch) {
  torch::manual_seed(8);
  const auto r6 = torch::randn({20, 6}, kF64);  // not orthonormal: Gram-Schmidt matters
  const auto expected = Rot6dToMatrix(r6).contiguous();
  for (int64_t i = 0; i < r6.size(0); ++i) {
    double R[9], back[6];
    kernels::Rot6dToMatrix(r6[i].contiguous().data_ptr<double>(), R);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(R[k], expected.data_ptr<double>()[9 * i + k], 1e-14) << i;
    kernels::MatrixToRot6d(R, back);
    const auto torch6 = MatrixToRot6d(torch::from_blob(R, {3, 3}, kF64)).contiguous();
    for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(back[k], torch6.data_ptr<double>()[k]);
  }
}

}  // namespace
}  // namespace mdvae
