// numpy .npy arrays: parse, serialise (numpy 1.24's exact v1.0 bytes), and
// convert to and from LibTorch tensors.
// Reads '<f4' '<f8' '<i4' '<i8' '|u1' '|b1' (and big-endian numerics, byte-
// swapped), C or Fortran order (transposed to C order), '<U{n}' / '|S{n}'
// and pickled-str object arrays of one element into `text`.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

enum class DType { kFloat32, kFloat64, kInt32, kInt64, kUInt8, kBool, kUnicode, kBytes };

// Bytes per element of a numeric dtype (0 for kUnicode/kBytes).
size_t DTypeItemSize(DType dtype);
// The numpy descr this library writes: "<f4", "|b1", "<U" (text: no length).
std::string DTypeName(DType dtype);

struct NpyArray {
  DType dtype = DType::kFloat64;
  std::vector<int64_t> shape;   // shape {} = 0-d
  std::vector<uint8_t> data;    // little-endian, C order (Fortran files are transposed on load)
  std::string text;             // for kUnicode/kBytes (and pickled-object str) 0-d arrays, UTF-8

  int64_t numel() const;
  torch::Tensor ToTensor() const;  // numeric dtypes; copies
  static NpyArray FromTensor(const torch::Tensor& t);
  static NpyArray FromString(const std::string& s);  // writes '<U{n}' 0-d like numpy
  double ScalarAsDouble(const std::string& where) const;  // 0-d or 1-element numeric
};

// `where` names the source in error messages ("<path>" or "<path>: key 'k'").
NpyArray ParseNpy(const std::string& bytes, const std::string& where);
std::string SerializeNpy(const NpyArray& a);  // exact numpy v1.0 header bytes
NpyArray ReadNpy(const std::string& path);
void WriteNpy(const std::string& path, const NpyArray& a);  // atomic

}  // namespace mdvae
