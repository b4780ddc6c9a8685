#include "smpl/body_model_data.h"

#include <gtest/gtest.h>

#include <functional>

#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "smpl/body_model.h"
#include "kernels/joint_names.h"
#include "test_support.h"
#include "toy_models.h"

namespace mdvae {
namespace {

using testing::RandomModel;
using testing::TwoBoneModel;

torch::Tensor Kintree(std::vector<int64_t> v) {
  return torch::tensor(v, torch::kLong).reshape({2, -1});
}

void ExpectSameData(const BodyModelData& a, const BodyModelData& b) {
  EXPECT_TRUE(torch::equal(a.v_template, b.v_template));
  EXPECT_TRUE(torch::equal(a.shapedirs, b.shapedirs));
  EXPECT_TRUE(torch::equal(a.posedirs, b.posedirs));
  EXPECT_TRUE(torch::equal(a.j_regressor, b.j_regressor));
  EXPECT_TRUE(torch::equal(a.weights, b.weights));
  EXPECT_TRUE(torch::equal(a.faces, b.faces));
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.gender, b.gender);
}

// The keys of TwoBoneModel() as an SMPL .npz would hold them.
Npz ToyNpz() {
  const BodyModelData d = TwoBoneModel();
  Npz npz;
  npz.Set("v_template", d.v_template);
  npz.Set("shapedirs", d.shapedirs);
  npz.Set("posedirs", d.posedirs);
  npz.Set("J_regressor", d.j_regressor);
  npz.Set("weights", d.weights);
  npz.Set("kintree_table", Kintree({4294967295LL, 0, 1, 0, 1, 2}));
  npz.Set("f", d.faces.to(torch::kInt));
  return npz;
}

std::string WriteToy(const Npz& npz, const std::string& name) {
  const std::string path = mdvae::testing::TempDir() + "/" + name;
  WriteNpz(path, npz);
  return path;
}

std::string LoadError(const std::string& path) {
  try {
    LoadBodyModelData(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BodyModelData, WriteLoadRoundTrip) {
  const std::string path = mdvae::testing::TempDir() + "/toy.npz";
  WriteBodyModelData(path, TwoBoneModel());
  ExpectSameData(LoadBodyModelData(path), TwoBoneModel());
  // The file itself follows SMPL: int64 kintree_table with the uint32 sentinel.
  const Npz npz = ReadNpz(path);
  const torch::Tensor kin = npz.Tensor("kintree_table");
  EXPECT_EQ(kin.scalar_type(), torch::kLong);
  EXPECT_TRUE(torch::equal(kin, Kintree({4294967295LL, 0, 1, 0, 1, 2})));
  EXPECT_EQ(npz.Get("gender").text, "neutral");
  // And a model loaded from it computes.
  const BodyModel model = BodyModel::Load(path, torch::kFloat64);
  EXPECT_EQ(model.num_joints(), 3);
  EXPECT_EQ(model.num_betas(), 2);
  EXPECT_EQ(model.num_vertices(), 5);
  EXPECT_EQ(model.gender(), "neutral");
}

TEST(BodyModelData, SmplAndSmplhSizedTreesRoundTrip) {
  std::vector<int64_t> smplh = SmplParents();
  smplh.resize(22);
  for (int hand = 0; hand < 2; ++hand) {  // 5 fingers x 3 joints on each wrist
    for (int finger = 0; finger < 5; ++finger) {
      for (int k = 0; k < 3; ++k) {
        const int64_t self = static_cast<int64_t>(smplh.size());
        smplh.push_back(k == 0 ? 20 + hand : self - 1);
      }
    }
  }
  ASSERT_EQ(smplh.size(), 52u);
  for (const auto& parents : {SmplParents(), smplh}) {
    const BodyModelData d = RandomModel(parents, 7, 16, 21);
    const std::string path = mdvae::testing::TempDir() + "/m.npz";
    WriteBodyModelData(path, d);
    ExpectSameData(LoadBodyModelData(path), d);
  }
}

TEST(BodyModelData, AcceptsOtherSentinelsAndDtypes) {
  Npz npz = ToyNpz();
  npz.Set("kintree_table", torch::tensor({-1, 0, 1, 0, 1, 2}, torch::kInt).reshape({2, 3}));
  npz.Set("J_regressor", TwoBoneModel().j_regressor.to(torch::kFloat32));
  BodyModelData d = LoadBodyModelData(WriteToy(npz, "int32.npz"));
  EXPECT_EQ(d.parents, (std::vector<int64_t>{-1, 0, 1}));
  EXPECT_EQ(d.j_regressor.scalar_type(), torch::kFloat64);
  EXPECT_EQ(d.gender, "");
  // float32 cannot hold 4294967295 (it becomes 4294967296).
  npz.Set("kintree_table",
          torch::tensor({4294967295.0, 0.0, 1.0, 0.0, 1.0, 2.0}, torch::kFloat32).reshape({2, 3}));
  npz.Set("gender", NpyArray::FromString("female"));
  d = LoadBodyModelData(WriteToy(npz, "float.npz"));
  EXPECT_EQ(d.parents, (std::vector<int64_t>{-1, 0, 1}));
  EXPECT_EQ(d.gender, "female");
  EXPECT_EQ(d.faces.scalar_type(), torch::kLong);
}

TEST(BodyModelData, ErrorsNameTheFileAndKey) {
  {
    Npz npz;
    for (const std::string& key : ToyNpz().Keys()) {
      if (key != "posedirs") npz.Set(key, ToyNpz().Get(key));
    }
    const std::string path = WriteToy(npz, "missing.npz");
    EXPECT_EQ(LoadError(path),
              path + ": missing key 'posedirs' (not an SMPL-family body model?)");
  }
  struct Case {
    std::string key;
    torch::Tensor value;
    std::string expected;
  };
    const std::vector<Case> cases = {
      {"posedirs", torch::zeros({5, 3, 17}, kF64),
       "key 'posedirs' has shape [5, 3, 17], expected [V,3,9*(J-1)=18] (V=5, J=3)"},
      {"shapedirs", torch::zeros({5, 2}, kF64),
       "key 'shapedirs' has shape [5, 2], expected [V,3,B] (V=5, J=3)"},
      {"J_regressor", torch::zeros({5, 3}, kF64),
       "key 'J_regressor' has shape [5, 3], expected [J,V] (V=5, J=3)"},
      {"weights", torch::zeros({5, 4}, kF64),
       "key 'weights' has shape [5, 4], expected [V,J] (V=5, J=3)"},
      {"v_template", torch::zeros({5, 2}, kF64),
       "key 'v_template' has shape [5, 2], expected [V,3] with V > 0"},
      {"kintree_table", torch::zeros({3, 3}, torch::kLong),
       "key 'kintree_table' has shape [3, 3], expected [2,J]"},
      {"kintree_table", Kintree({4294967295LL, 0, 3, 0, 1, 2}),
       "key 'kintree_table' gives joint 2 the parent 3; every parent must be a joint that "
       "precedes its child"},
      {"kintree_table", Kintree({1, 0, 1, 0, 1, 2}),
       "key 'kintree_table' gives the root joint 0 the parent 1, expected the sentinel "
       "4294967295 (or -1)"},
      {"f", torch::tensor({0, 1, 5}, torch::kInt).reshape({1, 3}),
       "key 'f' has vertex index 5 outside [0, 5)"},
      {"f", torch::zeros({2, 4}, torch::kInt), "key 'f' has shape [2, 4], expected [F,3]"},
  };
  int n = 0;
  for (const Case& c : cases) {
    Npz npz = ToyNpz();
    npz.Set(c.key, c.value);
    const std::string path = WriteToy(npz, "bad" + std::to_string(n++) + ".npz");
    EXPECT_EQ(LoadError(path), path + ": " + c.expected);
  }
  Npz text = ToyNpz();
  text.Set("weights", NpyArray::FromString("oops"));
  const std::string path = WriteToy(text, "text.npz");
  EXPECT_EQ(LoadError(path), path + ": key 'weights' is text, expected a numeric array");
  EXPECT_EQ(LoadError("model.pkl"),
            "model.pkl: the pickled SMPL format is not read directly; convert it once to .npz "
            "(see README, \"Body models\")");
}

TEST(BodyModelData, WriteRefusesInconsistentData) {
  BodyModelData d = TwoBoneModel();
  d.weights = d.weights.narrow(1, 0, 2);
  const std::string path = mdvae::testing::TempDir() + "/bad.npz";
  try {
    WriteBodyModelData(path, d);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": key 'weights' has shape [5, 2], expected [V,J] (V=5, J=3)");
  }
}

}  // namespace
}  // namespace mdvae
