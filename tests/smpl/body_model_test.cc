#include "smpl/body_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "common/error.h"
#include "geometry/rotations.h"
#include "kernels/joint_names.h"
#include "toy_models.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::RandomModel;
using testing::TwoBoneModel;

constexpr double kHalfPi = 1.57079632679489661923;

using testing::MaxAbsDiff;

torch::Tensor Rows(std::vector<double> v, int64_t rows) {
  return torch::tensor(v, kF64).reshape({rows, 3});
}

// The bent chain: joint 1 and joint 2 each turned 90 degrees about +z.
torch::Tensor BentPose() {
  torch::Tensor pose = torch::zeros({1, 3, 3}, kF64);
  pose[0][1][2] = kHalfPi;
  pose[0][2][2] = kHalfPi;
  return pose;
}

TEST(BodyModel, TwoBoneBendMatchesHandComputation) {
  const BodyModel model(TwoBoneModel(), torch::kFloat64);
  const torch::Tensor trans = torch::tensor({{1.0, 2.0, 3.0}}, kF64);
  const BodyModel::Output out = model.Forward(BentPose(), torch::zeros({1, 2}, kF64), trans);
  // Joint 2 swings to (-1,1,0). v2 rides joint 1; v3 is half root, half
  // joint 1: (0.5,1.5,0) and (-0.5,1.5,0) average to (0,1.5,0); v4 is turned
  // 180 degrees about joint 2: (-1,1,0) + (0,-1,0).
  const torch::Tensor t = trans.reshape({1, 3});
  EXPECT_LT(MaxAbsDiff(out.joints[0], Rows({0, 0, 0, 0, 1, 0, -1, 1, 0}, 3) + t), 1e-15);
  EXPECT_LT(MaxAbsDiff(out.vertices[0],
                       Rows({0, 0, 0, 0, 1, 0, -1, 1, 0, 0, 1.5, 0, -1, 0, 0}, 5) + t),
            1e-15);
}

TEST(BodyModel, PoseBlendShapesUseRowMajorRotationMinusIdentity) {
  BodyModelData data = TwoBoneModel();
  data.posedirs[0][0][0] = 0.1;   // joint 1, (R - I)[0][0] = -1
  data.posedirs[0][1][1] = 0.2;   // joint 1, (R - I)[0][1] = -1
  data.posedirs[0][2][12] = 0.4;  // joint 2, (R - I)[1][0] = +1
  const BodyModel model(data, torch::kFloat64);
  const BodyModel::Output out = model.Forward(BentPose(), torch::Tensor(), torch::Tensor());
  EXPECT_LT(MaxAbsDiff(out.vertices[0][0], torch::tensor({-0.1, -0.2, 0.4}, kF64)), 1e-15);
  // Joints come from the rest mesh before pose blend shapes.
  EXPECT_EQ(MaxAbsDiff(out.joints[0][0], torch::zeros({3}, kF64)), 0.0);
}

TEST(BodyModel, RestPoseIsTemplatePlusShapeOffsets) {
  const BodyModel model(TwoBoneModel(), torch::kFloat64);
  const torch::Tensor betas = torch::tensor({{1.0, 2.0}}, kF64);
  const BodyModel::Output out = model.Forward(torch::zeros({1, 3, 3}, kF64), betas, torch::Tensor());
  torch::Tensor expected = TwoBoneModel().v_template.clone();
  expected.select(1, 1).add_(0.1);
  expected[4][0] += 0.6;
  EXPECT_LT(MaxAbsDiff(out.vertices[0], expected), 1e-15);
  EXPECT_LT(MaxAbsDiff(out.joints[0], Rows({0, 0.1, 0, 0, 1.1, 0, 0, 2.1, 0}, 3)), 1e-15);
  EXPECT_LT(MaxAbsDiff(model.RestJoints(betas), out.joints), 1e-15);
  // Fewer betas are zero-padded; [K] betas are shared by the batch.
  const BodyModel::Output one = model.Forward(torch::zeros({2, 9}, kF64),
                                              torch::tensor({1.0}, kF64), torch::Tensor());
  const BodyModel::Output padded = model.Forward(
      torch::zeros({2, 3, 3}, kF64), torch::tensor({{1.0, 0.0}, {1.0, 0.0}}, kF64), torch::Tensor());
  EXPECT_LT(MaxAbsDiff(one.vertices, padded.vertices), 1e-15);
}

// A per-joint, per-vertex reference written straight from the SMPL paper.
BodyModel::Output ReferenceForward(const BodyModelData& d, const torch::Tensor& pose,
                                   const torch::Tensor& betas) {
  const int64_t J = d.num_joints();
  const torch::Tensor R = AxisAngleToMatrix(pose.reshape({J, 3}));
  const torch::Tensor v_shaped = d.v_template + torch::einsum("vdb,b->vd", {d.shapedirs, betas});
  const torch::Tensor rest = torch::matmul(d.j_regressor, v_shaped);
  const torch::Tensor feature = (R.narrow(0, 1, J - 1) - torch::eye(3, kF64)).reshape({-1});
  const torch::Tensor v_posed = v_shaped + torch::einsum("vdp,p->vd", {d.posedirs, feature});
  std::vector<torch::Tensor> G(J);
  for (int64_t j = 0; j < J; ++j) {
    torch::Tensor local = torch::eye(4, kF64);
    local.narrow(0, 0, 3).narrow(1, 0, 3).copy_(R[j]);
    local.narrow(0, 0, 3).select(1, 3).copy_(j == 0 ? rest[j] : rest[j] - rest[d.parents[j]]);
    G[j] = j == 0 ? local : torch::matmul(G[d.parents[j]], local);
  }
  BodyModel::Output out;
  std::vector<torch::Tensor> joints, verts;
  for (int64_t j = 0; j < J; ++j) joints.push_back(G[j].narrow(0, 0, 3).select(1, 3));
  for (int64_t v = 0; v < d.num_vertices(); ++v) {
    torch::Tensor acc = torch::zeros({3}, kF64);
    for (int64_t j = 0; j < J; ++j) {
      const torch::Tensor Rw = G[j].narrow(0, 0, 3).narrow(1, 0, 3);
      acc += d.weights[v][j] *
             (torch::matmul(Rw, v_posed[v] - rest[j]) + G[j].narrow(0, 0, 3).select(1, 3));
    }
    verts.push_back(acc);
  }
  out.joints = torch::stack(joints);
  out.vertices = torch::stack(verts);
  return out;
}

TEST(BodyModel, SmplTreeMatchesPerJointReferenceAndJointsOnlyPath) {
  const BodyModelData data = RandomModel(SmplParents(), 30, 4, 11);
  const BodyModel model(data, torch::kFloat64);
  torch::manual_seed(3);
  const torch::Tensor pose = 0.6 * torch::randn({3, 24, 3}, kF64);
  const torch::Tensor betas = torch::randn({3, 4}, kF64);
  const torch::Tensor trans = torch::randn({3, 3}, kF64);
  const BodyModel::Output out = model.Forward(pose, betas, trans);
  for (int b = 0; b < 3; ++b) {
    const BodyModel::Output ref = ReferenceForward(data, pose[b], betas[b]);
    EXPECT_LT(MaxAbsDiff(out.vertices[b], ref.vertices + trans[b]), 1e-12);
    EXPECT_LT(MaxAbsDiff(out.joints[b], ref.joints + trans[b]), 1e-12);
  }
  const BodyModel::Output fast = model.Forward(pose, betas, trans, /*with_vertices=*/false);
  EXPECT_FALSE(fast.vertices.defined());
  EXPECT_LT(MaxAbsDiff(fast.joints, out.joints), 1e-14);
  // Rotations in, same result; float32 agrees to single precision.
  const BodyModel::Output rot = model.ForwardRotations(AxisAngleToMatrix(pose), betas, trans);
  EXPECT_LT(MaxAbsDiff(rot.vertices, out.vertices), 1e-14);
  const BodyModel model32(data);
  const BodyModel::Output out32 = model32.Forward(pose.to(torch::kFloat32), betas, trans);
  EXPECT_EQ(out32.vertices.scalar_type(), torch::kFloat32);
  EXPECT_LT(MaxAbsDiff(out32.vertices.to(torch::kFloat64), out.vertices), 1e-4);
}

TEST(BodyModel, JointShapeDirsAreRegressedShapeDirs) {
  const BodyModelData data = RandomModel(SmplParents(), 30, 5, 12);
  const BodyModel model(data, torch::kFloat64);
  EXPECT_LT(MaxAbsDiff(model.joint_template(), torch::matmul(data.j_regressor, data.v_template)),
            1e-14);
  EXPECT_LT(MaxAbsDiff(model.joint_shapedirs().select(2, 2),
                       torch::matmul(data.j_regressor, data.shapedirs.select(2, 2))),
            1e-14);
}

TEST(BodyModel, GradientsMatchFiniteDifferences) {
  const BodyModelData data = RandomModel(SmplParents(), 12, 3, 13);
  const BodyModel model(data, torch::kFloat64);
  torch::manual_seed(5);
  torch::Tensor pose = 0.5 * torch::randn({1, 24, 3}, kF64);
  pose[0][4].zero_();  // a joint exactly at the identity
  const torch::Tensor betas = torch::randn({1, 3}, kF64);
  const torch::Tensor wv = torch::randn({1, 12, 3}, kF64), wj = torch::randn({1, 24, 3}, kF64);
  auto loss = [&](const torch::Tensor& p, const torch::Tensor& b) {
    const BodyModel::Output o = model.Forward(p, b, torch::Tensor());
    return (o.vertices * wv).sum() + (o.joints * wj).sum();
  };
  torch::Tensor p = pose.clone().requires_grad_(true), b = betas.clone().requires_grad_(true);
  loss(p, b).backward();
  const double eps = 1e-6;
  for (int64_t k : {0, 5, 12, 14, 30, 50, 71}) {  // includes the identity joint (12..14)
    torch::Tensor e = torch::zeros({1, 72}, kF64);
    e[0][k] = eps;
    e = e.reshape({1, 24, 3});
    const double fd = (loss(pose + e, betas) - loss(pose - e, betas)).item<double>() / (2 * eps);
    EXPECT_NEAR(p.grad().reshape({-1})[k].item<double>(), fd, 1e-6 * std::max(1.0, std::abs(fd)))
        << "pose " << k;
  }
  for (int64_t k = 0; k < 3; ++k) {
    torch::Tensor e = torch::zeros({1, 3}, kF64);
    e[0][k] = eps;
    const double fd = (loss(pose, betas + e) - loss(pose, betas - e)).item<double>() / (2 * eps);
    EXPECT_NEAR(b.grad()[0][k].item<double>(), fd, 1e-6 * std::max(1.0, std::abs(fd)))
        << "beta " << k;
  }
}

TEST(BodyModel, BadInputsNameTheProblem) {
  const BodyModel model(TwoBoneModel(), torch::kFloat64);
  const torch::Tensor pose = torch::zeros({2, 3, 3}, kF64);
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message([&] { model.Forward(torch::zeros({2, 4, 3}), torch::Tensor(), torch::Tensor()); }),
            "body model: pose has shape [2, 4, 3], expected [B,3,3] or [B,9] axis-angle");
  EXPECT_EQ(message([&] { model.Forward(pose, torch::zeros({2, 3}), torch::Tensor()); }),
            "body model: betas have 3 components but the model has 2");
  EXPECT_EQ(message([&] { model.Forward(pose, torch::zeros({3, 2}), torch::Tensor()); }),
            "body model: betas have shape [3, 2], expected [2,K] or [K] floating point");
  EXPECT_EQ(message([&] { model.Forward(pose, torch::Tensor(), torch::zeros({2, 2})); }),
            "body model: trans has shape [2, 2], expected [2,3]");
  EXPECT_EQ(message([&] {
              model.ForwardRotations(torch::zeros({2, 3, 3}), torch::Tensor(), torch::Tensor());
            }),
            "body model: rotations have shape [2, 3, 3], expected [B,3,3,3]");
  BodyModelData bad = TwoBoneModel();
  bad.parents = {-1, 2, 1};
  EXPECT_EQ(message([&] { BodyModel m(bad); }),
            "body model: key 'kintree_table' gives joint 1 the parent 2; every parent must be a "
            "joint that precedes its child");
}

}  // namespace
}  // namespace mdvae
