// Flags shared by the BVH-importing commands (import-bvh, build-dataset) and
// the RetargetOptions they make.
#pragma once

#include <gflags/gflags.h>

#include "fitting/bvh_retargeter.h"

DECLARE_double(unit_scale);  // metres per BVH unit (0: guessed)
DECLARE_string(up_axis);     // x, y or z, optionally signed ("": guessed)
DECLARE_int32(max_frames);   // fit only the first N frames (0: all)

namespace mdvae::app {

// RetargetOptions from --unit_scale, --up_axis, --max_frames, --joint_map and
// --threads. Throws "--up_axis: ..." / "--unit_scale: ..." / "--max_frames: ..."
// for bad values before any work is done.
RetargetOptions RetargetOptionsFromFlags();

}  // namespace mdvae::app
