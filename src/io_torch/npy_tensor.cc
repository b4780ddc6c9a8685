#include "io_torch/npy_tensor.h"

#include <cstring>

#include "common/error.h"
#include "io/npy_header.h"

namespace mdvae {
namespace {

torch::Dtype TorchDType(DType d) {
  switch (d) {
    case DType::kFloat32: return torch::kFloat;
    case DType::kFloat64: return torch::kDouble;
    case DType::kInt32: return torch::kInt;
    case DType::kInt64: return torch::kLong;
    case DType::kUInt8: return torch::kByte;
    case DType::kBool: return torch::kBool;
    default: break;
  }
  throw Error("NpyArray::ToTensor", "cannot make a tensor of a string array");
}

}  // namespace

at::Tensor NpyTensorConversion<at::Tensor>::ToTensor(const NpyArray& a) {
  const torch::Dtype dt = TorchDType(a.dtype);
  if (a.data.size() != static_cast<size_t>(a.numel()) * DTypeItemSize(a.dtype)) {
    throw MakeError("NpyArray::ToTensor", "array data has ", a.data.size(), " bytes, shape ", ShapeRepr(a.shape),
                    " needs ", a.numel() * static_cast<int64_t>(DTypeItemSize(a.dtype)));
  }
  torch::Tensor t = torch::empty(a.shape, torch::TensorOptions().dtype(dt));
  if (!a.data.empty()) std::memcpy(t.data_ptr(), a.data.data(), a.data.size());
  return t;
}

NpyArray NpyTensorConversion<at::Tensor>::FromTensor(const at::Tensor& tensor) {
  if (!tensor.defined()) throw Error("NpyArray::FromTensor", "undefined tensor");
  NpyArray a;
  switch (tensor.scalar_type()) {
    case torch::kFloat: a.dtype = DType::kFloat32; break;
    case torch::kDouble: a.dtype = DType::kFloat64; break;
    case torch::kInt: a.dtype = DType::kInt32; break;
    case torch::kLong: a.dtype = DType::kInt64; break;
    case torch::kByte: a.dtype = DType::kUInt8; break;
    case torch::kBool: a.dtype = DType::kBool; break;
    default:
      throw Error("NpyArray::FromTensor", std::string("unsupported tensor dtype ") +
                                              c10::toString(tensor.scalar_type()));
  }
  const torch::Tensor t = tensor.detach().to(torch::kCPU).contiguous();
  a.shape.assign(t.sizes().begin(), t.sizes().end());
  a.data.resize(static_cast<size_t>(t.numel()) * DTypeItemSize(a.dtype));
  if (!a.data.empty()) std::memcpy(a.data.data(), t.data_ptr(), a.data.size());
  return a;
}

at::Tensor ScalarTensor(int64_t v) { return torch::tensor(v, torch::kInt64).reshape({}); }
at::Tensor ScalarTensor(double v) { return torch::tensor(v, torch::kFloat64).reshape({}); }

int64_t NpzScalarInt(const Npz& npz, const std::string& key) {
  return static_cast<int64_t>(npz.Get(key).ScalarAsDouble(npz.path() + ": '" + key + "'"));
}

}  // namespace mdvae
