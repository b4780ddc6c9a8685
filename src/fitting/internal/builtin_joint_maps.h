// Joint maps for the rigs the project meets, chosen by joint-name overlap:
//  - "bandai": Bandai Namco Research Motion (joint_Root, Hips, Spine, ..., Toes_R);
//  - "cmu": CMU subject takes as converted here (Hips, LHipJoint, LeftHip, LeftKnee, ...);
//  - "cmu_3dsmax": cgspeed's 3dsMax-friendly CMU naming (LeftUpLeg, LeftLeg, LeftArm, ...);
//  - "cmu_daz": cgspeed's Daz-friendly CMU naming (hip, abdomen, lThigh, lShin, lShldr, ...);
//  - "smpl": the body's own skeleton (SMPL joint names, as export-bvh writes them).
// docs/joint_maps.md explains each correspondence.
#pragma once

#include <string>
#include <vector>

#include "fitting/joint_map.h"

namespace mdvae {

const std::vector<JointMap>& BuiltinJointMaps();

// The built-in map with the largest share of its BVH joints present in `bvh_names`
// (at least 80% required; ties go to the map with more joints present). Throws
// "<take_where>: no built-in joint map fits this rig (pass --joint_map MAP.json);
// unmapped BVH joints: A, B, ..." naming the take's joints that no built-in map knows.
const JointMap& SelectBuiltinJointMap(const std::vector<std::string>& bvh_names,
                                      const std::string& take_where);

// Fraction of `map`'s BVH joints present in `bvh_names` (0..1).
double JointMapOverlap(const JointMap& map, const std::vector<std::string>& bvh_names);

}  // namespace mdvae
