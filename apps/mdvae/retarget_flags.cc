#include "retarget_flags.h"

#include "common/error.h"
#include "common_flags.h"

DEFINE_double(unit_scale, 0.0, "Metres per BVH length unit (0: guess from the take)");
DEFINE_string(up_axis, "", "Up axis of the BVH: x, y or z, optionally signed (default: guess)");
DEFINE_int32(max_frames, 0, "Import only the first N frames of a take (0: all)");
DEFINE_bool(trim_jumps, true,
            "Keep only the longest run of frames without a jump (e.g. an inserted T-pose the "
            "motion leaves in one frame)");
// Solver budget (0: RealTakeFitOptions(), bodyfit/fit_targets.h).
// The "(0: ...)" defaults quote RealTakeFitOptions() (bodyfit/fit_targets.cc): keep them in step.
DEFINE_int32(fit_shape_frames, 0, "Frames (evenly spaced) the shape stage fits (0: 10)");
DEFINE_int32(fit_shape_iterations, 0, "Iteration limit of the shape stage (0: 50)");
DEFINE_int32(fit_frame_iterations, 0,
             "Iteration limit of a warm-started frame in the pose stage (0: 20)");
DEFINE_double(fit_function_tolerance, 0.0,
              "Relative cost change that stops a solve: shape stage and chunk starts (0: 3e-3), "
              "and warm-started frames (0: 1e-3)");

namespace mdvae::app {

RetargetOptions RetargetOptionsFromFlags() {
  RetargetOptions o;
  if (!FLAGS_up_axis.empty()) UpAxisToWorld(FLAGS_up_axis);  // throws for a bad axis
  o.up_axis = FLAGS_up_axis;
  if (FLAGS_unit_scale < 0.0) throw MakeError("--unit_scale", FLAGS_unit_scale, " is not positive");
  o.unit_scale = FLAGS_unit_scale;
  if (FLAGS_max_frames < 0) throw MakeError("--max_frames", FLAGS_max_frames, " is negative");
  o.max_frames = FLAGS_max_frames;
  o.trim_jumps = FLAGS_trim_jumps;
  o.joint_map_path = FLAGS_joint_map;
  o.fit = RealTakeFitOptions();
  if (FLAGS_threads > 0) o.fit.num_threads = FLAGS_threads;
  const auto positive_or_zero = [](const char* flag, double value) {
    if (!(value >= 0.0)) throw MakeError(flag, value, " is negative (0: the default)");
    return value > 0.0;
  };
  if (positive_or_zero("--fit_shape_frames", FLAGS_fit_shape_frames)) {
    o.fit.shape_frames = FLAGS_fit_shape_frames;
  }
  if (positive_or_zero("--fit_shape_iterations", FLAGS_fit_shape_iterations)) {
    o.fit.shape_max_iterations = FLAGS_fit_shape_iterations;
  }
  if (positive_or_zero("--fit_frame_iterations", FLAGS_fit_frame_iterations)) {
    o.fit.warm_frame_max_iterations = FLAGS_fit_frame_iterations;
  }
  if (positive_or_zero("--fit_function_tolerance", FLAGS_fit_function_tolerance)) {
    o.fit.frame_function_tolerance = FLAGS_fit_function_tolerance;
    o.fit.warm_frame_function_tolerance = FLAGS_fit_function_tolerance;
  }
  return o;
}

}  // namespace mdvae::app
