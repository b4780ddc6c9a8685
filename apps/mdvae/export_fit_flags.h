// The export fit's flags (denoise/export_fit.h, runtime/export_fit_options.h), defined once for
// both programs that denoise: `mdvae denoise` and `mdvae-denoise` (which compiles this file too,
// so it needs only gflags and the LibTorch-free runtime).
#pragma once

#include <gflags/gflags.h>

#include "runtime/export_fit_options.h"

DECLARE_bool(export_fit);

namespace mdvae::app {

// ExportFitOptions from --export_fit and --export_fit_*; throws the one-line errors of bad values.
ExportFitOptions ExportFitOptionsFromFlags();

}  // namespace mdvae::app
