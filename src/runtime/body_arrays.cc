#include "runtime/body_arrays.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "io/npz_select.h"

namespace mdvae {
namespace {

std::string BodyShapeText(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

const NpyArray& NumericKey(const Npz& npz, const std::string& key, const std::string& path) {
  if (!npz.Has(key)) throw MakeError(path, "missing key '", key, "' (not an SMPL-family body model?)");
  const NpyArray& a = npz.Get(key);
  if (a.dtype == DType::kUnicode || a.dtype == DType::kBytes) {
    throw MakeError(path, "key '", key, "' is text, expected a numeric array");
  }
  return a;
}

void CheckFloating(const std::string& path, const std::string& key, const NpyArray& a) {
  if (a.dtype != DType::kFloat32 && a.dtype != DType::kFloat64) {
    throw MakeError(path, "key '", key, "' must be floating point, got ", DTypeName(a.dtype));
  }
}

void CheckShape(const std::string& path, const std::string& key, const NpyArray& a, bool ok,
                const std::string& expected) {
  if (!ok) throw MakeError(path, "key '", key, "' has shape ", BodyShapeText(a.shape), ", expected ", expected);
}

double AsFloat(double v) { return static_cast<double>(static_cast<float>(v)); }

}  // namespace

BodyArrays ReadBodyArrays(const std::string& path) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (ext == ".pkl") {
    throw MakeError(path,
                    "the pickled SMPL format is not read directly; convert it once to .npz "
                    "(see README, \"Body models\")");
  }
  // Only the arrays the rest joints need are inflated: the mesh's (posedirs alone is 30 MB of
  // the open body) are checked to be there, not read, since regression poses no mesh.
  NpzReadOptions read;
  read.wanted = [](const std::string& key) {
    return key == "v_template" || key == "shapedirs" || key == "J_regressor" || key == "kintree_table";
  };
  std::vector<std::string> mesh;
  const Npz npz = ReadNpzSelected(path, read, &mesh);
  const auto present = [&](const std::string& key) {
    return std::find(mesh.begin(), mesh.end(), key) != mesh.end();
  };
  const NpyArray& vt = NumericKey(npz, "v_template", path);
  const NpyArray& sd = NumericKey(npz, "shapedirs", path);
  for (const char* key : {"posedirs", "weights"}) {
    if (!present(key)) throw MakeError(path, "missing key '", key, "' (not an SMPL-family body model?)");
  }
  const NpyArray& jr = NumericKey(npz, "J_regressor", path);
  const NpyArray& kin = NumericKey(npz, "kintree_table", path);
  CheckShape(path, "kintree_table", kin, kin.shape.size() == 2 && kin.shape[0] == 2, "[2,J]");
  if (!present("f")) throw MakeError(path, "missing key 'f' (not an SMPL-family body model?)");
  CheckShape(path, "v_template", vt, vt.shape.size() == 2 && vt.shape[1] == 3 && vt.shape[0] > 0, "[V,3] with V > 0");
  CheckFloating(path, "v_template", vt);
  BodyArrays b;
  b.path = path;
  const int64_t V = vt.shape[0], J = kin.shape[1];
  // Stored as int64, int32 or float by various converters; 4294967295 (uint32 -1;
  // 4294967296 after a float32 round trip) or -1 marks the root.
  const std::vector<double> k = kin.ToDoubles(path + ": key 'kintree_table'");
  if (J == 0) throw MakeError(path, "key 'kintree_table' lists no joints");
  b.parents.resize(static_cast<size_t>(J));
  for (int64_t j = 0; j < J; ++j) {
    const auto p = static_cast<int64_t>(std::round(k[j]));
    b.parents[j] = (j == 0 && (p < 0 || p >= 4294967295LL)) ? -1 : p;
  }
  if (b.parents[0] != -1) {
    throw MakeError(path, "key 'kintree_table' gives the root joint 0 the parent ", b.parents[0],
                    ", expected the sentinel 4294967295 (or -1)");
  }
  for (int64_t j = 1; j < J; ++j) {
    if (b.parents[j] < 0 || b.parents[j] >= j) {
      throw MakeError(path, "key 'kintree_table' gives joint ", j, " the parent ", b.parents[j],
                      "; every parent must be a joint that precedes its child");
    }
  }
  const std::string vj = " (V=" + std::to_string(V) + ", J=" + std::to_string(J) + ")";
  CheckShape(path, "shapedirs", sd, sd.shape.size() == 3 && sd.shape[0] == V && sd.shape[1] == 3, "[V,3,B]" + vj);
  CheckFloating(path, "shapedirs", sd);
  CheckShape(path, "J_regressor", jr, jr.shape == std::vector<int64_t>{J, V}, "[J,V]" + vj);
  CheckFloating(path, "J_regressor", jr);

  // BodyModel's joint_template = J_regressor v_template and joint_shapedirs = J_regressor .
  // shapedirs, in float64, held in float32. The regressor is sparse: zero weights add nothing.
  const int64_t B = sd.shape[2];
  const std::vector<double> v = vt.ToDoubles(path), s = sd.ToDoubles(path), r = jr.ToDoubles(path);
  b.num_joints = J;
  b.num_betas = B;
  b.joint_template.assign(static_cast<size_t>(J * 3), 0.0);
  b.joint_shapedirs.assign(static_cast<size_t>(J * 3 * B), 0.0);
  for (int64_t j = 0; j < J; ++j) {
    for (int64_t u = 0; u < V; ++u) {
      const double w = r[j * V + u];
      if (w == 0.0) continue;
      for (int d = 0; d < 3; ++d) {
        b.joint_template[3 * j + d] += w * v[3 * u + d];
        for (int64_t c = 0; c < B; ++c) b.joint_shapedirs[(3 * j + d) * B + c] += w * s[(3 * u + d) * B + c];
      }
    }
  }
  for (double& x : b.joint_template) x = AsFloat(x);
  for (double& x : b.joint_shapedirs) x = AsFloat(x);
  return b;
}

RestJointBasis BodyArrays::Basis(int64_t joints) const {
  if (num_joints < joints) throw MakeError("body joints", "body model has ", num_joints, " joints, need >= ", joints);
  RestJointBasis basis;
  basis.joints = joints;
  basis.betas = num_betas;
  basis.parents.assign(parents.begin(), parents.begin() + joints);
  basis.base.assign(joint_template.begin(), joint_template.begin() + joints * 3);
  basis.directions.assign(joint_shapedirs.begin(), joint_shapedirs.begin() + joints * 3 * num_betas);
  basis.round_to_float = true;
  return basis;
}

BodySkeleton BodyArrays::Skeleton() const {
  return MakeBodySkeleton(joint_template, joint_shapedirs, num_joints, num_betas, parents);
}

}  // namespace mdvae
