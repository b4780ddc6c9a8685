#include "nn/weight_array.h"

#include <sstream>

#include "common/error.h"

namespace mdvae {

std::string WeightArray::ShapeText() const {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << "]";
  return s.str();
}

const WeightArray& WeightNamed(const NamedWeights& weights, const std::string& name) {
  const auto it = weights.find(name);
  if (it == weights.end()) throw MakeError("inference network", "no tensor named '", name, "'");
  return it->second;
}

WeightArray SumOf(const WeightArray& a, const WeightArray& b) {
  if (a.shape != b.shape) throw MakeError("inference network", "cannot add ", a.ShapeText(), " and ", b.ShapeText());
  WeightArray out = a;
  for (size_t i = 0; i < out.values.size(); ++i) out.values[i] += b.values[i];
  return out;
}

}  // namespace mdvae
