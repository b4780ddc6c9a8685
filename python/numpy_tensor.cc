#include "numpy_tensor.h"

#include <cstring>
#include <vector>

#include "common/error.h"

namespace mdvae::python {
namespace {

// numpy's flag: the buffer is aligned for its dtype (a view of a packed record may not be).
constexpr int kNpyAligned = py::detail::npy_api::NPY_ARRAY_ALIGNED_;

std::string DtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

py::array AsArray(const py::handle& object, const std::string& name, const std::string& where) {
  // np.asarray: a list or tuple becomes an array (the one conversion); an array is itself.
  py::array a = py::array::ensure(object);  // clears numpy's error when it fails
  if (!a) {
    const std::string type = py::str(py::type::handle_of(object).attr("__name__"));
    throw MakeError(where, name, " must be an array, got ", type);
  }
  return a;
}

bool ViewableAs(const py::array& a, const py::dtype& dtype) {
  // C order, aligned, and numpy's own idea of "the same type" (native byte order included).
  return a.dtype().equal(dtype) && (a.flags() & py::array::c_style) && (a.flags() & kNpyAligned);
}

ArrayView View(py::array a, torch::Dtype dtype) {
  const std::vector<int64_t> shape(a.shape(), a.shape() + a.ndim());
  // from_blob does not own the buffer; ArrayView keeps `a`, which does.
  torch::Tensor t = torch::from_blob(const_cast<void*>(a.data()), shape, torch::TensorOptions().dtype(dtype));
  return {std::move(a), std::move(t)};
}

bool IsRealKind(char kind) { return kind == 'f' || kind == 'i' || kind == 'u'; }

}  // namespace

ArrayView RealArray(const py::handle& object, const std::string& name, const std::string& where) {
  py::array a = AsArray(object, name, where);
  if (ViewableAs(a, py::dtype::of<double>())) return View(std::move(a), torch::kFloat64);
  if (ViewableAs(a, py::dtype::of<float>())) return View(std::move(a), torch::kFloat32);
  if (!IsRealKind(a.dtype().kind())) {
    throw MakeError(where, name, " must be an array of float32 or float64 numbers, got ", DtypeName(a));
  }
  // Integers, float16, another byte order, a strided view: one converted copy.
  py::array converted = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!converted) throw MakeError(where, name, " could not be converted to float64 (", DtypeName(a), ")");
  return View(std::move(converted), torch::kFloat64);
}

ArrayView MaskArray(const py::handle& object, const std::string& name, const std::string& where) {
  py::array a = AsArray(object, name, where);
  if (ViewableAs(a, py::dtype::of<bool>())) return View(std::move(a), torch::kBool);
  if (!IsRealKind(a.dtype().kind())) {
    throw MakeError(where, name, " must be an array of bool or numbers, got ", DtypeName(a));
  }
  py::array nonzero = py::module_::import("numpy").attr("not_equal")(a, 0);
  nonzero = py::array::ensure(py::module_::import("numpy").attr("ascontiguousarray")(nonzero));
  return View(std::move(nonzero), torch::kBool);
}

py::array ToNumpy(const torch::Tensor& t) {
  torch::Tensor c;
  py::dtype dtype;
  if (t.is_floating_point()) {
    c = t.to(torch::kFloat64).contiguous();
    dtype = py::dtype::of<double>();
  } else if (t.scalar_type() == torch::kBool) {
    c = t.contiguous();
    dtype = py::dtype::of<bool>();
  } else {
    c = t.to(torch::kInt64).contiguous();
    dtype = py::dtype::of<int64_t>();
  }
  const std::vector<py::ssize_t> shape(c.sizes().begin(), c.sizes().end());
  py::array out(dtype, shape);
  if (c.numel() > 0) std::memcpy(out.mutable_data(), c.data_ptr(), c.numel() * c.element_size());
  return out;
}

}  // namespace mdvae::python
