#include "retarget_flags.h"

#include "common/error.h"
#include "common_flags.h"

DEFINE_double(unit_scale, 0.0, "Metres per BVH length unit (0: guess from the take)");
DEFINE_string(up_axis, "", "Up axis of the BVH: x, y or z, optionally signed (default: guess)");
DEFINE_int32(max_frames, 0, "Import only the first N frames of a take (0: all)");
// Solver budget: real takes never fit exactly, so the costs stall long before
// Ceres' default tolerances; these stop within a fraction of a millimetre.
DEFINE_int32(fit_shape_frames, 20, "Frames (evenly spaced) the shape stage fits");
DEFINE_int32(fit_shape_iterations, 30, "Iteration limit of the shape stage");
DEFINE_int32(fit_frame_iterations, 5, "Iteration limit of a warm-started frame in the pose stage");
DEFINE_double(fit_function_tolerance, 1e-6, "Relative cost change that stops a frame's fit");

namespace mdvae::app {

RetargetOptions RetargetOptionsFromFlags() {
  RetargetOptions o;
  if (!FLAGS_up_axis.empty()) UpAxisToWorld(FLAGS_up_axis);  // throws for a bad axis
  o.up_axis = FLAGS_up_axis;
  if (FLAGS_unit_scale < 0.0) throw MakeError("--unit_scale", FLAGS_unit_scale, " is not positive");
  o.unit_scale = FLAGS_unit_scale;
  if (FLAGS_max_frames < 0) throw MakeError("--max_frames", FLAGS_max_frames, " is negative");
  o.max_frames = FLAGS_max_frames;
  o.joint_map_path = FLAGS_joint_map;
  if (FLAGS_threads > 0) o.fit.num_threads = FLAGS_threads;
  if (FLAGS_fit_shape_frames < 1) throw MakeError("--fit_shape_frames", FLAGS_fit_shape_frames, " is not positive");
  if (FLAGS_fit_shape_iterations < 1) {
    throw MakeError("--fit_shape_iterations", FLAGS_fit_shape_iterations, " is not positive");
  }
  if (FLAGS_fit_frame_iterations < 1) {
    throw MakeError("--fit_frame_iterations", FLAGS_fit_frame_iterations, " is not positive");
  }
  if (!(FLAGS_fit_function_tolerance > 0.0)) {
    throw MakeError("--fit_function_tolerance", FLAGS_fit_function_tolerance, " is not positive");
  }
  o.fit.shape_frames = FLAGS_fit_shape_frames;
  o.fit.shape_max_iterations = FLAGS_fit_shape_iterations;
  o.fit.warm_frame_max_iterations = FLAGS_fit_frame_iterations;
  o.fit.frame_function_tolerance = FLAGS_fit_function_tolerance;
  return o;
}

}  // namespace mdvae::app
