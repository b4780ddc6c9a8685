// The open body: a deterministic, SMPL-format NEUTRAL body model built from
// generalized cylinders around SMPL's 24-joint skeleton. It stands in for the
// licensed SMPL model wherever a real one is not available (`mdvae make-body`
// writes it to data/body/neutral.npz). Original work of this project.
//
// Layout (as SMPL): metres, y up, facing +z, T-pose with the arms along +-x,
// subject's left = +x, soles at the lowest y. J_regressor averages a ring of
// vertices centred on each joint, so J_regressor @ (v_template + shapedirs.b)
// gives the skeleton of every shape exactly.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "smpl/body_model_data.h"

namespace mdvae {

struct OpenBodyOptions {
  int num_betas = 16;          // shape directions, 1..OpenBodyShapeNames().size()
  int ring_segments = 24;      // vertices per cross-section ring, >= 6
  double ring_spacing = 0.03;  // metres between rings along a limb, 0.005..0.2
  int cap_rings = 3;           // shrinking rings that round off each tube end, >= 1
  double pose_bulge = 0.004;   // metres of outward bulge per unit of (3 - trace R) near a joint
};

// Builds the model: v_template [V,3], shapedirs [V,3,num_betas], posedirs
// [V,3,207], j_regressor [24,V], weights [V,24], faces [F,3] int64, SMPL
// parents, gender "neutral"; all float64. Deterministic (no randomness).
// Throws mdvae::Error("OpenBodyOptions: ...") for options out of range.
BodyModelData MakeOpenBody(const OpenBodyOptions& options = {});

// The generator's rest skeleton (24 joints, SMPL order): what
// J_regressor @ v_template reproduces.
std::vector<Eigen::Vector3d> OpenBodyRestJoints();

// Names of the shape directions in beta order ("height", "leg_length", ...).
const std::vector<std::string>& OpenBodyShapeNames();

// Signed volume of a closed triangle mesh (vertices [V,3], faces [F,3]);
// positive when the faces are oriented outward.
double SignedMeshVolume(const torch::Tensor& vertices, const torch::Tensor& faces);

}  // namespace mdvae
