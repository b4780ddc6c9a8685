#include "denoise/observation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae {
namespace {


Observation Simple(int64_t n) {
  Observation o;
  o.joints = torch::arange(n * 66, kF64).reshape({n, 22, 3});
  o.mask = torch::ones({n, 22}, torch::kBool);
  o.fps = 60.0;
  return o;
}

using testing::ErrorOf;

// The torch implementation PrepareObservation replaced, kept as the reference.
Observation TorchPrepareObservation(const Observation& obs) {
  const int64_t n = obs.num_frames();
  Observation out = obs;
  out.mask = (obs.mask.to(torch::kBool) & torch::isfinite(obs.joints).all(-1)).contiguous();
  torch::Tensor joints = obs.joints.clone().contiguous();
  auto j = joints.accessor<double, 3>();
  auto m = out.mask.accessor<bool, 2>();
  std::vector<bool> seen(22, false);
  for (int64_t k = 0; k < 22; ++k) {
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
  std::vector<int64_t> seen_ids;
  for (int64_t k = 0; k < 22; ++k) if (seen[k]) seen_ids.push_back(k);
  const torch::Tensor mean = joints.index_select(1, torch::tensor(seen_ids)).mean(1);
  for (int64_t k = 0; k < 22; ++k) if (!seen[k]) joints.select(1, k).copy_(mean);
  out.joints = joints;
  return out;
}

TEST(Observation, PrepareMatchesTheTorchReference) {
  torch::manual_seed(5);
  Observation o;
  o.joints = torch::randn({12, 22, 3}, kF64);
  o.mask = torch::rand({12, 22}, kF64) > 0.3;
  o.joints[4][3][1] = std::nan("");  // non-finite under a 1 mask: missing too
  o.mask.select(1, 9).fill_(false);  // never observed
  o.fps = 30.0;
  const Observation fast = PrepareObservation(o, "x");
  const Observation slow = TorchPrepareObservation(o);
  EXPECT_TRUE(torch::equal(fast.mask, slow.mask));
  EXPECT_FALSE(fast.mask[4][3].item<bool>());
  EXPECT_TRUE(torch::allclose(fast.joints, slow.joints, 0, 1e-14));
  EXPECT_TRUE(torch::isfinite(fast.joints).all().item<bool>());
  EXPECT_TRUE(torch::isnan(o.joints[4][3][1]).item<bool>());  // the input is not modified
}

TEST(Observation, WriteReadRoundTrip) {
  Observation o = Simple(4);
  o.mask[1][3] = false;
  o.betas = torch::tensor({0.5, -0.25}, kF64);
  o.gt_joints = o.joints + 1.0;
  o.protocol = "gaussian 0.04";
  const std::string path = testing::TempDir() + "/obs.npz";
  WriteObservation(path, o);
  const Observation r = ReadObservation(path);
  EXPECT_TRUE(torch::equal(r.joints, o.joints));
  EXPECT_TRUE(torch::equal(r.mask, o.mask));
  EXPECT_TRUE(torch::equal(r.betas, o.betas));
  EXPECT_TRUE(torch::equal(r.gt_joints, o.gt_joints));
  EXPECT_DOUBLE_EQ(r.fps, 60.0);
  EXPECT_EQ(r.protocol, "gaussian 0.04");
  EXPECT_EQ(ReadNpz(path).Get("mask").dtype, DType::kUInt8);
}

TEST(Observation, PrepareInterpolatesGapsAndHoldsTheEnds) {
  Observation o = Simple(6);
  o.mask[0][2] = false;                       // before the first observation: frame 1's value
  o.joints[3][4][1] = std::nan("");           // NaN: missing; halfway between frames 2 and 4
  o.mask[2][7] = false;
  o.mask[3][7] = false;
  o.mask[4][7] = false;                       // frames 2..4 between frames 1 and 5
  o.mask[5][9] = false;                       // after the last observation: frame 4's value
  const Observation p = PrepareObservation(o, "x.npz");
  EXPECT_FALSE(p.mask[0][2].item<bool>());
  EXPECT_FALSE(p.mask[3][4].item<bool>());
  EXPECT_TRUE(torch::equal(p.joints[0][2], o.joints[1][2]));
  EXPECT_TRUE(torch::allclose(p.joints[3][4], 0.5 * (o.joints[2][4] + o.joints[4][4])));
  EXPECT_TRUE(torch::allclose(p.joints[2][7], 0.75 * o.joints[1][7] + 0.25 * o.joints[5][7]));
  EXPECT_TRUE(torch::allclose(p.joints[4][7], 0.25 * o.joints[1][7] + 0.75 * o.joints[5][7]));
  EXPECT_TRUE(torch::equal(p.joints[5][9], o.joints[4][9]));
  EXPECT_FALSE(torch::allclose(o.joints[1][7], o.joints[5][7]));  // the checks can tell frames apart
  EXPECT_TRUE(torch::isfinite(p.joints).all().item<bool>());
}

TEST(Observation, NeverObservedJointTakesFrameMean) {
  Observation o = Simple(2);
  o.mask.select(1, 5).fill_(false);
  const Observation p = PrepareObservation(o, "x.npz");
  std::vector<int64_t> others;
  for (int64_t k = 0; k < 22; ++k) if (k != 5) others.push_back(k);
  EXPECT_TRUE(torch::allclose(p.joints.select(1, 5),
                              o.joints.index_select(1, torch::tensor(others)).mean(1)));
}

TEST(Observation, Errors) {
  Observation o = Simple(3);
  o.joints.fill_(std::nan(""));
  EXPECT_EQ(ErrorOf([&] { PrepareObservation(o, "a.npz"); }), "a.npz: no observed joint in 3 frames");

  const std::string dir = testing::TempDir();
  Npz bad;
  bad.Set("joints", torch::zeros({3, 24, 3}, kF64));
  bad.Set("fps", torch::tensor(30.0, kF64));
  WriteNpz(dir + "/bad.npz", bad);
  EXPECT_EQ(ErrorOf([&] { ReadObservation(dir + "/bad.npz"); }),
            dir + "/bad.npz: joints must be [N,22,3], got [3, 24, 3]");
  Npz empty;
  empty.Set("joints", torch::zeros({0, 22, 3}, kF64));
  empty.Set("fps", torch::tensor(30.0, kF64));
  WriteNpz(dir + "/empty.npz", empty);
  EXPECT_EQ(ErrorOf([&] { ReadObservation(dir + "/empty.npz"); }), dir + "/empty.npz: empty clip (0 frames)");
  Npz nofps;
  nofps.Set("joints", torch::zeros({2, 22, 3}, kF64));
  WriteNpz(dir + "/nofps.npz", nofps);
  EXPECT_EQ(ErrorOf([&] { ReadObservation(dir + "/nofps.npz"); }), dir + "/nofps.npz: missing key 'fps'");
}

// The checks of a file, for an observation made in memory (what the Python module builds).
TEST(Observation, ValidateGivesAFilesMessages) {
  EXPECT_NO_THROW(ValidateObservation(Simple(3), "x"));
  Observation single = Simple(3);
  single.joints = single.joints.to(torch::kFloat32);  // read as it is; PrepareObservation copies it
  EXPECT_NO_THROW(ValidateObservation(single, "x"));
  EXPECT_TRUE(PrepareObservation(single, "x").joints.allclose(PrepareObservation(Simple(3), "x").joints));
  Observation o = Simple(3);
  o.joints = torch::zeros({3, 24, 3}, kF64);
  EXPECT_EQ(ErrorOf([&] { ValidateObservation(o, "in"); }), "in: joints must be [N,22,3], got [3, 24, 3]");
  o.joints = torch::zeros({3, 22, 3}, torch::kInt64);
  EXPECT_EQ(ErrorOf([&] { ValidateObservation(o, "in"); }), "in: joints must be float32 or float64, got Long");
  o = Simple(3);
  o.mask = torch::ones({3, 21}, torch::kBool);
  EXPECT_EQ(ErrorOf([&] { ValidateObservation(o, "in"); }), "in: mask must be [3,22], got [3, 21]");
  o.mask = torch::Tensor();
  EXPECT_EQ(ErrorOf([&] { ValidateObservation(o, "in"); }), "in: mask must be [3,22], got none");
  o = Simple(3);
  o.fps = std::nan("");
  EXPECT_EQ(ErrorOf([&] { ValidateObservation(o, "in"); }), "in: frame rate must be > 0, got nan");
  o = Simple(3);
  o.joints[1][2][0] = 2000.0;
  EXPECT_NE(ErrorOf([&] { ValidateObservation(o, "in"); }).find("in: 'joints' has a coordinate of 2000 m at frame 1"),
            std::string::npos);
  o = Simple(3);
  o.betas = torch::full({4}, 11.0, kF64);
  EXPECT_NE(ErrorOf([&] { ValidateObservation(o, "in"); }).find("in: 'betas'"), std::string::npos);
}

}  // namespace
}  // namespace mdvae
