// Internals of the open stand-in body (smpl/open_body.h): the skeleton and
// girth parameters that shape directions change, the generalized-cylinder
// ("tube") description of the body, and the tube mesher. Only open_body*.cc
// and its test include this.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mdvae::open_body {

constexpr int kJoints = 24;

// Everything a shape direction may change. A shape direction is a delta of
// this struct (joints moved, factors incremented); a body is base + sum of
// beta_k * delta_k, so joint positions are exactly linear in beta.
struct BodyParams {
  std::vector<Eigen::Vector3d> joints;  // 24, SMPL order
  double scale = 1;   // multiplies every fixed offset and radius (overall size)
  double girth = 1;   // every radius
  double belly = 1;   // torso depth around the waist
  double chest = 1;   // torso lateral radius near the shoulders
  double hips = 1;    // torso lateral radius near the pelvis
  double head = 1;    // head size above the head joint
  double foot = 1;    // heel and toe offsets
  double hand = 1;    // hand radii and finger length
  double thigh = 1;   // thigh radii
  double arm = 1;     // arm radii
};

// base + t * delta (delta's factors are increments).
BodyParams AddScaled(const BodyParams& base, const BodyParams& delta, double t);
// A delta that changes nothing.
BodyParams ZeroDelta();
// The rest skeleton and unit factors.
BodyParams BaseParams();

// Number of shape directions defined, their names, and their deltas.
int NumShapeDirections();
const std::vector<std::string>& ShapeDirectionNames();
BodyParams ShapeDirection(int k, const BodyParams& base);

// One cross-section station of a tube: an ellipse around `center` with
// half-axes ru (along the frame's u, the reference direction projected off
// the tangent) and rw (along w = tangent x u). joint >= 0 marks the ring that
// J_regressor averages for that joint (its centroid is exactly the centre).
struct Station {
  Eigen::Vector3d center;
  double ru = 0, rw = 0;
  int joint = -1;
};

// Skinning weights at a station coordinate s (station i sits at s = i; caps
// extend half a unit beyond the ends); blended with a smoothstep in between.
struct WeightKnot {
  double s;
  std::vector<std::pair<int, double>> weights;  // joint -> weight, sums to 1
};

struct Tube {
  std::string name;
  std::vector<Station> stations;
  Eigen::Vector3d ref;        // never parallel to the centreline
  double cap_start = 0.02;    // length of the rounded cap before station 0
  double cap_end = 0.02;      // ... and after the last station
  std::vector<int> rings;     // rings per segment (from the base body)
  std::vector<WeightKnot> knots;
  bool torso = false;         // gets hip/collar blending on its flanks
};

// The body as tubes for given parameters (ring counts left empty).
std::vector<Tube> BodyTubes(const BodyParams& p);
// Fills Tube::rings so that rings are about `spacing` metres apart.
void AssignRingCounts(std::vector<Tube>* tubes, double spacing);

struct TubeMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;   // outward radial unit vectors
  std::vector<std::array<int64_t, 3>> faces;
  std::vector<int> tube;                  // tube index of each vertex
  std::vector<double> s;                  // station coordinate of each vertex
  std::vector<double> lateral;            // sin(angle) (x cos(phi) on caps): along w
  std::array<std::vector<int64_t>, kJoints> joint_rings;
};

// Each tube becomes one closed, outward-oriented surface: rings of
// `ring_segments` vertices, `cap_rings` shrinking rings and a pole per end.
TubeMesh BuildTubeMesh(const std::vector<Tube>& tubes, int ring_segments, int cap_rings);

}  // namespace mdvae::open_body
