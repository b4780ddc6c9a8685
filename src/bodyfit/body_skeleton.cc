#include "bodyfit/body_skeleton.h"

#include <algorithm>
#include <string>

#include "common/error.h"

namespace mdvae {

BodySkeleton MakeBodySkeleton(const std::vector<double>& joint_template, const std::vector<double>& joint_shapedirs,
                              int64_t num_joints, int64_t num_betas, const std::vector<int64_t>& parents) {
  const std::string where = "body model";
  if (num_joints < kFitJoints || static_cast<int64_t>(joint_template.size()) != num_joints * 3) {
    throw MakeError(where, "joint template must be [J>=22,3], got ", joint_template.size(), " values for ",
                    num_joints, " joints");
  }
  if (static_cast<int64_t>(joint_shapedirs.size()) != num_joints * 3 * num_betas) {
    throw MakeError(where, "joint shapedirs must be [", num_joints, ",3,", num_betas, "], got ",
                    joint_shapedirs.size(), " values");
  }
  if (static_cast<int64_t>(parents.size()) != num_joints) {
    throw MakeError(where, "parents has ", parents.size(), " entries for ", num_joints,
                    " joints");
  }
  BodySkeleton s;
  s.model_num_betas = num_betas;
  s.parents.resize(kFitJoints);
  for (int j = 0; j < kFitJoints; ++j) {
    const int64_t p = parents[j];
    if ((j == 0 && p != -1) || (j > 0 && (p < 0 || p >= j))) {
      throw MakeError(where, "joint ", j, " has parent ", p,
                      " (joints 0..21 must form a tree rooted at 0, parents first)");
    }
    s.parents[j] = static_cast<int>(p);
  }
  const int64_t used_betas = std::min<int64_t>(kFitBetas, num_betas);
  s.joint_template.assign(kFitJoints * 3, 0.0);
  s.joint_shapedirs.assign(kFitJoints * 3 * kFitBetas, 0.0);
  for (int j = 0; j < kFitJoints; ++j) {
    for (int k = 0; k < 3; ++k) {
      s.joint_template[3 * j + k] = joint_template[3 * j + k];
      for (int64_t b = 0; b < used_betas; ++b) {
        s.joint_shapedirs[(3 * j + k) * kFitBetas + b] = joint_shapedirs[(3 * j + k) * num_betas + b];
      }
    }
  }
  return s;
}

std::vector<double> SkeletonRestJoints(const BodySkeleton& s, const double* betas) {
  std::vector<double> rest(s.joint_template);
  for (int i = 0; i < kFitJoints * 3; ++i) {
    for (int b = 0; b < kFitBetas; ++b) rest[i] += s.joint_shapedirs[i * kFitBetas + b] * betas[b];
  }
  return rest;
}

}  // namespace mdvae
