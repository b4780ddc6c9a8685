// numpy .npy arrays: parse, serialise (numpy 1.24's exact v1.0 bytes), read as plain
// numbers, and convert to and from LibTorch tensors. This header includes no LibTorch header
// (io/ is a LibTorch-free module, read by the runtime too): the tensor conversions are
// templates on the tensor type, defined for at::Tensor (= torch::Tensor) by
// io_torch/npy_tensor.h, which every file that calls them includes.
// Reads '<f4' '<f8' '<i4' '<i8' '|u1' '|b1' (and big-endian numerics, byte-
// swapped), C or Fortran order (transposed to C order), '<U{n}' / '|S{n}'
// and pickled-str object arrays of one element into `text`.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace at {
class Tensor;  // LibTorch's tensor, declared only (see NpyTensorConversion)
}  // namespace at

namespace mdvae {

// Conversions between NpyArray and a tensor type: static Tensor ToTensor(const NpyArray&)
// and static NpyArray FromTensor(const Tensor&). Declared here, defined for at::Tensor by
// io_torch/npy_tensor.h; calling a conversion without that header is a compile error
// ("incomplete type"), never a link error.
template <typename Tensor>
struct NpyTensorConversion;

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
  // Numeric dtypes to a tensor (copies); needs io_torch/npy_tensor.h.
  template <typename Tensor = at::Tensor>
  Tensor ToTensor() const {
    return NpyTensorConversion<Tensor>::ToTensor(*this);
  }
  template <typename Tensor>
  static NpyArray FromTensor(const Tensor& t) {
    return NpyTensorConversion<Tensor>::FromTensor(t);
  }
  static NpyArray FromString(const std::string& s);  // writes '<U{n}' 0-d like numpy
  double ScalarAsDouble(const std::string& where) const;  // 0-d or 1-element numeric
  // Every element of a numeric array as double / float (bools 0 or 1), C order. Throws
  // "<where>: expected a number, found the string '...'" for a text array.
  std::vector<double> ToDoubles(const std::string& where) const;
  std::vector<float> ToFloats(const std::string& where) const;
  // Arrays of numbers (no LibTorch): shape and C-order values.
  static NpyArray FromDoubles(std::vector<int64_t> shape, const std::vector<double>& values);
  static NpyArray FromFloats(std::vector<int64_t> shape, const std::vector<float>& values);
  static NpyArray FromBytes(DType dtype, std::vector<int64_t> shape, const void* data);  // numeric dtype
};

// `where` names the source in error messages ("<path>" or "<path>: key 'k'").
NpyArray ParseNpy(std::string_view bytes, const std::string& where);
std::string SerializeNpy(const NpyArray& a);  // exact numpy v1.0 header bytes
NpyArray ReadNpy(const std::string& path);
void WriteNpy(const std::string& path, const NpyArray& a);  // atomic

}  // namespace mdvae
