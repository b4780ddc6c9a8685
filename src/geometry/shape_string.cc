#include "geometry/shape_string.h"

#include <sstream>

namespace mdvae {

std::string ShapeString(const torch::Tensor& t) {
  if (!t.defined()) return "undefined";
  std::ostringstream out;
  out << "[";
  for (int64_t i = 0; i < t.dim(); ++i) out << (i ? ", " : "") << t.size(i);
  out << "]";
  return out.str();
}

}  // namespace mdvae
