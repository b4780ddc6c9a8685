// numpy arrays in, numpy arrays out, for the bindings. Inputs are read where they lie: a
// float32/float64 C-contiguous array becomes a tensor over its own buffer (no copy); any other
// real or integer array is converted once (to float64). Outputs are fresh numpy arrays that own
// their memory (one copy of each result tensor), so no array handed to Python points into a
// tensor, or into another array, that may go away.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <torch/torch.h>

#include <string>

namespace mdvae::python {

namespace py = pybind11;

// A tensor over the buffer of `array`, which owns that buffer: keep the view no longer than the
// array (the binding holds both for the length of one call). The tensor is never written to.
struct ArrayView {
  py::array array;       // the caller's array, or its one converted copy
  torch::Tensor tensor;  // a view of array's buffer
};

// Any array-like of real or integer numbers (a list too). float32/float64 C-contiguous arrays
// of native byte order are viewed as they are, anything else converted once to float64. Throws
// mdvae::Error("<where>: <name> must be an array of float32 or float64 numbers, got <dtype>")
// for bool, complex, string or object arrays. Call with the GIL held.
ArrayView RealArray(const py::handle& object, const std::string& name, const std::string& where);

// A mask: a bool C-contiguous array is viewed as it is; any other real or integer array
// becomes (value != 0) once. Throws as RealArray for other dtypes. Call with the GIL held.
ArrayView MaskArray(const py::handle& object, const std::string& name, const std::string& where);

// A numpy array holding a copy of `t`: float64 for any floating tensor, bool for bool, int64
// for integers. Call with the GIL held.
py::array ToNumpy(const torch::Tensor& t);

}  // namespace mdvae::python
