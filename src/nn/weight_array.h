// A network weight as plain float32 numbers: what the lean inference layers
// (nn/inference_layers.h) are built from, whether the weights come from LibTorch modules
// (prior/inference_weights.h) or straight from a checkpoint's .npz (the runtime). LibTorch-free.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace mdvae {

// Either owns its numbers (`values`) or views numbers another object owns (`view`, kept alive
// by `keep`): the runtime views a model's stored float32 arrays where they lie in the mapped
// checkpoint, so that a fresh process does not copy (and fault in) the weights' megabytes
// (docs/denoising.md "Runtime"). A view may be unaligned (a zip entry's data starts anywhere):
// it is read with memcpy or by BLAS, never through a float pointer of this library's own.
struct WeightArray {
  std::vector<int64_t> shape;  // {} with no values: absent (e.g. a layer without bias)
  std::vector<float> values;   // C order, when owned
  const float* view = nullptr;  // C order, when viewed (values then empty)
  std::shared_ptr<const void> keep;  // what holds the viewed numbers

  bool empty() const { return values.empty() && view == nullptr && shape.empty(); }
  int64_t dim() const { return static_cast<int64_t>(shape.size()); }
  int64_t size(int64_t d) const { return shape.at(static_cast<size_t>(d)); }
  int64_t numel() const;
  const float* data() const { return view != nullptr ? view : values.data(); }
  // The numbers as an owned vector (copied with memcpy: safe for an unaligned view).
  std::vector<float> ToVector() const;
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
