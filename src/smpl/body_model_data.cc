#include "smpl/body_model_data.h"

#include "common/error.h"
#include "geometry/shape_string.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {
namespace {

bool HasShape(const torch::Tensor& t, const std::vector<int64_t>& shape) {
  return t.defined() && t.sizes().vec() == shape;
}

// "<where>: key 'K' has shape [..], expected <expected>"
Error ShapeError(const std::string& where, const std::string& key, const torch::Tensor& t,
                 const std::string& expected) {
  return MakeError(where, "key '", key, "' has shape ", ShapeString(t), ", expected ", expected);
}

void CheckFloating(const std::string& where, const std::string& key, const torch::Tensor& t) {
  if (!torch::isFloatingType(t.scalar_type())) {
    throw MakeError(where, "key '", key, "' must be floating point, got ",
                    c10::toString(t.scalar_type()));
  }
}

torch::Tensor NumericKey(const Npz& npz, const std::string& key, const std::string& path) {
  if (!npz.Has(key)) {
    throw MakeError(path, "missing key '", key, "' (not an SMPL-family body model?)");
  }
  const NpyArray& a = npz.Get(key);
  if (a.dtype == DType::kUnicode || a.dtype == DType::kBytes) {
    throw MakeError(path, "key '", key, "' is text, expected a numeric array");
  }
  return a.ToTensor();
}

std::string Trim(const std::string& s) {
  const char* space = " \t\r\n";
  const size_t b = s.find_first_not_of(space);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(space) - b + 1);
}

}  // namespace

void ValidateBodyModelData(const BodyModelData& d, const std::string& where) {
  if (!d.v_template.defined() || d.v_template.dim() != 2 || d.v_template.size(1) != 3 ||
      d.v_template.size(0) == 0) {
    throw ShapeError(where, "v_template", d.v_template, "[V,3] with V > 0");
  }
  CheckFloating(where, "v_template", d.v_template);
  const int64_t V = d.v_template.size(0);
  const int64_t J = static_cast<int64_t>(d.parents.size());
  if (J == 0) throw MakeError(where, "key 'kintree_table' lists no joints");
  if (d.parents[0] != -1) {
    throw MakeError(where, "key 'kintree_table' gives the root joint 0 the parent ", d.parents[0],
                    ", expected the sentinel 4294967295 (or -1)");
  }
  for (int64_t j = 1; j < J; ++j) {
    const int64_t p = d.parents[j];
    if (p < 0 || p >= j) {
      throw MakeError(where, "key 'kintree_table' gives joint ", j, " the parent ", p,
                      "; every parent must be a joint that precedes its child");
    }
  }
  const std::string vj = " (V=" + std::to_string(V) + ", J=" + std::to_string(J) + ")";
  if (!d.shapedirs.defined() || d.shapedirs.dim() != 3 || d.shapedirs.size(0) != V ||
      d.shapedirs.size(1) != 3) {
    throw ShapeError(where, "shapedirs", d.shapedirs, "[V,3,B]" + vj);
  }
  CheckFloating(where, "shapedirs", d.shapedirs);
  const int64_t P = 9 * (J - 1);
  if (!HasShape(d.posedirs, {V, 3, P})) {
    throw ShapeError(where, "posedirs", d.posedirs,
                     "[V,3,9*(J-1)=" + std::to_string(P) + "]" + vj);
  }
  CheckFloating(where, "posedirs", d.posedirs);
  if (!HasShape(d.j_regressor, {J, V})) {
    throw ShapeError(where, "J_regressor", d.j_regressor, "[J,V]" + vj);
  }
  CheckFloating(where, "J_regressor", d.j_regressor);
  if (!HasShape(d.weights, {V, J})) throw ShapeError(where, "weights", d.weights, "[V,J]" + vj);
  CheckFloating(where, "weights", d.weights);
  if (d.faces.defined() && d.faces.numel() > 0) {
    if (d.faces.dim() != 2 || d.faces.size(1) != 3) {
      throw ShapeError(where, "f", d.faces, "[F,3]");
    }
    const int64_t lo = d.faces.min().item<int64_t>(), hi = d.faces.max().item<int64_t>();
    if (lo < 0 || hi >= V) {
      throw MakeError(where, "key 'f' has vertex index ", lo < 0 ? lo : hi, " outside [0, ", V,
                      ")");
    }
  }
}

BodyModelData LoadBodyModelData(const std::string& path) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (ext == ".pkl") {
    throw MakeError(path,
                    "the pickled SMPL format is not read directly; convert it once to .npz "
                    "(see README, \"Body models\")");
  }
  const Npz npz = ReadNpz(path);
  BodyModelData d;
  const auto f64 = [&](const std::string& key) {
    return NumericKey(npz, key, path).to(torch::kFloat64).contiguous();
  };
  d.v_template = f64("v_template");
  d.shapedirs = f64("shapedirs");
  d.posedirs = f64("posedirs");
  d.j_regressor = f64("J_regressor");
  d.weights = f64("weights");

  torch::Tensor kin = NumericKey(npz, "kintree_table", path);
  if (kin.dim() != 2 || kin.size(0) != 2) {
    throw ShapeError(path, "kintree_table", kin, "[2,J]");
  }
  // Stored as int64, int32 or float by various converters; 4294967295 (uint32
  // -1; 4294967296 after a float32 round trip) or -1 marks the root.
  if (torch::isFloatingType(kin.scalar_type())) kin = kin.to(torch::kFloat64).round();
  kin = kin.to(torch::kLong).contiguous();
  const int64_t J = kin.size(1);
  const int64_t* row0 = kin.data_ptr<int64_t>();
  d.parents.resize(J);
  for (int64_t j = 0; j < J; ++j) {
    const int64_t p = row0[j];
    d.parents[j] = (j == 0 && (p < 0 || p >= 4294967295LL)) ? -1 : p;
  }

  torch::Tensor f = NumericKey(npz, "f", path);
  if (torch::isFloatingType(f.scalar_type())) f = f.round();
  d.faces = f.to(torch::kLong).contiguous();
  if (d.faces.numel() == 0) d.faces = d.faces.reshape({0, 3});

  if (npz.Has("gender")) {
    const NpyArray& g = npz.Get("gender");
    if (g.dtype == DType::kUnicode || g.dtype == DType::kBytes) d.gender = Trim(g.text);
  }
  ValidateBodyModelData(d, path);
  return d;
}

void WriteBodyModelData(const std::string& path, const BodyModelData& d) {
  ValidateBodyModelData(d, path);
  const int64_t J = d.num_joints();
  torch::Tensor kin = torch::empty({2, J}, torch::kLong);
  for (int64_t j = 0; j < J; ++j) {
    kin[0][j] = j == 0 ? int64_t{4294967295LL} : d.parents[j];
    kin[1][j] = j;
  }
  Npz npz;
  npz.Set("v_template", d.v_template.to(torch::kFloat64).contiguous());
  npz.Set("shapedirs", d.shapedirs.to(torch::kFloat64).contiguous());
  npz.Set("posedirs", d.posedirs.to(torch::kFloat64).contiguous());
  npz.Set("J_regressor", d.j_regressor.to(torch::kFloat64).contiguous());
  npz.Set("weights", d.weights.to(torch::kFloat64).contiguous());
  npz.Set("kintree_table", kin);
  const torch::Tensor faces =
      d.faces.defined() ? d.faces.to(torch::kLong).contiguous() : torch::zeros({0, 3}, torch::kLong);
  npz.Set("f", faces);
  if (!d.gender.empty()) npz.Set("gender", NpyArray::FromString(d.gender));
  WriteNpz(path, npz);
}

}  // namespace mdvae
