// Turns tubes into one triangle mesh. Each tube is a closed surface on its
// own (rings, shrinking cap rings, a pole at each end), so the whole mesh is
// closed: every edge is shared by exactly two faces. The topology depends
// only on the ring counts, never on the station positions, which is what lets
// shape directions be vertex differences of two builds.
#include <algorithm>
#include <cmath>

#include "smpl/internal/open_body_parts.h"

namespace mdvae::open_body {
namespace {

using Eigen::Vector3d;

struct Ring {
  Vector3d center, u, w;
  double ru, rw, s;
  double lateral_scale = 1;  // cos(phi) on cap rings: flank blends fade to the pole
  int joint;  // >= 0 only for a ring exactly at a joint station
};

// Uniform Catmull-Rom between p1 and p2 (p0, p3 the neighbours).
template <typename T>
T CatmullRom(const T& p0, const T& p1, const T& p2, const T& p3, double t) {
  return 0.5 * ((2.0 * p1) + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * (t * t) +
                (-1.0 * p0 + 3.0 * p1 - 3.0 * p2 + p3) * (t * t * t));
}

Vector3d CatmullRomTangent(const Vector3d& p0, const Vector3d& p1, const Vector3d& p2,
                           const Vector3d& p3, double t) {
  return 0.5 * ((p2 - p0) + 2.0 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t +
                3.0 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * (t * t));
}

// Radius between two stations: smooth, but never far outside their range.
double InterpolateRadius(double r0, double r1, double r2, double r3, double t) {
  const double r = CatmullRom(r0, r1, r2, r3, t);
  return std::clamp(r, 0.8 * std::min(r1, r2), 1.2 * std::max(r1, r2));
}

void SetFrame(const Vector3d& tangent, const Vector3d& ref, Ring* ring) {
  const Vector3d t = tangent.normalized();
  ring->u = (ref - ref.dot(t) * t).normalized();
  ring->w = t.cross(ring->u);
}

// The main rings of a tube, from station 0 to the last, in order along +t.
std::vector<Ring> MainRings(const Tube& tube, std::vector<Vector3d>* tangents) {
  const auto& st = tube.stations;
  const int n = static_cast<int>(st.size());
  std::vector<Ring> rings;
  for (int i = 0; i + 1 < n; ++i) {
    const Station& s1 = st[i];
    const Station& s2 = st[i + 1];
    const Vector3d p0 = i > 0 ? st[i - 1].center : Vector3d(2 * s1.center - s2.center);
    const Vector3d p3 = i + 2 < n ? st[i + 2].center : Vector3d(2 * s2.center - s1.center);
    const double u0 = i > 0 ? st[i - 1].ru : s1.ru, u3 = i + 2 < n ? st[i + 2].ru : s2.ru;
    const double w0 = i > 0 ? st[i - 1].rw : s1.rw, w3 = i + 2 < n ? st[i + 2].rw : s2.rw;
    const int count = tube.rings[i];
    const bool last = i + 2 == n;
    for (int m = 0; m <= (last ? count : count - 1); ++m) {
      const double t = static_cast<double>(m) / count;
      Ring r;
      if (m == 0 || m == count) {  // exactly at a station: centroid == centre
        const Station& at = m == 0 ? s1 : s2;
        r.center = at.center;
        r.ru = at.ru;
        r.rw = at.rw;
        r.joint = at.joint;
      } else {
        r.center = CatmullRom(p0, s1.center, s2.center, p3, t);
        r.ru = InterpolateRadius(u0, s1.ru, s2.ru, u3, t);
        r.rw = InterpolateRadius(w0, s1.rw, s2.rw, w3, t);
        r.joint = -1;
      }
      r.s = i + t;
      const Vector3d tangent = CatmullRomTangent(p0, s1.center, s2.center, p3, t);
      SetFrame(tangent, tube.ref, &r);
      tangents->push_back(tangent.normalized());
      rings.push_back(r);
    }
  }
  return rings;
}

}  // namespace

TubeMesh BuildTubeMesh(const std::vector<Tube>& tubes, int ring_segments, int cap_rings) {
  TubeMesh mesh;
  const int N = ring_segments;
  const double kPi = std::acos(-1.0);
  for (size_t ti = 0; ti < tubes.size(); ++ti) {
    const Tube& tube = tubes[ti];
    std::vector<Vector3d> tangents;
    const std::vector<Ring> main = MainRings(tube, &tangents);
    const double s_end = static_cast<double>(tube.stations.size() - 1);

    // Cap rings shrink like a quarter ellipse towards the pole.
    auto cap_ring = [&](const Ring& end, const Vector3d& dir, double length, int k, double s0,
                        double sign) {
      const double phi = 0.5 * kPi * k / (cap_rings + 1);
      Ring r = end;
      r.center = end.center + dir * (length * std::sin(phi));
      r.ru = end.ru * std::cos(phi);
      r.rw = end.rw * std::cos(phi);
      r.lateral_scale = std::cos(phi);
      r.s = s0 + sign * 0.5 * std::sin(phi);
      r.joint = -1;
      return r;
    };
    const Vector3d t0 = tangents.front(), t1 = tangents.back();
    std::vector<Ring> rings;
    for (int k = cap_rings; k >= 1; --k) {
      rings.push_back(cap_ring(main.front(), -t0, tube.cap_start, k, 0.0, -1.0));
    }
    rings.insert(rings.end(), main.begin(), main.end());
    for (int k = 1; k <= cap_rings; ++k) {
      rings.push_back(cap_ring(main.back(), t1, tube.cap_end, k, s_end, 1.0));
    }

    auto add_vertex = [&](const Vector3d& v, const Vector3d& normal, double s, double lateral) {
      mesh.vertices.push_back(v);
      mesh.normals.push_back(normal);
      mesh.tube.push_back(static_cast<int>(ti));
      mesh.s.push_back(s);
      mesh.lateral.push_back(lateral);
      return static_cast<int64_t>(mesh.vertices.size() - 1);
    };
    const int64_t pole0 =
        add_vertex(main.front().center - t0 * tube.cap_start, -t0, -0.5, 0.0);
    const int64_t first = static_cast<int64_t>(mesh.vertices.size());
    for (const Ring& r : rings) {
      std::vector<int64_t> ids;
      for (int k = 0; k < N; ++k) {
        const double a = 2.0 * kPi * k / N;
        const double c = std::cos(a), s = std::sin(a);
        const Vector3d v = r.center + r.ru * c * r.u + r.rw * s * r.w;
        const Vector3d normal = (c / r.ru * r.u + s / r.rw * r.w).normalized();
        ids.push_back(add_vertex(v, normal, r.s, s * r.lateral_scale));
      }
      if (r.joint >= 0) mesh.joint_rings[r.joint] = ids;
    }
    const int64_t pole1 =
        add_vertex(main.back().center + t1 * tube.cap_end, t1, s_end + 0.5, 0.0);

    auto at = [&](size_t ring, int k) { return first + static_cast<int64_t>(ring) * N + (k % N); };
    for (int k = 0; k < N; ++k) mesh.faces.push_back({pole0, at(0, k + 1), at(0, k)});
    for (size_t r = 0; r + 1 < rings.size(); ++r) {
      for (int k = 0; k < N; ++k) {
        mesh.faces.push_back({at(r, k), at(r, k + 1), at(r + 1, k + 1)});
        mesh.faces.push_back({at(r, k), at(r + 1, k + 1), at(r + 1, k)});
      }
    }
    const size_t last = rings.size() - 1;
    for (int k = 0; k < N; ++k) mesh.faces.push_back({pole1, at(last, k), at(last, k + 1)});
  }
  return mesh;
}

}  // namespace mdvae::open_body
