// MakeOpenBody: assembles the open body's arrays from the tube mesh — skinning
// weights blended along each tube, a ring-averaging J_regressor, shape
// directions as central differences of rebuilt meshes, and small outward
// bulges near bending joints as pose blend shapes.
#include "smpl/open_body.h"

#include <algorithm>
#include <array>

#include "common/error.h"
#include "kernels/joint_names.h"
#include "smpl/internal/open_body_parts.h"

namespace mdvae {
namespace {

using open_body::kJoints;
using open_body::TubeMesh;

double Smooth01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

void ValidateOptions(const OpenBodyOptions& o) {
  const int max_betas = open_body::NumShapeDirections();
  if (o.num_betas < 1 || o.num_betas > max_betas) {
    throw MakeError("OpenBodyOptions", "num_betas must be in 1..", max_betas, " (got ",
                    o.num_betas, ")");
  }
  if (o.ring_segments < 6 || o.ring_segments > 256) {
    throw MakeError("OpenBodyOptions", "ring_segments must be in 6..256 (got ",
                    o.ring_segments, ")");
  }
  if (!(o.ring_spacing >= 0.005 && o.ring_spacing <= 0.2)) {
    throw MakeError("OpenBodyOptions", "ring_spacing must be in 0.005..0.2 m (got ",
                    o.ring_spacing, ")");
  }
  if (o.cap_rings < 1 || o.cap_rings > 32) {
    throw MakeError("OpenBodyOptions", "cap_rings must be in 1..32 (got ", o.cap_rings, ")");
  }
  if (!(o.pose_bulge >= 0.0 && o.pose_bulge <= 0.05)) {
    throw MakeError("OpenBodyOptions", "pose_bulge must be in 0..0.05 m (got ", o.pose_bulge,
                    ")");
  }
}

// Weights along the tube's knots, then (torso only) the flanks handed to the
// hips below and to the collars above, fading smoothly.
std::array<double, kJoints> VertexWeights(const open_body::Tube& tube, double s,
                                          double lateral) {
  std::array<double, kJoints> w{};
  const auto& knots = tube.knots;
  size_t m = 0;
  while (m + 1 < knots.size() && knots[m + 1].s <= s) ++m;
  if (s <= knots.front().s || m + 1 == knots.size()) {
    const auto& k = s <= knots.front().s ? knots.front() : knots.back();
    for (const auto& [j, v] : k.weights) w[j] += v;
  } else {
    const double h = Smooth01((s - knots[m].s) / (knots[m + 1].s - knots[m].s));
    for (const auto& [j, v] : knots[m].weights) w[j] += (1.0 - h) * v;
    for (const auto& [j, v] : knots[m + 1].weights) w[j] += h * v;
  }
  if (tube.torso) {
    const bool left = lateral > 0;
    const double q = std::abs(lateral);
    const double to_hip = 0.5 * Smooth01((q - 0.2) / 0.8) * (1.0 - Smooth01((s - 0.8) / 1.0));
    const double to_collar = 0.5 * Smooth01((q - 0.3) / 0.7) * Smooth01((s - 4.2) / 1.3);
    for (auto [f, joint] : {std::pair<double, int>{to_hip, left ? 1 : 2},
                            std::pair<double, int>{to_collar, left ? 13 : 14}}) {
      if (f <= 0) continue;
      for (double& v : w) v *= 1.0 - f;
      w[joint] += f;
    }
  }
  return w;
}

TubeMesh BuildMesh(const open_body::BodyParams& params, const std::vector<open_body::Tube>& base,
                   const OpenBodyOptions& o) {
  std::vector<open_body::Tube> tubes = open_body::BodyTubes(params);
  for (size_t i = 0; i < tubes.size(); ++i) tubes[i].rings = base[i].rings;
  return open_body::BuildTubeMesh(tubes, o.ring_segments, o.cap_rings);
}

}  // namespace

BodyModelData MakeOpenBody(const OpenBodyOptions& options) {
  ValidateOptions(options);
  const open_body::BodyParams base = open_body::BaseParams();
  std::vector<open_body::Tube> tubes = open_body::BodyTubes(base);
  open_body::AssignRingCounts(&tubes, options.ring_spacing);
  const TubeMesh mesh = open_body::BuildTubeMesh(tubes, options.ring_segments, options.cap_rings);
  const int64_t V = static_cast<int64_t>(mesh.vertices.size());
  const int64_t F = static_cast<int64_t>(mesh.faces.size());
  const int64_t B = options.num_betas;
  const int64_t P = 9 * (kJoints - 1);
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);

  BodyModelData out;
  out.parents = SmplParents();
  out.gender = "neutral";
  out.v_template = torch::empty({V, 3}, f64);
  out.weights = torch::zeros({V, kJoints}, f64);
  out.j_regressor = torch::zeros({kJoints, V}, f64);
  out.shapedirs = torch::empty({V, 3, B}, f64);
  out.posedirs = torch::zeros({V, 3, P}, f64);
  out.faces = torch::empty({F, 3}, torch::TensorOptions().dtype(torch::kInt64));

  auto vt = out.v_template.accessor<double, 2>();
  auto wt = out.weights.accessor<double, 2>();
  for (int64_t v = 0; v < V; ++v) {
    for (int c = 0; c < 3; ++c) vt[v][c] = mesh.vertices[v][c];
    const auto w = VertexWeights(tubes[mesh.tube[v]], mesh.s[v], mesh.lateral[v]);
    for (int j = 0; j < kJoints; ++j) wt[v][j] = w[j];
  }
  auto ft = out.faces.accessor<int64_t, 2>();
  for (int64_t f = 0; f < F; ++f) {
    for (int c = 0; c < 3; ++c) ft[f][c] = mesh.faces[f][c];
  }
  auto jr = out.j_regressor.accessor<double, 2>();
  for (int j = 0; j < kJoints; ++j) {
    const auto& ring = mesh.joint_rings[j];
    if (ring.empty()) throw MakeError("open body", "joint ", j, " has no ring");
    for (int64_t v : ring) jr[j][v] = 1.0 / static_cast<double>(ring.size());
  }

  // Central differences over beta = -1..+1: joints are exactly linear in
  // beta, so J_regressor @ shapedirs is exactly each direction's joint motion.
  auto sd = out.shapedirs.accessor<double, 3>();
  for (int64_t k = 0; k < B; ++k) {
    const open_body::BodyParams delta = open_body::ShapeDirection(static_cast<int>(k), base);
    const TubeMesh plus = BuildMesh(open_body::AddScaled(base, delta, 1.0), tubes, options);
    const TubeMesh minus = BuildMesh(open_body::AddScaled(base, delta, -1.0), tubes, options);
    for (int64_t v = 0; v < V; ++v) {
      const Eigen::Vector3d d = 0.5 * (plus.vertices[v] - minus.vertices[v]);
      for (int c = 0; c < 3; ++c) sd[v][c][k] = d[c];
    }
  }

  // Bulge along the outward normal where a joint's bone meets its parent's:
  // displacement = bulge * g * n * (3 - trace R_j), linear in (R_j - I).
  auto pd = out.posedirs.accessor<double, 3>();
  for (int j = 1; j < kJoints; ++j) {
    const int64_t parent = out.parents[j];
    for (int64_t v = 0; v < V; ++v) {
      const double g = std::min(1.0, 4.0 * wt[v][j] * wt[v][parent]);
      if (g < 1e-6) continue;
      for (int d = 0; d < 3; ++d) {
        for (int c = 0; c < 3; ++c) {
          pd[v][c][(j - 1) * 9 + 4 * d] = -options.pose_bulge * g * mesh.normals[v][c];
        }
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> OpenBodyRestJoints() { return open_body::BaseParams().joints; }

const std::vector<std::string>& OpenBodyShapeNames() { return open_body::ShapeDirectionNames(); }

double SignedMeshVolume(const torch::Tensor& vertices, const torch::Tensor& faces) {
  const torch::Tensor v = vertices.to(torch::kFloat64).contiguous();
  const torch::Tensor f = faces.to(torch::kInt64).contiguous();
  auto va = v.accessor<double, 2>();
  auto fa = f.accessor<int64_t, 2>();
  double six_volume = 0;
  for (int64_t i = 0; i < f.size(0); ++i) {
    const int64_t a = fa[i][0], b = fa[i][1], c = fa[i][2];
    const Eigen::Vector3d p(va[a][0], va[a][1], va[a][2]);
    const Eigen::Vector3d q(va[b][0], va[b][1], va[b][2]);
    const Eigen::Vector3d r(va[c][0], va[c][1], va[c][2]);
    six_volume += p.dot(q.cross(r));
  }
  return six_volume / 6.0;
}

}  // namespace mdvae
