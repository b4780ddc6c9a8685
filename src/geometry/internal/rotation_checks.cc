#include "geometry/internal/rotation_checks.h"

#include <sstream>

#include "common/error.h"
#include "geometry/shape_string.h"

namespace mdvae {

void CheckLastDims(const torch::Tensor& t, std::initializer_list<int64_t> last,
                   const std::string& fn) {
  bool ok = t.defined() && t.dim() >= static_cast<int64_t>(last.size()) &&
            (t.scalar_type() == torch::kFloat32 || t.scalar_type() == torch::kFloat64);
  if (ok) {
    int64_t d = t.dim() - static_cast<int64_t>(last.size());
    for (int64_t s : last) ok = ok && t.size(d++) == s;
  }
  if (ok) return;
  std::ostringstream want;
  want << "[...";
  for (int64_t s : last) want << "," << s;
  want << "]";
  throw MakeError(fn, "expected a float32/float64 tensor of shape ", want.str(), ", got ",
                  t.defined() ? std::string(c10::toString(t.scalar_type())) + " " : "",
                  ShapeString(t));
}

}  // namespace mdvae
