// BodyModelData: the arrays of an SMPL-family model file (SMPL, SMPL-H, or the
// project's open stand-in body), as loaded, in float64.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

struct BodyModelData {
  torch::Tensor v_template;      // [V,3] rest mesh, metres, y up, facing +z
  torch::Tensor shapedirs;       // [V,3,B] shape blend shapes
  torch::Tensor posedirs;        // [V,3,P], P = 9*(J-1), on (R_j - I) of joints 1..J-1
  torch::Tensor j_regressor;     // [J,V] dense
  torch::Tensor weights;         // [V,J] skinning weights, rows sum to 1
  std::vector<int64_t> parents;  // parents[0] = -1
  torch::Tensor faces;           // [F,3] int64
  std::string gender;            // "neutral", "male", "female" or "" when unknown

  int64_t num_vertices() const { return v_template.size(0); }
  int64_t num_joints() const { return static_cast<int64_t>(parents.size()); }
  int64_t num_betas() const { return shapedirs.size(2); }
};

// Reads a model file (.npz as distributed for SMPL/SMPL-H users; .pkl where
// supported) and validates every key's shape against the others. Throws
// mdvae::Error naming the file and the missing or inconsistent key.
BodyModelData LoadBodyModelData(const std::string& path);

// Checks every array's shape against the others (V from v_template, J from
// parents) and that parents precede their children; throws
// "<where>: key 'posedirs' has shape [...], expected [V,3,9*(J-1)=207] (V=.., J=..)".
void ValidateBodyModelData(const BodyModelData& data, const std::string& where);

// Writes the standard SMPL-format .npz keys (v_template, shapedirs, posedirs,
// J_regressor, weights, kintree_table with the 4294967295 sentinel, f, gender).
void WriteBodyModelData(const std::string& path, const BodyModelData& data);

}  // namespace mdvae
