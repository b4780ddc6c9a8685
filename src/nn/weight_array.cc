#include "nn/weight_array.h"

#include <cstring>
#include <sstream>

#include "common/error.h"

namespace mdvae {

int64_t WeightArray::numel() const {
  if (view == nullptr) return static_cast<int64_t>(values.size());
  int64_t n = 1;
  for (const int64_t d : shape) n *= d;
  return n;
}

std::vector<float> WeightArray::ToVector() const {
  if (view == nullptr) return values;
  std::vector<float> out(static_cast<size_t>(numel()));
  if (!out.empty()) std::memcpy(out.data(), view, out.size() * sizeof(float));
  return out;
}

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
  WeightArray out;
  out.shape = a.shape;
  out.values = a.ToVector();
  const std::vector<float> add = b.ToVector();
  for (size_t i = 0; i < out.values.size(); ++i) out.values[i] += add[i];
  return out;
}

}  // namespace mdvae
