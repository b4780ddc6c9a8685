// The Python module `mdvae`: bindings of the library's public faces, nothing re-implemented.
// Every call reads its numpy inputs where they lie (numpy_tensor.h), releases the GIL while
// the C++ code runs, and turns mdvae::Error into mdvae.Error with the same one-line message.
#include <ATen/Parallel.h>
#include <c10/util/Exception.h>
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "common/blas_threads.h"
#include "common/error.h"

namespace py = pybind11;

PYBIND11_MODULE(mdvae, m) {
  m.doc() =
      "Motion-DVAE denoising of 3D joint motion (C++ library bindings).\n\n"
      "  d = mdvae.Denoiser('data/models/default')\n"
      "  out = d.denoise(joints, fps=30.0)   # joints [N,22,3] metres, z up; NaN = missing\n"
      "  out['joints'], out['poses'], out['trans'], out['betas'], out['noise_variance'], ...\n\n"
      "Bad input raises mdvae.Error with the one-line message the command-line tool prints.";
  // A RuntimeError, as mdvae::Error is a std::runtime_error: code that catches RuntimeError
  // around a C++ extension keeps working, and `except mdvae.Error` catches exactly ours.
  py::register_exception<mdvae::Error>(m, "Error", PyExc_RuntimeError);
  // A LibTorch error that gets through (a bug, not bad input): its message without the C++
  // backtrace, as the CLI prints it.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const c10::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what_without_backtrace());
    }
  });
  m.def(
      "set_threads",
      [](int threads) {
        if (threads < 1) throw mdvae::MakeError("set_threads", "threads must be >= 1, got ", threads);
        // As `mdvae --threads N`: LibTorch's intra-op pool and OpenBLAS's own, which
        // at::set_num_threads does not reach (common/blas_threads.h).
        at::set_num_threads(threads);
        mdvae::SetBlasThreads(threads);
      },
      py::arg("threads"),
      "Threads of LibTorch's pool and OpenBLAS's (as the CLI's --threads; both start at one per\n"
      "core). `mdvae denoise` runs one file's regression at 1: set_threads(1) before denoising clip\n"
      "by clip (on a busy 2-core machine the 185-frame sample took 350 ms against 435 at the\n"
      "start's). Results depend on it at float rounding only (sums in another order).");
  mdvae::python::BindDenoiser(m);
  mdvae::python::BindBodyModel(m);
  mdvae::python::BindMetrics(m);
  mdvae::python::BindStreamingDenoiser(m);
}
