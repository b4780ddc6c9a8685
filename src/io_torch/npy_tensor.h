// NpyArray <-> LibTorch tensors: the definition io/npy.h's conversions need for at::Tensor
// (= torch::Tensor). io/ itself stays LibTorch-free (the runtime reads npz files without
// LibTorch); every file that calls NpyArray::ToTensor / FromTensor, Npz::Tensor or
// Npz::Set with a tensor includes this header.
#pragma once

#include <torch/torch.h>

#include "io/npy.h"
#include "io/npz.h"

namespace mdvae {

template <>
struct NpyTensorConversion<at::Tensor> {
  // Numeric dtypes; copies. Throws mdvae::Error("NpyArray::ToTensor: ...") for a string array.
  static at::Tensor ToTensor(const NpyArray& a);
  // float32/64, int32/64, uint8, bool; copies. Throws for an undefined tensor or another dtype.
  static NpyArray FromTensor(const at::Tensor& t);
};

// 0-d tensors, the scalars of checkpoints (progress counters, losses).
at::Tensor ScalarTensor(int64_t v);  // int64
at::Tensor ScalarTensor(double v);   // float64
// npz[key] as an integer; throws mdvae::Error("<npz path>: '<key>': ...") when it is absent or
// not a numeric scalar.
int64_t NpzScalarInt(const Npz& npz, const std::string& key);

}  // namespace mdvae
