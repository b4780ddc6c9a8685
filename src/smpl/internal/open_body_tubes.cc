// The open body as generalized cylinders: a torso, a neck+head, and per side
// a leg, a foot, an arm and a hand. Stations are placed relative to the
// joints (so a shape direction that moves a joint carries its flesh), with
// fixed offsets and radii multiplied by the girth factors.
#include <algorithm>
#include <cmath>

#include "kernels/joint_names.h"
#include "smpl/internal/open_body_parts.h"

namespace mdvae::open_body {
namespace {

using Eigen::Vector3d;

using namespace smpl_joint;  // kPelvis, kLHip, ... (kernels/joint_names.h)

Vector3d Lerp(const Vector3d& a, const Vector3d& b, double t) { return a + t * (b - a); }

WeightKnot Knot(double s, int joint) { return {s, {{joint, 1.0}}}; }
WeightKnot Knot2(double s, int a, double wa, int b) { return {s, {{a, wa}, {b, 1.0 - wa}}}; }

Tube Torso(const BodyParams& p) {
  const auto& J = p.joints;
  const double s = p.scale, g = p.scale * p.girth;
  Tube t;
  t.name = "torso";
  t.torso = true;
  t.ref = Vector3d::UnitZ();
  // ru: front-back half-depth, rw: half-width.
  t.stations = {
      {J[kPelvis] + s * Vector3d(0, -0.105, -0.005), 0.085 * g, 0.120 * g * p.hips},
      {J[kPelvis], 0.105 * g, 0.160 * g * p.hips, kPelvis},
      {J[kSpine1], 0.095 * g * p.belly, 0.140 * g, kSpine1},
      {J[kSpine2], 0.100 * g * (0.5 + 0.5 * p.belly), 0.145 * g, kSpine2},
      {J[kSpine3], 0.105 * g, 0.155 * g * (0.5 + 0.5 * p.chest), kSpine3},
      {J[kNeck] + s * Vector3d(0, -0.055, 0.015), 0.090 * g, 0.150 * g * p.chest},
      {J[kNeck] + s * Vector3d(0, -0.005, 0.0), 0.065 * g, 0.095 * g * p.chest}};
  t.cap_start = 0.035 * s;
  t.cap_end = 0.03 * s;
  // Blends span about a segment: the spine2-spine3 segment holds only 3 rings.
  t.knots = {Knot(1.4, kPelvis), Knot(2.4, kSpine1), Knot(3.35, kSpine2), Knot(4.5, kSpine3),
             Knot(5.3, kSpine3), Knot2(6.5, kSpine3, 0.6, kNeck)};
  return t;
}

Tube NeckHead(const BodyParams& p) {
  const auto& J = p.joints;
  const double s = p.scale, g = p.scale * p.girth, h = p.scale * p.head;
  Tube t;
  t.name = "neck_head";
  t.ref = Vector3d::UnitZ();
  t.stations = {{J[kNeck] + s * Vector3d(0, -0.07, 0), 0.050 * g, 0.055 * g},
                {J[kNeck], 0.052 * g, 0.058 * g, kNeck},
                {J[kHead], 0.070 * g, 0.065 * g, kHead},
                {J[kHead] + h * Vector3d(0, 0.080, -0.015), 0.105 * h, 0.080 * h},
                {J[kHead] + h * Vector3d(0, 0.145, -0.020), 0.075 * h, 0.060 * h}};
  t.cap_start = 0.02 * s;
  t.cap_end = 0.045 * h;
  t.knots = {Knot2(0, kSpine3, 0.6, kNeck), Knot(0.8, kNeck), Knot(1.3, kNeck),
             Knot(2.7, kHead)};
  return t;
}

// side = +1 for the left (+x) limbs, -1 for the right; j0 is the left index.
int Side(int left_joint, double side) { return side > 0 ? left_joint : left_joint + 1; }

Tube Leg(const BodyParams& p, double side) {
  const auto& J = p.joints;
  const int hip = Side(kLHip, side), knee = Side(kLKnee, side), ankle = Side(kLAnkle, side);
  const double s = p.scale, g = p.scale * p.girth, th = g * p.thigh;
  Tube t;
  t.name = side > 0 ? "left_leg" : "right_leg";
  t.ref = Vector3d::UnitZ();
  t.stations = {{J[hip] + s * Vector3d(0, 0.08, -0.005), 0.080 * th, 0.075 * th},
                {J[hip], 0.088 * th, 0.083 * th, hip},
                {Lerp(J[hip], J[knee], 0.45), 0.075 * th, 0.070 * th},
                {Lerp(J[hip], J[knee], 0.85), 0.058 * g, 0.055 * g},
                {J[knee], 0.055 * g, 0.052 * g, knee},
                {Lerp(J[knee], J[ankle], 0.3), 0.060 * g, 0.052 * g},
                {Lerp(J[knee], J[ankle], 0.8), 0.038 * g, 0.034 * g},
                {J[ankle], 0.036 * g, 0.034 * g, ankle}};
  t.cap_start = 0.03 * s;
  t.cap_end = 0.05 * s;
  t.knots = {Knot2(0, kPelvis, 0.5, hip), Knot(1.0, hip), Knot(3.2, hip), Knot(4.6, knee),
             Knot(6.0, knee), Knot(7.5, ankle)};
  return t;
}

Tube Foot(const BodyParams& p, double side) {
  const auto& J = p.joints;
  const int ankle = Side(kLAnkle, side), foot = Side(kLFoot, side);
  const double s = p.scale, g = p.scale * p.girth, f = p.scale * p.foot;
  const Vector3d& a = J[ankle];
  const Vector3d& b = J[foot];
  // The sole is flat at foot.y - 0.03 s: each station's centre sits its
  // half-height above it.
  const double sole = b.y() - 0.030 * s;
  auto on_sole = [&](Vector3d c, double half_height) {
    c.y() = sole + half_height;
    return c;
  };
  Tube t;
  t.name = side > 0 ? "left_foot" : "right_foot";
  t.ref = Vector3d::UnitY();
  // ru: half-height, rw: half-width.
  t.stations = {
      {on_sole(a + f * Vector3d(0, 0, -0.045), 0.036 * g), 0.036 * g, 0.032 * g},
      {on_sole(Lerp(a, b, 0.2), 0.052 * g), 0.052 * g, 0.040 * g},
      {on_sole(Lerp(a, b, 0.6), 0.042 * g), 0.042 * g, 0.045 * g},
      {b, 0.030 * s, 0.048 * g, foot},
      {on_sole(b + f * Vector3d(side * 0.004, 0, 0.045), 0.022 * g), 0.022 * g, 0.042 * g}};
  t.cap_start = 0.025 * f;
  t.cap_end = 0.025 * f;
  t.knots = {Knot(2.0, ankle), Knot(3.4, foot)};
  return t;
}

Tube Arm(const BodyParams& p, double side) {
  const auto& J = p.joints;
  const int collar = Side(kLCollar, side), shoulder = Side(kLShoulder, side),
            elbow = Side(kLElbow, side), wrist = Side(kLWrist, side);
  const double s = p.scale, g = p.scale * p.girth * p.arm;
  Tube t;
  t.name = side > 0 ? "left_arm" : "right_arm";
  t.ref = Vector3d::UnitY();
  // ru: half-height, rw: half-depth.
  t.stations = {{J[collar], 0.050 * g, 0.050 * g, collar},
                {J[shoulder], 0.052 * g, 0.052 * g, shoulder},
                {Lerp(J[shoulder], J[elbow], 0.35), 0.045 * g, 0.045 * g},
                {J[elbow], 0.036 * g, 0.038 * g, elbow},
                {Lerp(J[elbow], J[wrist], 0.3), 0.038 * g, 0.040 * g},
                {J[wrist], 0.022 * g, 0.030 * g, wrist}};
  t.cap_start = 0.03 * s;
  t.cap_end = 0.015 * s;
  t.knots = {Knot2(0, kSpine3, 0.3, collar), Knot(0.2, collar), Knot(1.6, shoulder),
             Knot(2.4, shoulder), Knot(3.6, elbow), Knot(4.6, elbow), Knot(5.4, wrist)};
  return t;
}

Tube Hand(const BodyParams& p, double side) {
  const auto& J = p.joints;
  const int wrist = Side(kLWrist, side), hand = Side(kLHand, side);
  const double g = p.scale * p.girth * p.hand, h = p.scale * p.hand;
  Tube t;
  t.name = side > 0 ? "left_hand" : "right_hand";
  t.ref = Vector3d::UnitY();
  t.stations = {{J[wrist], 0.020 * g, 0.030 * g},
                {J[hand], 0.016 * g, 0.045 * g, hand},
                {J[hand] + h * Vector3d(side * 0.050, 0, 0), 0.012 * g, 0.042 * g},
                {J[hand] + h * Vector3d(side * 0.090, -0.005, 0), 0.009 * g, 0.032 * g}};
  t.cap_start = 0.01 * h;
  t.cap_end = 0.015 * h;
  t.knots = {Knot(0.3, wrist), Knot(1.4, hand)};
  return t;
}

}  // namespace

std::vector<Tube> BodyTubes(const BodyParams& p) {
  std::vector<Tube> tubes = {Torso(p), NeckHead(p)};
  for (double side : {1.0, -1.0}) {
    tubes.push_back(Leg(p, side));
    tubes.push_back(Foot(p, side));
    tubes.push_back(Arm(p, side));
    tubes.push_back(Hand(p, side));
  }
  return tubes;
}

void AssignRingCounts(std::vector<Tube>* tubes, double spacing) {
  for (Tube& t : *tubes) {
    t.rings.clear();
    for (size_t i = 0; i + 1 < t.stations.size(); ++i) {
      const double len = (t.stations[i + 1].center - t.stations[i].center).norm();
      // At least 3 rings per segment so that weight blends span several rings.
      t.rings.push_back(std::max(3, static_cast<int>(std::lround(len / spacing))));
    }
  }
}

}  // namespace mdvae::open_body
