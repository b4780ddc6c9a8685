// `mdvae demo`: the main job until the shipped denoiser exists. Reads a BVH
// take, runs its forward kinematics, poses the body model, prints a summary
// and writes the joints to an .npz.
#include <filesystem>
#include <iostream>

#include "bvh/bvh.h"
#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "io_torch/npy_tensor.h"
#include "smpl/body_model.h"
#include "smpl/default_body.h"
#include "smpl/open_body.h"

DEFINE_string(demo_take, "", "BVH take for `mdvae demo` (default: the first take in data/mocap/)");

namespace mdvae::app {
namespace {

std::string DefaultTake() {
  const std::filesystem::path dir = std::filesystem::path(MDVAE_SOURCE_DIR) / "data" / "mocap";
  std::vector<std::string> takes;
  if (std::filesystem::is_directory(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".bvh") takes.push_back(entry.path().string());
    }
  }
  if (takes.empty()) throw Error(dir.string(), "no .bvh take found (pass --demo_take)");
  std::sort(takes.begin(), takes.end());
  return takes.front();
}

}  // namespace

MDVAE_COMMAND(demo, "demo", "[--demo_take TAKE.bvh] [-o OUT.npz] [--body BODY.npz]",
              "Main job: body model + BVH take -> FK summary and joints .npz") {
  // Body: the user's, or the open stand-in (generated on first use).
  std::string body_path = FLAGS_body.empty() ? DefaultBodyPath() : FLAGS_body;
  if (FLAGS_body.empty() && !std::filesystem::exists(body_path)) {
    std::filesystem::create_directories(std::filesystem::path(body_path).parent_path());
    WriteBodyModelData(body_path, MakeOpenBody());
    std::cout << "wrote the open stand-in body to " << body_path << "\n";
  }
  const BodyModel body = BodyModel::Load(body_path);
  const auto rest = body.Forward(torch::zeros({1, body.num_joints(), 3}), torch::zeros({1, body.num_betas()}),
                                 torch::zeros({1, 3}));
  const auto verts = rest.vertices[0];
  const double height = (verts.select(1, 1).max() - verts.select(1, 1).min()).item<double>();
  std::cout << "body " << body_path << ": " << body.num_vertices() << " vertices, " << body.num_joints()
            << " joints, " << body.num_betas() << " shape directions, rest height " << height << " m\n";

  const std::string take_path = FLAGS_demo_take.empty() ? DefaultTake() : FLAGS_demo_take;
  const BvhClip clip = ReadBvh(take_path);
  const auto positions = BvhForwardKinematics(clip);
  const int64_t frames = clip.num_frames();
  const int64_t joints = static_cast<int64_t>(clip.joints.size());
  torch::Tensor out = torch::empty({frames, joints, 3}, torch::kFloat64);
  auto acc = out.accessor<double, 3>();
  for (int64_t f = 0; f < frames; ++f) {
    for (int64_t j = 0; j < joints; ++j) {
      for (int d = 0; d < 3; ++d) acc[f][j][d] = positions[f](d, j);
    }
  }
  const auto lo = std::get<0>(out.reshape({-1, 3}).min(0));
  const auto hi = std::get<0>(out.reshape({-1, 3}).max(0));
  std::cout << "take " << take_path << ": " << joints << " joints (incl. end sites), " << frames
            << " frames at " << clip.fps() << " fps (" << frames / clip.fps() << " s)\n"
            << "  joint positions span x [" << lo[0].item<double>() << ", " << hi[0].item<double>()
            << "], y [" << lo[1].item<double>() << ", " << hi[1].item<double>() << "], z ["
            << lo[2].item<double>() << ", " << hi[2].item<double>() << "] (file units)\n";

  const std::string out_path =
      FLAGS_o.empty() ? std::string(MDVAE_SOURCE_DIR) + "/build/demo_joints.npz" : FLAGS_o;
  CheckNotAnInput(out_path, {take_path, body_path});
  Npz npz;
  npz.Set("joints", out);
  npz.Set("fps", torch::tensor(clip.fps(), torch::kFloat64));
  WriteNpz(out_path, npz);
  std::cout << "wrote " << out_path << " (joints " << frames << "x" << joints << "x3)\n";
  return 0;
}

}  // namespace mdvae::app
