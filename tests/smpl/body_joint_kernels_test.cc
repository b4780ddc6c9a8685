#include "smpl/body_joint_kernels.h"
#include "kernels/joint_chain_fk.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/error.h"
#include "geometry/rotations.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"
#include "test_support.h"

namespace mdvae {
namespace {

const BodyModel& KernelBody(torch::Dtype dtype) {
  static const BodyModel f32(MakeOpenBody(), torch::kFloat32), f64(MakeOpenBody(), torch::kFloat64);
  return dtype == torch::kFloat32 ? f32 : f64;
}

TEST(BodyJointKernels, RestJointsMatchTheBodyModel) {
  torch::manual_seed(11);
  for (const auto dtype : {torch::kFloat32, torch::kFloat64}) {
    const BodyModel& body = KernelBody(dtype);
    const RestJointBasis basis = MakeRestJointBasis(body, 22);
    const auto betas = torch::randn({5}, kF64) * 1.5;  // fewer than the body's: zero-padded
    const auto expected = body.RestJoints(betas.unsqueeze(0))[0].slice(0, 0, 22).to(torch::kFloat64).contiguous();
    const std::vector<double> rest = RestJointsAt(basis, betas);
    ASSERT_EQ(rest.size(), 66u);
    const double tol = dtype == torch::kFloat32 ? 1e-6 : 1e-12;
    for (int i = 0; i < 66; ++i) EXPECT_NEAR(rest[i], expected.data_ptr<double>()[i], tol) << i;
    // The mean shape: the template itself.
    const std::vector<double> mean = RestJointsAt(basis, torch::Tensor());
    const auto tmpl = body.joint_template().slice(0, 0, 22).to(torch::kFloat64).contiguous();
    for (int i = 0; i < 66; ++i) EXPECT_DOUBLE_EQ(mean[i], tmpl.data_ptr<double>()[i]);
  }
}

TEST(BodyJointKernels, PosedJointsMatchForwardRotations) {
  const BodyModel& body = KernelBody(torch::kFloat64);
  torch::manual_seed(12);
  const int64_t n = 4, J = body.num_joints();
  const auto rot = AxisAngleToMatrix(torch::randn({n, J, 3}, kF64) * 0.8).contiguous();
  const auto trans = torch::randn({n, 3}, kF64);
  const auto betas = torch::randn({n, body.num_betas()}, kF64);
  const auto expected = body.ForwardRotations(rot, betas, trans, false).joints.contiguous();
  const RestJointBasis basis = MakeRestJointBasis(body, 22);
  for (int64_t f = 0; f < n; ++f) {
    const std::vector<double> rest = RestJointsAt(basis, betas[f]);
    double out[66], global[22 * 9];
    ChainJointPositions(basis.parents, 22, rest.data(), rot.data_ptr<double>() + f * J * 9, trans[f].contiguous().data_ptr<double>(),
                out, global);
    for (int64_t j = 0; j < 22; ++j) {
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(out[3 * j + d], expected[f][j][d].item<double>(), 1e-12) << f << " " << j;
    }
  }
}

TEST(BodyJointKernels, TooFewJointsIsAnError) {
  EXPECT_THROW(MakeRestJointBasis(KernelBody(torch::kFloat32), 1000), Error);
}

}  // namespace
}  // namespace mdvae
