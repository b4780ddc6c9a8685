#include "export_fit_flags.h"

#include <cmath>

#include "common/error.h"

DEFINE_bool(export_fit, true,
            "denoise: write body parameters fitted to the fused joints (poses/trans, --bvh, --rig); false: the "
            "decoder's parameters as they are (for comparisons)");
DEFINE_bool(export_fit_variance_weights, false,
            "denoise --export_fit: weight each joint of the fit by the inverse of its noise variance");
DEFINE_bool(export_fit_betas_from_joints, true,
            "denoise --export_fit: re-estimate the betas from the fused joints' bone lengths (false: keep the "
            "betas estimated from the noisy observation)");
DEFINE_int32(export_fit_iterations, 1,
             "denoise --export_fit: maximum Levenberg-Marquardt iterations per frame (per clip with a smoothness "
             "term: pass 2 or more there)");
DEFINE_int32(export_fit_chord_steps, 2,
             "denoise --export_fit: after each iteration, up to this many steps reusing its factorisation (frame by "
             "frame)");
DEFINE_double(export_fit_pose_sigma, 0.5,
              "denoise --export_fit: radians; the pull of each rotation toward the decoded one (0: none)");
DEFINE_int32(export_fit_smoothing_sweeps, 0,
             "denoise --export_fit: with --export_fit_rotation_accel_sigma alone, Gauss-Seidel sweeps frame by frame "
             "instead of the clip solve (0: the clip solve)");
DEFINE_double(export_fit_twist_step_limit_deg, 60.0,
              "denoise --export_fit: degrees; where a joint with one child (or that child) turns by more from one "
              "frame to the next, the twist joint positions leave free is re-split between the two so that neither "
              "spins (0: off)");
DEFINE_double(export_fit_rotation_accel_sigma, 0.0,
              "denoise --export_fit: rad/s^2; smoothness of the rotations' accelerations (0: none; 45 smooths)");
DEFINE_double(export_fit_translation_accel_sigma, 0.0,
              "denoise --export_fit: m/s^2; smoothness of the translation's acceleration (0: none; 4.5 smooths)");

namespace mdvae::app {

ExportFitOptions ExportFitOptionsFromFlags() {
  if (FLAGS_export_fit_iterations < 0) {
    throw MakeError("--export_fit_iterations", "must be >= 0, got ", FLAGS_export_fit_iterations);
  }
  ExportFitOptions o;
  o.enabled = FLAGS_export_fit;
  o.noise_variance_weights = FLAGS_export_fit_variance_weights;
  o.betas_from_fused_joints = FLAGS_export_fit_betas_from_joints;
  o.fit.solver.max_num_iterations = FLAGS_export_fit_iterations;
  o.fit.frame_chord_steps = FLAGS_export_fit_chord_steps;
  o.fit.pose_sigma_rad = FLAGS_export_fit_pose_sigma;
  o.fit.frame_smoothing_sweeps = FLAGS_export_fit_smoothing_sweeps;
  o.fit.twist_step_limit_rad = FLAGS_export_fit_twist_step_limit_deg * M_PI / 180.0;
  o.fit.rotation_acceleration_sigma = FLAGS_export_fit_rotation_accel_sigma;
  o.fit.translation_acceleration_sigma = FLAGS_export_fit_translation_accel_sigma;
  if (o.enabled) o.Validate("--export_fit");
  return o;
}

}  // namespace mdvae::app
