#include "smpl/open_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "common/atomic_file.h"
#include "common/error.h"
#include "smpl/body_model.h"
#include "kernels/joint_names.h"
#include "test_support.h"

namespace mdvae {
namespace {

using Eigen::Vector3d;

const BodyModelData& Body() {
  static const BodyModelData body = MakeOpenBody();
  return body;
}

int J(const char* name) { return SmplJointIndex(name); }

// Rest joints for shape `betas` (length <= B): J_regressor @ (v_template + S b).
std::vector<Vector3d> JointsFor(const std::vector<double>& betas) {
  const BodyModelData& b = Body();
  torch::Tensor beta = torch::zeros({b.num_betas()}, torch::kFloat64);
  for (size_t k = 0; k < betas.size(); ++k) beta[k] = betas[k];
  const torch::Tensor v = b.v_template + torch::einsum("vcb,b->vc", {b.shapedirs, beta});
  const torch::Tensor j = torch::matmul(b.j_regressor, v);
  std::vector<Vector3d> out;
  for (int64_t i = 0; i < j.size(0); ++i) {
    out.emplace_back(j[i][0].item<double>(), j[i][1].item<double>(), j[i][2].item<double>());
  }
  return out;
}

std::vector<double> Unit(int k, double amount = 1.0) {
  std::vector<double> b(k + 1, 0.0);
  b[k] = amount;
  return b;
}

int Direction(const std::string& name) {
  const auto& names = OpenBodyShapeNames();
  return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
}

double Dist(const std::vector<Vector3d>& j, const char* a, const char* b) {
  return (j[J(a)] - j[J(b)]).norm();
}

TEST(OpenBodyTest, RestJointsHaveAdultSmplProportions) {
  const auto j = OpenBodyRestJoints();
  ASSERT_EQ(j.size(), 24u);
  for (const char* side : {"left", "right"}) {
    const double sign = std::string(side) == "left" ? 1.0 : -1.0;
    auto at = [&](const char* part) { return j[J((std::string(side) + "_" + part).c_str())]; };
    EXPECT_GT(sign * at("hip").x(), 0.06);
    EXPECT_LT(sign * at("hip").x(), 0.09);
    EXPECT_NEAR(at("hip").y() - at("knee").y(), 0.37, 0.02);
    EXPECT_NEAR(at("knee").y() - at("ankle").y(), 0.40, 0.02);
    EXPECT_GT(at("foot").z(), at("ankle").z() + 0.08);  // feet point forward (+z)
    EXPECT_GT(sign * at("shoulder").x(), 0.17);
    EXPECT_LT(sign * at("shoulder").x(), 0.20);
    EXPECT_NEAR((at("elbow") - at("shoulder")).norm(), 0.26, 0.01);
    EXPECT_NEAR((at("wrist") - at("elbow")).norm(), 0.25, 0.01);
    EXPECT_GT(sign * (at("hand").x() - at("wrist").x()), 0.07);  // T-pose: arms along +-x
  }
  // Spine chain rises from the pelvis to the head.
  for (auto [lo, hi] : {std::pair{"pelvis", "spine1"}, {"spine1", "spine2"}, {"spine2", "spine3"},
                        {"spine3", "neck"}, {"neck", "head"}}) {
    EXPECT_LT(j[J(lo)].y(), j[J(hi)].y()) << lo << " -> " << hi;
  }
}

TEST(OpenBodyTest, ArraysHaveSmplShapes) {
  const BodyModelData& b = Body();
  const int64_t V = b.num_vertices();
  EXPECT_GE(V, 2000);
  EXPECT_LE(V, 8000);
  EXPECT_EQ(b.v_template.sizes(), (std::vector<int64_t>{V, 3}));
  EXPECT_EQ(b.shapedirs.sizes(), (std::vector<int64_t>{V, 3, 16}));
  EXPECT_EQ(b.posedirs.sizes(), (std::vector<int64_t>{V, 3, 207}));
  EXPECT_EQ(b.j_regressor.sizes(), (std::vector<int64_t>{24, V}));
  EXPECT_EQ(b.weights.sizes(), (std::vector<int64_t>{V, 24}));
  EXPECT_EQ(b.faces.size(1), 3);
  EXPECT_EQ(b.faces.scalar_type(), torch::kInt64);
  EXPECT_EQ(b.v_template.scalar_type(), torch::kFloat64);
  EXPECT_EQ(b.parents, SmplParents());
  EXPECT_EQ(b.gender, "neutral");
  EXPECT_GE(b.faces.min().item<int64_t>(), 0);
  EXPECT_LT(b.faces.max().item<int64_t>(), V);
}

TEST(OpenBodyTest, JRegressorIsConvexAndReproducesRestJoints) {
  const BodyModelData& b = Body();
  EXPECT_GE(b.j_regressor.min().item<double>(), 0.0);
  EXPECT_LT((b.j_regressor.sum(1) - 1).abs().max().item<double>(), 1e-12);
  const auto expected = OpenBodyRestJoints();
  const auto joints = JointsFor({});
  for (int j = 0; j < 24; ++j) {
    EXPECT_LT((joints[j] - expected[j]).norm(), 1e-12) << SmplJointNames()[j];
  }
}

TEST(OpenBodyTest, MeshIsClosedAndOrientedOutward) {
  const BodyModelData& b = Body();
  auto f = b.faces.accessor<int64_t, 2>();
  // Consistently oriented and closed <=> every directed edge occurs once and
  // its reverse occurs once.
  std::map<std::pair<int64_t, int64_t>, int> directed;
  for (int64_t i = 0; i < b.faces.size(0); ++i) {
    for (int e = 0; e < 3; ++e) ++directed[{f[i][e], f[i][(e + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto rev = directed.find({edge.second, edge.first});
    if (count != 1 || rev == directed.end() || rev->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0);
  // No degenerate triangles.
  auto v = b.v_template.accessor<double, 2>();
  double min_area = 1;
  for (int64_t i = 0; i < b.faces.size(0); ++i) {
    const Vector3d p(v[f[i][0]][0], v[f[i][0]][1], v[f[i][0]][2]);
    const Vector3d q(v[f[i][1]][0], v[f[i][1]][1], v[f[i][1]][2]);
    const Vector3d r(v[f[i][2]][0], v[f[i][2]][1], v[f[i][2]][2]);
    min_area = std::min(min_area, 0.5 * (q - p).cross(r - p).norm());
  }
  EXPECT_GT(min_area, 1e-8);
  const double volume = SignedMeshVolume(b.v_template, b.faces);
  const torch::Tensor y = b.v_template.select(1, 1);
  std::printf("open body: %lld vertices, %lld faces, height %.4f m, volume %.5f m^3\n",
              static_cast<long long>(b.num_vertices()), static_cast<long long>(b.faces.size(0)),
              (y.max() - y.min()).item<double>(), volume);
  EXPECT_GT(volume, 0.06);
  EXPECT_LT(volume, 0.08);
  // Flipping every face flips the sign.
  EXPECT_NEAR(SignedMeshVolume(b.v_template, b.faces.flip({1})), -volume, 1e-12);
}

TEST(OpenBodyTest, StandsAboutOneSeventyWithSolesAtTheBottom) {
  const BodyModelData& b = Body();
  const torch::Tensor y = b.v_template.select(1, 1);
  const double min_y = y.min().item<double>(), max_y = y.max().item<double>();
  EXPECT_NEAR(max_y - min_y, 1.70, 0.03);
  const auto j = OpenBodyRestJoints();
  EXPECT_NEAR(j[J("pelvis")].y() - min_y, 0.93, 0.02);
  // The lowest vertices belong to the feet: well below the ankles, off-centre.
  const torch::Tensor low = b.v_template.index({y < min_y + 0.002});
  ASSERT_GT(low.size(0), 10);
  EXPECT_GT(low.select(1, 0).abs().min().item<double>(), 0.05);
  EXPECT_LT(low.select(1, 1).max().item<double>(), j[J("left_ankle")].y() - 0.05);
}

TEST(OpenBodyTest, SkinningWeightsAreConvexAndBlendAtJoints) {
  const BodyModelData& b = Body();
  EXPECT_GE(b.weights.min().item<double>(), 0.0);
  EXPECT_LT((b.weights.sum(1) - 1).abs().max().item<double>(), 1e-12);
  // Near the knee vertices are shared between the thigh (hip) and shin (knee).
  const torch::Tensor hip = b.weights.select(1, J("left_hip"));
  const torch::Tensor knee = b.weights.select(1, J("left_knee"));
  const torch::Tensor blended = (knee > 0.1) & (knee < 0.9) & ((hip + knee) > 0.999);
  EXPECT_GT(blended.sum().item<int64_t>(), 48);
  // Smooth: along any mesh edge the weights change by a bounded amount.
  auto f = b.faces.accessor<int64_t, 2>();
  auto w = b.weights.accessor<double, 2>();
  double max_jump = 0;
  std::string where;
  for (int64_t i = 0; i < b.faces.size(0); ++i) {
    for (int e = 0; e < 3; ++e) {
      const int64_t p = f[i][e], q = f[i][(e + 1) % 3];
      for (int j = 0; j < 24; ++j) {
        const double jump = std::abs(w[p][j] - w[q][j]);
        if (jump > max_jump) {
          max_jump = jump;
          where = SmplJointNames()[j] + " between vertices " + std::to_string(p) + " and " +
                  std::to_string(q);
        }
      }
    }
  }
  // Short bones (neck, ankle) carry only a few rings inside their blend.
  EXPECT_LT(max_jump, 0.45) << where;
  // Each joint's ring (the J_regressor support) is dominated by that joint or
  // its parent: the weights follow the skeleton.
  for (int j = 0; j < 24; ++j) {
    const torch::Tensor ring = b.j_regressor[j] > 0;
    const torch::Tensor wj = b.weights.index({ring}).select(1, j);
    const int64_t p = SmplParents()[j];
    const torch::Tensor wp =
        p >= 0 ? b.weights.index({ring}).select(1, p) : torch::zeros_like(wj);
    EXPECT_GT((wj + wp).min().item<double>(), 0.5) << SmplJointNames()[j];
  }
  // Far from joints a vertex follows one bone: mid-shin is all knee.
  const double mid_shin = 0.5 * (OpenBodyRestJoints()[J("left_knee")].y() +
                                 OpenBodyRestJoints()[J("left_ankle")].y());
  const torch::Tensor y = b.v_template.select(1, 1), x = b.v_template.select(1, 0);
  const torch::Tensor shin = ((y - mid_shin).abs() < 0.01) & (x > 0.03);
  ASSERT_GT(shin.sum().item<int64_t>(), 0);
  EXPECT_NEAR(knee.index({shin}).min().item<double>(), 1.0, 1e-12);
}

TEST(OpenBodyTest, ShapeDirectionsChangeTheirMeasurements) {
  const BodyModelData& b = Body();
  ASSERT_GE(OpenBodyShapeNames().size(), 16u);
  const auto rest = JointsFor({});
  auto change = [&](const std::string& dir, auto measure) {
    const int k = Direction(dir);
    EXPECT_LT(k, 16) << dir;
    return measure(JointsFor(Unit(k))) - measure(rest);
  };
  auto leg = [](const std::vector<Vector3d>& j) { return Dist(j, "left_hip", "left_ankle"); };
  auto arm = [](const std::vector<Vector3d>& j) {
    return Dist(j, "left_shoulder", "left_wrist");
  };
  auto torso = [](const std::vector<Vector3d>& j) { return Dist(j, "pelvis", "neck"); };
  EXPECT_GT(change("leg_length", leg), 0.03);
  EXPECT_LT(std::abs(change("leg_length", arm)), 1e-9);
  EXPECT_GT(change("arm_length", arm), 0.02);
  EXPECT_LT(std::abs(change("arm_length", leg)), 1e-9);
  EXPECT_GT(change("torso_length", torso), 0.02);
  EXPECT_LT(std::abs(change("torso_length", leg)), 1e-9);
  EXPECT_GT(change("shoulder_width",
                   [](const auto& j) { return Dist(j, "left_shoulder", "right_shoulder"); }),
            0.03);
  EXPECT_GT(change("hip_width", [](const auto& j) { return Dist(j, "left_hip", "right_hip"); }),
            0.01);
  EXPECT_GT(change("upper_vs_lower_arm",
                   [](const auto& j) {
                     return Dist(j, "left_shoulder", "left_elbow") -
                            Dist(j, "left_elbow", "left_wrist");
                   }),
            0.02);
  EXPECT_GT(change("thigh_vs_shin",
                   [](const auto& j) {
                     return Dist(j, "left_hip", "left_knee") - Dist(j, "left_knee", "left_ankle");
                   }),
            0.03);
  EXPECT_GT(change("neck_length", [](const auto& j) { return Dist(j, "neck", "head"); }), 0.01);
  EXPECT_GT(change("foot_length", [](const auto& j) { return Dist(j, "left_ankle", "left_foot"); }),
            0.008);

  // Height: the mesh's vertical extent grows by ~4% per unit.
  auto height_at = [&](int k, double amount) {
    torch::Tensor beta = torch::zeros({b.num_betas()}, torch::kFloat64);
    if (k >= 0) beta[k] = amount;
    const torch::Tensor y =
        (b.v_template + torch::einsum("vcb,b->vc", {b.shapedirs, beta})).select(1, 1);
    return (y.max() - y.min()).item<double>();
  };
  const double h0 = height_at(-1, 0);
  EXPECT_NEAR(height_at(Direction("height"), 1.0) - h0, 0.04 * h0, 0.005);
  EXPECT_NEAR(height_at(Direction("height"), -2.0) - h0, -0.08 * h0, 0.01);
  // Girth and head size change the flesh, not the skeleton.
  for (const char* dir : {"girth", "head_size"}) {
    const auto j = JointsFor(Unit(Direction(dir)));
    for (int i = 0; i < 24; ++i) EXPECT_LT((j[i] - rest[i]).norm(), 1e-9) << dir;
  }
  auto volume_at = [&](int k) {
    return SignedMeshVolume(b.v_template + b.shapedirs.select(2, k), b.faces);
  };
  const double v0 = SignedMeshVolume(b.v_template, b.faces);
  EXPECT_GT(volume_at(Direction("girth")), 1.1 * v0);
  EXPECT_GT(volume_at(Direction("head_size")), v0 + 0.0005);
}

TEST(OpenBodyTest, EveryBodyBoneLengthIsAdjustable) {
  // d(bone length)/d(beta) for the 21 bones of the 22 body joints; the body is
  // symmetric, so left/right pairs give 13 distinct lengths: need rank 13.
  const auto rest = JointsFor({});
  const auto& parents = SmplParents();
  std::vector<int> bones;  // child joints, left side and centre only
  for (int j = 1; j < 22; ++j) {
    if (SmplJointNames()[j].rfind("right_", 0) != 0) bones.push_back(j);
  }
  ASSERT_EQ(bones.size(), 13u);
  Eigen::MatrixXd jac(bones.size(), 16);
  for (int k = 0; k < 16; ++k) {
    const auto j = JointsFor(Unit(k));
    for (size_t i = 0; i < bones.size(); ++i) {
      const int c = bones[i];
      jac(i, k) = (j[c] - j[parents[c]]).norm() - (rest[c] - rest[parents[c]]).norm();
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac);
  EXPECT_GT(svd.singularValues().minCoeff(), 1e-3) << svd.singularValues().transpose();
}

TEST(OpenBodyTest, ShapeDirectionsAreDistinct) {
  const BodyModelData& b = Body();
  const torch::Tensor s = b.shapedirs.reshape({-1, b.num_betas()});
  const torch::Tensor n = s / s.norm(2, 0, true);
  const torch::Tensor gram = torch::matmul(n.t(), n);
  const double off = (gram - torch::eye(b.num_betas(), torch::kFloat64)).abs().max().item<double>();
  // "height" overlaps every proportion direction (it scales them all), so
  // the basis is independent but not orthogonal.
  const double smallest = torch::linalg_svdvals(n).min().item<double>();
  std::printf("shape directions: max |cos| %.3f, smallest singular value %.3f\n", off, smallest);
  EXPECT_LT(off, 0.9);
  EXPECT_GT(smallest, 0.03);
}

TEST(OpenBodyTest, PoseBlendShapesBulgeNearBentJoints) {
  const BodyModelData& b = Body();
  EXPECT_GT(b.posedirs.abs().max().item<double>(), 1e-4);
  // Bend the left knee 90 degrees about x: R - I has diagonal (0, -1, -1).
  const int knee = J("left_knee");
  torch::Tensor feature = torch::zeros({207}, torch::kFloat64);
  feature[(knee - 1) * 9 + 4] = -1.0;
  feature[(knee - 1) * 9 + 8] = -1.0;
  feature[(knee - 1) * 9 + 5] = -1.0;
  feature[(knee - 1) * 9 + 7] = 1.0;
  const torch::Tensor disp = torch::einsum("vcp,p->vc", {b.posedirs, feature});
  const torch::Tensor mag = disp.norm(2, 1);
  EXPECT_NEAR(mag.max().item<double>(), 0.008, 0.002);  // 2 * 4 mm at full blend
  // Only vertices shared by the left thigh and shin move, outward.
  const torch::Tensor wk = b.weights.select(1, knee);
  const torch::Tensor wh = b.weights.select(1, J("left_hip"));
  EXPECT_EQ((mag > 0).sum().item<int64_t>(), ((4 * wk * wh) >= 1e-6).sum().item<int64_t>());
  const torch::Tensor centre = torch::tensor(
      {OpenBodyRestJoints()[knee].x(), OpenBodyRestJoints()[knee].y(),
       OpenBodyRestJoints()[knee].z()}, torch::kFloat64);
  const torch::Tensor radial = b.v_template - centre;
  const torch::Tensor moved = mag > 1e-4;
  EXPECT_TRUE(((disp * radial).sum(1).index({moved}) > 0).all().item<bool>());
}

TEST(OpenBodyTest, IsDeterministicAndNumBetasSelectsTheFirstDirections) {
  const BodyModelData a = MakeOpenBody();
  OpenBodyOptions ten;
  ten.num_betas = 10;
  const BodyModelData c = MakeOpenBody(ten);
  EXPECT_TRUE(torch::equal(a.v_template, Body().v_template));
  EXPECT_TRUE(torch::equal(a.shapedirs, Body().shapedirs));
  EXPECT_TRUE(torch::equal(a.posedirs, Body().posedirs));
  EXPECT_TRUE(torch::equal(a.weights, Body().weights));
  EXPECT_TRUE(torch::equal(a.j_regressor, Body().j_regressor));
  EXPECT_TRUE(torch::equal(a.faces, Body().faces));
  EXPECT_EQ(c.num_betas(), 10);
  EXPECT_TRUE(torch::equal(c.shapedirs, a.shapedirs.slice(2, 0, 10)));
}

TEST(OpenBodyTest, RoundTripsThroughTheModelFileAndBodyModel) {
  const std::string dir = testing::TempDir();
  const std::string path = dir + "/neutral.npz", again = dir + "/again.npz";
  WriteBodyModelData(path, Body());
  WriteBodyModelData(again, MakeOpenBody());
  EXPECT_EQ(ReadFileToString(path), ReadFileToString(again));  // byte-identical files

  const BodyModelData loaded = LoadBodyModelData(path);
  EXPECT_TRUE(torch::equal(loaded.v_template, Body().v_template));
  EXPECT_TRUE(torch::equal(loaded.shapedirs, Body().shapedirs));
  EXPECT_TRUE(torch::equal(loaded.posedirs, Body().posedirs));
  EXPECT_TRUE(torch::equal(loaded.j_regressor, Body().j_regressor));
  EXPECT_TRUE(torch::equal(loaded.weights, Body().weights));
  EXPECT_TRUE(torch::equal(loaded.faces, Body().faces));
  EXPECT_EQ(loaded.parents, SmplParents());
  EXPECT_EQ(loaded.gender, "neutral");

  const BodyModel model(loaded, torch::kFloat64);
  const auto out = model.Forward(torch::zeros({1, 24, 3}, torch::kFloat64), torch::Tensor(),
                                 torch::Tensor());
  const auto rest = OpenBodyRestJoints();
  for (int j = 0; j < 24; ++j) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(out.joints[0][j][c].item<double>(), rest[j][c], 1e-6) << SmplJointNames()[j];
    }
  }
  EXPECT_LT((out.vertices[0] - Body().v_template).abs().max().item<double>(), 1e-9);
  // With a shape: the model's joints are the regressed shaped mesh's joints.
  std::vector<double> betas = {1.0, -0.5, 0.3, 2.0, -1.0, 0.5, 1.0, 0, 0, 0, 0, 0, 0, 0, 0, 0.7};
  torch::Tensor beta = torch::tensor(betas, torch::kFloat64).unsqueeze(0);
  const auto shaped = model.Forward(torch::zeros({1, 24, 3}, torch::kFloat64), beta,
                                    torch::Tensor(), false);
  const auto expected = JointsFor(betas);
  for (int j = 0; j < 24; ++j) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(shaped.joints[0][j][c].item<double>(), expected[j][c], 1e-6);
    }
  }
}

TEST(OpenBodyTest, RejectsOptionsOutOfRange) {
  OpenBodyOptions o;
  o.num_betas = 0;
  try {
    MakeOpenBody(o);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "OpenBodyOptions: num_betas must be in 1..20 (got 0)");
  }
  o = {};
  o.ring_segments = 4;
  EXPECT_THROW(MakeOpenBody(o), Error);
  o = {};
  o.ring_spacing = 0;
  EXPECT_THROW(MakeOpenBody(o), Error);
}

}  // namespace
}  // namespace mdvae
