// The body model as the runtime needs it, read from an SMPL-format .npz without LibTorch: the
// joint tree and the rest joints as an affine function of the betas (J_regressor applied to
// v_template and shapedirs once, in float64, then rounded to float32 as BodyModel's default
// float32 dtype holds them, so that the IK, M_beta and the export fit see the numbers the
// LibTorch path sees). No mesh: regression denoising never poses vertices.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bodyfit/body_skeleton.h"
#include "kernels/rest_joints.h"

namespace mdvae {

struct BodyArrays {
  std::string path;
  int64_t num_joints = 0, num_betas = 0;
  std::vector<int64_t> parents;         // [J], parents[0] = -1
  std::vector<double> joint_template;   // [J*3] metres, y up (float32 values)
  std::vector<double> joint_shapedirs;  // [J*3*B] (j, axis, beta) (float32 values)

  // The first `joints` joints (kernels/rest_joints.h), rounded like a float32 BodyModel.
  // Throws "body joints: body model has J joints, need >= N".
  RestJointBasis Basis(int64_t joints) const;
  // The export fit's skeleton (bodyfit/body_skeleton.h).
  BodySkeleton Skeleton() const;
};

// The checks and messages of smpl/body_model_data.h's LoadBodyModelData ("<path>: missing
// key 'K' (not an SMPL-family body model?)", "<path>: key 'K' has shape [..], expected ...")
// for the arrays it reads (v_template, shapedirs, J_regressor, kintree_table); the mesh's
// (posedirs, weights, f) must be present but are not read.
BodyArrays ReadBodyArrays(const std::string& path);

}  // namespace mdvae
