// Viewer clips from the project's files (view/clip_from_files.h): an observation gives its noisy
// joints and its ground truth (the default reference), a denoise output its noise variance, a
// take without joints its forward kinematics, and --mesh the skinned body of the ground truth.
#include "view/clip_from_files.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "io/npz.h"
#include "io_torch/npy_tensor.h"
#include "smpl/body_model.h"
#include "smpl/default_body.h"
#include "test_support.h"
#include "view/viewer_tensors.h"

namespace mdvae::testing {
namespace {

const std::string kClipSample = "data/samples/dataset-1_bye_active_001_estimator.npz";
const std::string kClipOutput = "tests/fixtures/denoise_outputs/dataset-1_bye_active_001_estimator.regression.npz";

std::vector<float> ClipFloats(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

TEST(ViewerClipFromFiles, ObservationAndOutputWithTheGroundTruthAsReference) {
  const Npz obs = ReadNpz(SourceDir() + "/" + kClipSample);
  const Npz out = ReadNpz(SourceDir() + "/" + kClipOutput);
  ViewerClip clip = ViewerClipFromFiles({SourceDir() + "/" + kClipSample, SourceDir() + "/" + kClipOutput}, {});
  ASSERT_EQ(clip.sequences.size(), 3u);
  EXPECT_EQ(clip.sequences[0].label, "estimator");
  EXPECT_EQ(clip.sequences[1].label, "ground truth");
  EXPECT_EQ(clip.sequences[2].label, "estimator.regression");
  EXPECT_EQ(clip.reference, 1);
  EXPECT_EQ(clip.fps, obs.Numeric("fps").ScalarAsDouble("fps"));
  EXPECT_EQ(clip.name, "dataset-1_bye_active_001_estimator");
  // Noisy joints, hidden where the mask is 0.
  const torch::Tensor mask = obs.Tensor("mask").to(torch::kBool);
  ASSERT_GT((~mask).sum().item<int64_t>(), 0);
  torch::Tensor expected = obs.Tensor("joints").to(torch::kFloat32).clone();
  expected.index_put_({~mask}, NAN);
  const torch::Tensor noisy = torch::from_blob(clip.sequences[0].joints.data(), {185, 22, 3}, torch::kFloat32);
  EXPECT_TRUE(torch::equal(noisy.isnan(), expected.isnan()));
  EXPECT_TRUE(torch::allclose(noisy.nan_to_num(0), expected.nan_to_num(0)));
  EXPECT_EQ(clip.sequences[1].joints, ClipFloats(obs.Tensor("gt_joints")));
  EXPECT_EQ(clip.sequences[2].joints, ClipFloats(out.Tensor("joints")));
  EXPECT_EQ(clip.sequences[2].noise_variance, ClipFloats(out.Tensor("noise_variance")));
  EXPECT_TRUE(clip.sequences[0].noise_variance.empty());
  // Reference by label and by index, or none.
  ClipFromFilesOptions options;
  options.reference = "estimator.regression";
  EXPECT_EQ(ViewerClipFromFiles({SourceDir() + "/" + kClipSample, SourceDir() + "/" + kClipOutput}, options).reference,
            2);
  options.reference = "0";
  EXPECT_EQ(ViewerClipFromFiles({SourceDir() + "/" + kClipSample}, options).reference, 0);
  options.reference = "none";
  EXPECT_EQ(ViewerClipFromFiles({SourceDir() + "/" + kClipSample}, options).reference, -1);
  options.reference = "smoothed";
  EXPECT_EQ(
      ErrorOf([&] { ViewerClipFromFiles({SourceDir() + "/" + kClipSample}, options); }),
      "reference: no sequence is labelled 'smoothed' (sequences: dataset-1_bye_active_001_estimator, ground truth)");
}

// Two observations of one clip show its ground truth once.
TEST(ViewerClipFromFiles, OneGroundTruthForTwoObservationsOfAClip) {
  const ViewerClip clip = ViewerClipFromFiles(
      {SourceDir() + "/" + kClipSample, SourceDir() + "/data/samples/dataset-1_bye_active_001_joints-gaussian.npz"},
      {});
  ASSERT_EQ(clip.sequences.size(), 3u);
  EXPECT_EQ(clip.sequences[2].label, "joints-gaussian");
  EXPECT_EQ(clip.reference, 1);
}

// A take with poses and no joints is drawn by the body's forward kinematics.
TEST(ViewerClipFromFiles, TakeWithoutJointsThroughForwardKinematics) {
  const std::string path = TempDir() + "/take.npz";
  torch::manual_seed(3);
  const torch::Tensor poses = 0.3 * torch::randn({5, 72}, torch::kFloat64);
  const torch::Tensor trans = torch::randn({5, 3}, torch::kFloat64);
  const torch::Tensor betas = torch::randn({10}, torch::kFloat64);
  Npz take;
  take.Set("poses", poses);
  take.Set("trans", trans);
  take.Set("betas", betas);
  take.Set("mocap_framerate", torch::tensor(60.0, torch::kFloat64));
  WriteNpz(path, take);
  ClipFromFilesOptions options;
  options.mesh = true;
  const ViewerClip clip = ViewerClipFromFiles({path}, options);
  ASSERT_EQ(clip.sequences.size(), 1u);
  EXPECT_EQ(clip.fps, 60.0);
  EXPECT_EQ(clip.reference, -1);
  const BodyModel body = BodyModel::Load(DefaultBodyPath(), torch::kFloat64);
  torch::Tensor pose = torch::zeros({5, body.num_joints(), 3}, torch::kFloat64);
  pose.narrow(1, 0, 22).copy_(poses.narrow(1, 0, 66).reshape({5, 22, 3}));
  const torch::Tensor joints = body.Forward(pose, betas, trans, /*with_vertices=*/false).joints.narrow(1, 0, 22);
  const torch::Tensor shown =
      torch::from_blob(const_cast<float*>(clip.sequences[0].joints.data()), {5, 22, 3}, torch::kFloat32);
  EXPECT_LT(MaxAbsDiff(shown, joints), 1e-5);
  // The mesh: the body's vertices, faces and 24 joints, weights summing to 1, the take's frames.
  ASSERT_EQ(clip.meshes.size(), 1u);
  const ViewerMesh& mesh = clip.meshes[0];
  EXPECT_EQ(mesh.sequence, 0);
  EXPECT_EQ(static_cast<int64_t>(mesh.rest_vertices.size()), body.num_vertices() * 3);
  EXPECT_EQ(static_cast<int64_t>(mesh.faces.size()), body.faces().numel());
  EXPECT_EQ(mesh.parents.size(), 24u);
  EXPECT_EQ(mesh.local_rotations.size(), 5u * 24 * 4);
  for (size_t v = 0; v < mesh.skin_weights.size(); v += 4) {
    EXPECT_NEAR(mesh.skin_weights[v] + mesh.skin_weights[v + 1] + mesh.skin_weights[v + 2] + mesh.skin_weights[v + 3],
                1.0, 1e-5);
  }
  // Skinning the rest mesh with the frame's joint transforms (what the browser does) puts the
  // root at the forward kinematics' root: the rotation of joint 0 about its rest position + trans.
  const torch::Tensor rest_root = torch::tensor({mesh.rest_joints[0], mesh.rest_joints[1], mesh.rest_joints[2]});
  EXPECT_LT(MaxAbsDiff(rest_root + trans[0].to(torch::kFloat32), joints[0][0]), 1e-5);
  // Unit quaternions in (x, y, z, w) order: the root's w is cos(|aa| / 2).
  const double angle = poses[0].narrow(0, 0, 3).norm().item<double>();
  EXPECT_NEAR(mesh.local_rotations[3], std::cos(angle / 2), 1e-5);
}

// A full denoise output: its joints are shown whole (its `mask` is the input's, which its
// estimate fills), and its fitted parameters give the mesh.
TEST(ViewerClipFromFiles, DenoiseOutputKeepsItsJointsAndGivesItsBody) {
  const std::string path = TempDir() + "/output.npz";
  torch::manual_seed(4);
  const torch::Tensor joints = torch::randn({6, 22, 3}, torch::kFloat64);
  torch::Tensor mask = torch::ones({6, 22}, torch::kUInt8);
  mask.narrow(0, 0, 2).zero_();
  Npz output;
  output.Set("joints", joints);
  output.Set("mask", mask);
  output.Set("noise_variance", torch::full({6, 22}, 0.002, torch::kFloat64));
  output.Set("poses", 0.2 * torch::randn({6, 156}, torch::kFloat64));
  output.Set("trans", torch::randn({6, 3}, torch::kFloat64));
  output.Set("betas", torch::zeros({16}, torch::kFloat64));
  output.Set("mocap_framerate", torch::tensor(30.0, torch::kFloat64));
  WriteNpz(path, output);
  ClipFromFilesOptions options;
  options.mesh = true;
  const ViewerClip clip = ViewerClipFromFiles({path}, options);
  ASSERT_EQ(clip.sequences.size(), 1u);
  EXPECT_EQ(clip.sequences[0].joints, ClipFloats(joints));
  ASSERT_EQ(clip.meshes.size(), 1u);
  EXPECT_EQ(clip.meshes[0].translations, ClipFloats(output.Tensor("trans")));
  // Parameters of another frame count: refused for a mesh, not read without one.
  output.Set("poses", torch::zeros({5, 156}, torch::kFloat64));
  output.Set("trans", torch::zeros({5, 3}, torch::kFloat64));
  WriteNpz(path, output);
  EXPECT_EQ(ErrorOf([&] { ViewerClipFromFiles({path}, options); }),
            path + ": body parameters have 5 frames, the joints 6");
  EXPECT_EQ(ViewerClipFromFiles({path}, {}).sequences[0].joints, ClipFloats(joints));
}

// Sequences made in memory (a study's methods) carry their tensors' values as float32.
TEST(ViewerTensors, SequenceFromTensors) {
  torch::manual_seed(5);
  const torch::Tensor joints = torch::randn({3, 22, 3}, torch::kFloat64);
  const torch::Tensor variance = torch::rand({3, 22}, torch::kFloat64);
  const ViewerSequence s = MakeViewerSequence("method", joints, variance, "#00ff00");
  EXPECT_EQ(s.label, "method");
  EXPECT_EQ(s.color, "#00ff00");
  EXPECT_EQ(s.num_frames, 3);
  EXPECT_EQ(s.joints, ClipFloats(joints));
  EXPECT_EQ(s.noise_variance, ClipFloats(variance));
  EXPECT_TRUE(MakeViewerSequence("gt", joints).noise_variance.empty());
  EXPECT_EQ(ErrorOf([&] { MakeViewerSequence("method", joints.narrow(1, 0, 21)); }),
            "method: joints have shape [3, 21, 3], expected [N,22,3] floating point");
  EXPECT_EQ(ErrorOf([&] { MakeViewerSequence("method", joints, variance.narrow(0, 0, 2)); }),
            "method: noise_variance has shape [2, 22], expected [3,22] floating point");
}

TEST(ViewerClipFromFiles, RefusesWhatItCannotShow) {
  const std::string dir = TempDir();
  Npz nothing;
  nothing.Set("fps", torch::tensor(30.0, torch::kFloat64));
  WriteNpz(dir + "/nothing.npz", nothing);
  EXPECT_EQ(ErrorOf([&] { ViewerClipFromFiles({dir + "/nothing.npz"}, {}); }),
            dir + "/nothing.npz: holds no 'joints' [N,22,3] (nor 'poses' and 'trans') to show");
  EXPECT_EQ(ErrorOf([&] { ViewerClipFromFiles({dir + "/absent.npz"}, {}); }), dir + "/absent.npz: no such file");
  Npz wrong;
  wrong.Set("joints", torch::zeros({4, 24, 3}, torch::kFloat64));
  WriteNpz(dir + "/wrong.npz", wrong);
  EXPECT_EQ(ErrorOf([&] { ViewerClipFromFiles({dir + "/wrong.npz"}, {}); }),
            dir + "/wrong.npz: 'joints' has shape [4, 24, 3], expected [N,22,3]");
  Npz nan;
  nan.Set("joints", torch::full({4, 22, 3}, NAN, torch::kFloat64));
  WriteNpz(dir + "/nan.npz", nan);
  EXPECT_EQ(ErrorOf([&] { ViewerClipFromFiles({dir + "/nan.npz"}, {}); }),
            dir + "/nan.npz: 'joints' holds no finite value");
  Npz short_clip;
  short_clip.Set("joints", torch::zeros({4, 22, 3}, torch::kFloat64));
  WriteNpz(dir + "/short.npz", short_clip);
  const std::string message = ErrorOf([&] {
    ViewerClipFromFiles({SourceDir() + "/" + kClipSample, dir + "/short.npz"}, {});
  });
  EXPECT_EQ(message.rfind(dir + "/short.npz: 4 frames, but the reference 'ground truth'", 0), 0u) << message;
  ClipFromFilesOptions no_reference;
  no_reference.reference = "none";
  EXPECT_EQ(ViewerClipFromFiles({SourceDir() + "/" + kClipSample, dir + "/short.npz"}, no_reference).sequences.size(),
            3u);
  Npz fast = short_clip;
  fast.Set("fps", torch::tensor(60.0, torch::kFloat64));
  WriteNpz(dir + "/fast.npz", fast);
  const std::string rates = ErrorOf([&] {
    ViewerClipFromFiles({SourceDir() + "/" + kClipSample, dir + "/fast.npz"}, no_reference);
  });
  EXPECT_EQ(rates.rfind(dir + "/fast.npz: 60 fps, but ", 0), 0u) << rates;
  EXPECT_EQ(ErrorOf([&] {
              ClipFromFilesOptions mesh;
              mesh.mesh = true;
              ViewerClipFromFiles({dir + "/short.npz"}, mesh);
            }).rfind(dir + "/short.npz: no input has body parameters", 0),
            0u);
}

}  // namespace
}  // namespace mdvae::testing
