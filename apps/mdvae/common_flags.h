// Flags shared by several sub-commands (defined once in common_flags.cc).
// A flag used by one command only is defined in that command's file.
#pragma once

#include <gflags/gflags.h>

#include "inference_flags.h"  // the inference-setting flags (finetune, denoise, stream)

DECLARE_string(o);          // output file or folder
DECLARE_string(body);       // SMPL-family body model .npz (default data/body/neutral.npz)
DECLARE_string(joint_map);  // JSON joint map for BVH rigs
DECLARE_string(model);      // trained model folder
DECLARE_string(config);     // network config name or file
DECLARE_int32(seed);        // RNG seed
DECLARE_int32(threads);     // LibTorch + OpenBLAS threads (0: all cores)
DECLARE_bool(progress);     // progress bars on stderr
DECLARE_bool(resume);       // train, finetune: continue the output folder's checkpoint.npz
DECLARE_double(time_budget_minutes);  // train, finetune: wall-time budget of this invocation
DECLARE_string(noisy);      // noisy observations (finetune: folders; evaluate: file or folder)

namespace mdvae::app {
// FLAGS_body, or smpl/default_body.h's DefaultBodyPath(); checks it exists.
std::string BodyPathFromFlags();
// Requires FLAGS_o to be set; names the command in the error.
std::string RequireOutputFlag(const std::string& command);
}  // namespace mdvae::app
