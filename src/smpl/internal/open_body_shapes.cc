// The open body's rest skeleton and its shape directions. Every direction is
// a change of the skeleton (bones lengthened, joints moved, subtrees carried
// along) plus girth factors; the mesh is rebuilt from the changed parameters,
// so vertices follow their bones and J_regressor follows the joints.
#include <algorithm>
#include <functional>

#include "common/error.h"
#include "kernels/joint_names.h"
#include "smpl/internal/open_body_parts.h"

namespace mdvae::open_body {
namespace {

using Eigen::Vector3d;

using namespace smpl_joint;  // kPelvis, kLHip, ... (kernels/joint_names.h)

// True if `j` is `root` or below it in SMPL's tree.
bool InSubtree(int j, int root) {
  const auto& parents = SmplParents();
  for (int k = j; k >= 0; k = static_cast<int>(parents[k])) {
    if (k == root) return true;
  }
  return false;
}

// Moves `root` and everything below it by `offset`.
void MoveSubtree(BodyParams* d, int root, const Vector3d& offset) {
  for (int j = 0; j < kJoints; ++j) {
    if (InSubtree(j, root)) d->joints[j] += offset;
  }
}

// Lengthens the bone parent(child) -> child by `fraction`, carrying the subtree.
void ScaleBone(BodyParams* d, const BodyParams& base, int child, double fraction) {
  const int parent = static_cast<int>(SmplParents()[child]);
  MoveSubtree(d, child, fraction * (base.joints[child] - base.joints[parent]));
}

// The same bone operation on both sides (left joint index, right = left + 1).
void ScaleBonePair(BodyParams* d, const BodyParams& base, int left, double fraction) {
  ScaleBone(d, base, left, fraction);
  ScaleBone(d, base, left + 1, fraction);
}

void ShiftPairLaterally(BodyParams* d, int left, double metres, bool subtree) {
  if (subtree) {
    MoveSubtree(d, left, Vector3d(metres, 0, 0));
    MoveSubtree(d, left + 1, Vector3d(-metres, 0, 0));
  } else {
    d->joints[left] += Vector3d(metres, 0, 0);
    d->joints[left + 1] += Vector3d(-metres, 0, 0);
  }
}

struct Direction {
  std::string name;
  std::function<void(BodyParams*, const BodyParams&)> apply;
};

// Magnitudes are per unit beta; |beta| = 2 is meant as a plausible extreme.
const std::vector<Direction>& Directions() {
  static const std::vector<Direction> dirs = {
      {"height",  // uniform 4% scale about the pelvis
       [](BodyParams* d, const BodyParams& b) {
         for (int j = 0; j < kJoints; ++j) d->joints[j] = 0.04 * (b.joints[j] - b.joints[kPelvis]);
         d->scale = 0.04;
       }},
      {"leg_length",
       [](BodyParams* d, const BodyParams& b) {
         ScaleBonePair(d, b, kLKnee, 0.05);
         ScaleBonePair(d, b, kLAnkle, 0.05);
       }},
      {"torso_length",
       [](BodyParams* d, const BodyParams& b) {
         for (int j : {kSpine1, kSpine2, kSpine3, kNeck}) ScaleBone(d, b, j, 0.06);
       }},
      {"arm_length",
       [](BodyParams* d, const BodyParams& b) {
         for (int j : {kLElbow, kLWrist, kLHand}) ScaleBonePair(d, b, j, 0.05);
       }},
      {"shoulder_width",
       [](BodyParams* d, const BodyParams&) {
         ShiftPairLaterally(d, kLCollar, 0.006, true);
         ShiftPairLaterally(d, kLShoulder, 0.012, true);
         d->chest = 0.06;
       }},
      {"hip_width",
       [](BodyParams* d, const BodyParams&) {
         ShiftPairLaterally(d, kLHip, 0.008, true);
         d->hips = 0.07;
       }},
      {"girth", [](BodyParams* d, const BodyParams&) { d->girth = 0.08; }},
      {"upper_vs_lower_arm",
       [](BodyParams* d, const BodyParams& b) {
         ScaleBonePair(d, b, kLElbow, 0.05);
         ScaleBonePair(d, b, kLWrist, -0.05);
       }},
      {"thigh_vs_shin",
       [](BodyParams* d, const BodyParams& b) {
         ScaleBonePair(d, b, kLKnee, 0.05);
         ScaleBonePair(d, b, kLAnkle, -0.05);
       }},
      {"neck_length", [](BodyParams* d, const BodyParams& b) { ScaleBone(d, b, kHead, 0.2); }},
      {"head_size", [](BodyParams* d, const BodyParams&) { d->head = 0.07; }},
      {"foot_length",
       [](BodyParams* d, const BodyParams& b) {
         ScaleBonePair(d, b, kLFoot, 0.08);
         d->foot = 0.08;
       }},
      {"waist_height",  // spine1 alone moves up: pelvis-spine1 vs spine1-spine2
       [](BodyParams* d, const BodyParams& b) {
         d->joints[kSpine1] += 0.1 * (b.joints[kSpine2] - b.joints[kSpine1]);
       }},
      {"neck_base_height", [](BodyParams* d, const BodyParams& b) { ScaleBone(d, b, kNeck, 0.08); }},
      {"chest_height",  // spine2 alone moves up: spine1-spine2 vs spine2-spine3
       [](BodyParams* d, const BodyParams& b) {
         d->joints[kSpine2] += 0.012 * (b.joints[kSpine3] - b.joints[kSpine1]).normalized();
       }},
      {"collar_length",  // collars alone move out: spine3-collar vs collar-shoulder
       [](BodyParams* d, const BodyParams&) { ShiftPairLaterally(d, kLCollar, 0.01, false); }},
      {"hand_size",
       [](BodyParams* d, const BodyParams& b) {
         ScaleBonePair(d, b, kLHand, 0.08);
         d->hand = 0.08;
       }},
      {"belly", [](BodyParams* d, const BodyParams&) { d->belly = 0.12; }},
      {"thigh_girth", [](BodyParams* d, const BodyParams&) { d->thigh = 0.1; }},
      {"arm_girth", [](BodyParams* d, const BodyParams&) { d->arm = 0.1; }},
  };
  return dirs;
}

}  // namespace

BodyParams AddScaled(const BodyParams& base, const BodyParams& delta, double t) {
  BodyParams out = base;
  for (int j = 0; j < kJoints; ++j) out.joints[j] += t * delta.joints[j];
  out.scale += t * delta.scale;
  out.girth += t * delta.girth;
  out.belly += t * delta.belly;
  out.chest += t * delta.chest;
  out.hips += t * delta.hips;
  out.head += t * delta.head;
  out.foot += t * delta.foot;
  out.hand += t * delta.hand;
  out.thigh += t * delta.thigh;
  out.arm += t * delta.arm;
  return out;
}

BodyParams ZeroDelta() {
  BodyParams d;
  d.joints.assign(kJoints, Vector3d::Zero());
  d.scale = d.girth = d.belly = d.chest = d.hips = d.head = d.foot = d.hand = d.thigh =
      d.arm = 0;
  return d;
}

BodyParams BaseParams() {
  // Left joints (subject's left = +x); right joints mirror them. Values sit
  // close to SMPL's neutral template: y up, facing +z, soles at y = -1.16.
  const std::vector<std::pair<int, Vector3d>> left = {
      {kLHip, {0.068, -0.315, 0.020}},       {kLKnee, {0.100, -0.690, 0.012}},
      {kLAnkle, {0.088, -1.085, -0.025}},    {kLFoot, {0.115, -1.130, 0.100}},
      {kLCollar, {0.075, 0.190, -0.005}},    {kLShoulder, {0.172, 0.212, -0.012}},
      {kLElbow, {0.425, 0.190, -0.025}},     {kLWrist, {0.675, 0.195, -0.025}},
      {kLHand, {0.760, 0.188, -0.035}}};
  BodyParams p;
  p.joints.assign(kJoints, Vector3d::Zero());
  p.joints[kPelvis] = {0.0, -0.225, 0.020};
  p.joints[kSpine1] = {0.0, -0.110, 0.005};
  p.joints[kSpine2] = {0.0, 0.020, 0.010};
  p.joints[kSpine3] = {0.0, 0.075, 0.030};
  p.joints[kNeck] = {0.0, 0.285, -0.010};
  p.joints[kHead] = {0.0, 0.355, 0.040};
  for (const auto& [j, v] : left) {
    p.joints[j] = v;
    p.joints[j + 1] = Vector3d(-v.x(), v.y(), v.z());
  }
  return p;
}

int NumShapeDirections() { return static_cast<int>(Directions().size()); }

const std::vector<std::string>& ShapeDirectionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& d : Directions()) n.push_back(d.name);
    return n;
  }();
  return names;
}

BodyParams ShapeDirection(int k, const BodyParams& base) {
  if (k < 0 || k >= NumShapeDirections()) {
    throw MakeError("open body", "no shape direction ", k);
  }
  BodyParams d = ZeroDelta();
  Directions()[k].apply(&d, base);
  return d;
}

}  // namespace mdvae::open_body
