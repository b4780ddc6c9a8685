// The parts of the Python module `mdvae`, each adding its names to it (module.cc puts them
// together): the denoiser, the body model, the evaluation metrics and live denoising.
#pragma once

#include <pybind11/pybind11.h>

namespace mdvae::python {

void BindDenoiser(pybind11::module_& m);  // mdvae.Denoiser (denoiser_binding.cc)
void BindBodyModel(pybind11::module_& m);  // mdvae.BodyModel (body_model_binding.cc)
void BindMetrics(pybind11::module_& m);    // mdvae.mpjpe_mm, ... (metrics_binding.cc)
void BindStreamingDenoiser(pybind11::module_& m);  // mdvae.StreamingDenoiser (streaming_binding.cc)

}  // namespace mdvae::python
