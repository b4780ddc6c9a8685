// `mdvae make-body [-o DIR]`: writes the open SMPL-format neutral body
// (smpl/open_body.h) to DIR/neutral.npz, by default data/body/ in the source
// tree, and prints what it wrote.
#include <cstdio>
#include <filesystem>
#include <string>

#include "command.h"
#include "common/error.h"
#include "common_flags.h"
#include "smpl/body_model_data.h"
#include "smpl/open_body.h"

DEFINE_int32(make_body_betas, 16, "make-body: number of shape directions to write");

MDVAE_COMMAND(make_body, "make-body", "[-o DIR]",
              "Write the open SMPL-format neutral stand-in body to DIR/neutral.npz") {
  if (!args.empty()) throw mdvae::Error("mdvae make-body", "takes no arguments (use -o DIR)");
  const std::string dir =
      FLAGS_o.empty() ? std::string(MDVAE_SOURCE_DIR) + "/data/body" : FLAGS_o;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw mdvae::Error(dir, "cannot create folder (" + ec.message() + ")");
  const std::string path = (std::filesystem::path(dir) / "neutral.npz").string();

  mdvae::OpenBodyOptions options;
  options.num_betas = FLAGS_make_body_betas;
  const mdvae::BodyModelData body = mdvae::MakeOpenBody(options);
  mdvae::WriteBodyModelData(path, body);

  const torch::Tensor y = body.v_template.select(1, 1);
  std::printf("wrote %s\n", path.c_str());
  std::printf("vertices: %lld, faces: %lld, joints: %lld, betas: %lld\n",
              static_cast<long long>(body.num_vertices()),
              static_cast<long long>(body.faces.size(0)),
              static_cast<long long>(body.num_joints()),
              static_cast<long long>(body.num_betas()));
  std::printf("height: %.3f m, volume: %.4f m^3\n", (y.max() - y.min()).item<double>(),
              mdvae::SignedMeshVolume(body.v_template, body.faces));
  return 0;
}
