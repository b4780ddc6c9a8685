// A network weight as plain float32 numbers: what the lean inference layers
// (nn/inference_layers.h) are built from, whether the weights come from LibTorch modules
// (prior/inference_weights.h) or straight from a checkpoint's .npz (the runtime). LibTorch-free.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace mdvae {

struct WeightArray {
  std::vector<int64_t> shape;  // {} with no values: absent (e.g. a layer without bias)
  std::vector<float> values;   // C order

  bool empty() const { return values.empty() && shape.empty(); }
  int64_t dim() const { return static_cast<int64_t>(shape.size()); }
  int64_t size(int64_t d) const { return shape.at(static_cast<size_t>(d)); }
  int64_t numel() const { return static_cast<int64_t>(values.size()); }
  std::string ShapeText() const;  // "[4, 6]", as LibTorch prints sizes()
};

// Parameters and buffers by their full names (Module::named_parameters / named_buffers, the
// checkpoint's keys less "model/").
using NamedWeights = std::unordered_map<std::string, WeightArray>;
// The array called `name`; throws mdvae::Error("inference network: no tensor named 'NAME'").
const WeightArray& WeightNamed(const NamedWeights& weights, const std::string& name);

// a + b elementwise (same shape; float32 as LibTorch adds them); throws otherwise.
WeightArray SumOf(const WeightArray& a, const WeightArray& b);

}  // namespace mdvae
