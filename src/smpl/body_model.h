// BodyModel: the SMPL-family forward function (shape blend shapes, pose blend
// shapes, joint regression, forward kinematics, linear blend skinning) as a
// batched, differentiable LibTorch computation.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "smpl/body_model_data.h"

namespace mdvae {

class BodyModel {
 public:
  // Validates `data` (ValidateBodyModelData) and converts it to `dtype`
  // (float32 for speed, float64 for gradient checks).
  explicit BodyModel(const BodyModelData& data, torch::Dtype dtype = torch::kFloat32);
  // LoadBodyModelData(path) + the constructor; errors name `path`.
  static BodyModel Load(const std::string& path, torch::Dtype dtype = torch::kFloat32);

  int64_t num_joints() const { return static_cast<int64_t>(parents_.size()); }
  int64_t num_betas() const { return num_betas_; }
  int64_t num_vertices() const { return num_vertices_; }
  const std::vector<int64_t>& parents() const { return parents_; }
  torch::Dtype dtype() const { return dtype_; }
  const torch::Tensor& faces() const { return faces_; }  // [F,3] int64
  const std::string& gender() const { return gender_; }

  struct Output {
    torch::Tensor vertices;  // [B,V,3], undefined when with_vertices = false
    torch::Tensor joints;    // [B,J,3] posed joint locations (SMPL convention)
  };

  // pose: [B,J,3] (or [B,3J]) axis-angle for all J joints, root first.
  // betas: [B,K] or [K] (shared by the batch), K <= num_betas, missing
  //   components are zero; an undefined tensor means the mean shape.
  // trans: [B,3], or undefined for zero.
  // Inputs of another floating dtype are converted to dtype().
  // with_vertices = false is the joints-only path that never touches the mesh.
  Output Forward(const torch::Tensor& pose, const torch::Tensor& betas, const torch::Tensor& trans,
                 bool with_vertices = true) const;
  // rotmats: [B,J,3,3] local joint rotations.
  Output ForwardRotations(const torch::Tensor& rotmats, const torch::Tensor& betas,
                          const torch::Tensor& trans, bool with_vertices = true) const;

  // [B,J,3] = J_regressor (v_template + S b) = joint_template + joint_shapedirs . b
  torch::Tensor RestJoints(const torch::Tensor& betas) const;
  const torch::Tensor& joint_template() const { return joint_template_; }    // [J,3]
  const torch::Tensor& joint_shapedirs() const { return joint_shapedirs_; }  // [J,3,num_betas]

 private:
  // Checks betas against the batch size and returns them as [B,K] in dtype_.
  torch::Tensor PrepareBetas(const torch::Tensor& betas, int64_t batch) const;
  // World rotations [B,J,3,3] and posed joints [B,J,3] by FK, level by level.
  void Kinematics(const torch::Tensor& rotmats, const torch::Tensor& rest_joints,
                  torch::Tensor* world_rot, torch::Tensor* world_pos) const;

  std::string source_ = "body model";  // the file, for error messages
  torch::Dtype dtype_;
  int64_t num_betas_ = 0, num_vertices_ = 0;
  std::vector<int64_t> parents_;
  torch::Tensor v_template_;        // [V,3]
  torch::Tensor shapedirs_t_;       // [num_betas, V*3]
  torch::Tensor posedirs_t_;        // [9(J-1), V*3]
  torch::Tensor weights_;           // [V,J]
  torch::Tensor joint_template_;    // [J,3]
  torch::Tensor joint_shapedirs_;   // [J,3,num_betas]
  torch::Tensor joint_shapedirs_t_; // [num_betas, J*3]
  torch::Tensor faces_;
  std::string gender_;
  // Joints grouped by tree depth: level L holds joints whose parents are in
  // level L-1; parent_slot gives each one's position within level L-1.
  std::vector<torch::Tensor> level_joints_;       // int64 joint ids per level
  std::vector<torch::Tensor> level_parent_slot_;  // int64, per level >= 1
  torch::Tensor joint_from_level_order_;          // int64 [J]: inverse permutation
  torch::Tensor parent_index_;                    // int64 [J], the root points at itself
  torch::Tensor child_mask_;                      // [J,1]: 0 for the root, else 1
};

}  // namespace mdvae
