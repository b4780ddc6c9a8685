#include "eval/internal/finite_points.h"

#include <limits>
#include <sstream>

#include "common/error.h"
#include "geometry/shape_string.h"
#include "kernels/joint_names.h"

namespace mdvae {

torch::Tensor FinitePoints(const torch::Tensor& points) {
  return torch::isfinite(points).all(-1);
}

void CheckSamePointShape(const torch::Tensor& a, const torch::Tensor& b, const std::string& where) {
  if (!a.defined() || !b.defined()) throw Error(where, "undefined point set");
  if (a.dim() != 3 || a.size(2) != 3 || b.dim() != 3 || b.size(2) != 3) {
    throw MakeError(where, "expected [N,P,3] point sets, got ", ShapeString(a), " and ",
                    ShapeString(b));
  }
  if (a.size(0) != b.size(0)) {
    throw MakeError(where, "frame counts differ: ", a.size(0), " vs ", b.size(0));
  }
  if (a.size(1) != b.size(1)) {
    throw MakeError(where, "point counts differ: ", a.size(1), " vs ", b.size(1));
  }
}

torch::Tensor BodyJoints(const torch::Tensor& joints, const std::string& where) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(1) < kNumBodyJoints || joints.size(2) != 3) {
    throw MakeError(where, "expected joints [N,J>=", kNumBodyJoints, ",3], got ", ShapeString(joints));
  }
  return joints.narrow(1, 0, kNumBodyJoints);
}

double MaskedMean(const torch::Tensor& values, const torch::Tensor& valid) {
  const int64_t count = valid.sum().item<int64_t>();
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  return values.masked_select(valid).to(torch::kFloat64).sum().item<double>() /
         static_cast<double>(count);
}

}  // namespace mdvae
