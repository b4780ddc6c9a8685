// The noise protocols' settings from the corrupt_* flags (defined in corrupt_command.cc), for
// every command that makes noisy clips the way `mdvae corrupt` does (corrupt, study).
#pragma once

#include "eval/noise_protocols.h"

namespace mdvae {

// Throws mdvae::Error for a setting ValidateNoiseOptions refuses.
NoiseOptions NoiseOptionsFromFlags();

}  // namespace mdvae
