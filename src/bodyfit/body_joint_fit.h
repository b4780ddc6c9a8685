// FitBodyToJoints: the body parameters (root orientation, the 21 body joints' rotations and
// the translation of every frame; betas fixed) whose forward kinematics best follow target
// joint positions over a whole clip. What a denoised result is exported as
// (denoise/export_fit.h): the targets are its fused joints, the warm start its decoded
// parameters. One Ceres least-squares problem over all frames (Levenberg-Marquardt, conjugate
// gradients on the normal equations), the cost (residual functors in bodyfit/internal/body_joint_fit_costs.h):
//
//   E = sum_f sum_j w_fj |p_j(theta_f, t_f) - y_fj|^2 / joint_sigma^2                  (data)
//     + sum_f sum_{j=1..21} |theta_fj - theta0_fj|^2 / pose_sigma^2                  (plausibility)
//     + sum_{f=1..N-2} |theta_{f-1} - 2 theta_f + theta_{f+1}|^2 / rotation_sigma^2
//                    + |t_{f-1} - 2 t_f + t_{f+1}|^2 / translation_sigma^2            (smoothness)
//
// Without the smoothness term (both sigmas 0, the export fit's default) the frames are solved
// one after the other, 69 parameters each, by a dense Levenberg-Marquardt
// (bodyfit/internal/frame_levenberg_marquardt.h) at a fraction of the clip solve's cost. With
// the rotation smoothness term alone, frame_smoothing_sweeps > 0 keeps that solver: Gauss-Seidel
// sweeps solve each frame again with its neighbours fixed, where the term's pull on theta_fj is
// one more quadratic, folded with the plausibility term into one toward their
// precision-weighted mean (the root's orientation and the translation are not smoothed there).
// theta axis-angle (joint 0 the world root orientation), t metres, p_j the joints of
// PoseSkeletonJoints (kernels/joint_chain_fk.h), theta0 the start: the warm start turned by
// SwingBonesOntoJoints (bodyfit/internal/bone_swing_start.h) unless swing_start is off; the
// result's free twists re-split for continuity when twist_step_limit_rad > 0. The smoothness sigmas are
// per frame^2: the options give them per s^2 and the clip's rate converts them.
#pragma once

#include <ceres/solver.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/fit_targets.h"

namespace mdvae {

// Levenberg-Marquardt with CGNR (Jacobi preconditioner, at most 10 CG steps), at most 1
// iteration (per frame, followed by frame_chord_steps; pass 2 or more for the clip solve), a
// relative cost change of 1e-4 for convergence, one thread, no logging. The frame-by-frame solve
// reads only max_num_iterations and function_tolerance (per frame).
ceres::Solver::Options DefaultBodyJointFitSolverOptions();

struct BodyJointFitOptions {
  // Passed to Ceres as is; max_num_iterations = 0 skips the solve (the result is the start).
  ceres::Solver::Options solver = DefaultBodyJointFitSolverOptions();
  double joint_sigma_m = 0.01;  // a 1-cm joint miss costs 1 (at weight 1)
  // The plausibility term: no learned pose prior is available to this module (the prior is a
  // sequence model of whole windows, not a per-frame density), so the warm start stands in
  // for it: the decoder's pose is one the prior produced. Joint positions leave each bone's
  // twist and the leaf joints' rotations (head, wrists, feet) free; this term keeps them
  // at the warm start, and it is weak enough not to pull determined rotations back.
  double pose_sigma_rad = 0.5;  // 0 = no term
  // Smoothness of the parameters' accelerations (0 = no term). Off by default: the targets
  // (fused joints) are already smooth, and on validation the term made the written motion
  // worse (docs/denoising.md, "Export fit"). 45 rad/s^2 and 4.5 m/s^2 (0.05 rad and 5 mm per
  // frame^2 at 30 Hz) is a setting that smooths.
  double rotation_acceleration_sigma = 0.0;    // rad/s^2
  double translation_acceleration_sigma = 0.0;  // m/s^2
  // Without a smoothness term: true solves frame by frame (solver.max_num_iterations and
  // function_tolerance apply per frame), false hands the whole clip to Ceres (the reference).
  bool per_frame_solver = true;
  // With a rotation smoothness term (and none on the translation): this many Gauss-Seidel
  // sweeps over the frames after the frame-by-frame solve, each frame solved again with its
  // neighbours fixed, instead of the clip solve (0). The term's pull on a frame folds into the
  // plausibility term (a quadratic toward its precision-weighted mean); it reaches joints 1..21,
  // not the root's orientation and translation, which joint positions determine.
  int frame_smoothing_sweeps = 0;
  // Frame by frame: after each iteration, up to this many steps that reuse its factorisation
  // (bodyfit/internal/frame_levenberg_marquardt.h), each about a fifth of an iteration's cost.
  int frame_chord_steps = 2;
  // Start from the warm start with every bone turned onto its target (its twist kept).
  bool swing_start = true;
  // After the solve, where a single-child joint's local rotation (or its child's) turns by more
  // than this from one frame to the next, the twist the joint positions leave free is re-split
  // between the two so that they turn least (bodyfit/internal/twist_continuity.h): the joints
  // stay where they are, the written animation stops spinning there. 0 = off. 60 degrees: the
  // ground truth's 99th percentile of a local rotation's step is about 10 degrees at 30 Hz, and on
  // validation 30 degrees removed no more flips than 60 while moving the mesh twice as far from
  // the truth's (docs/results/2026-12-18_twist_continuity.md).
  double twist_step_limit_rad = M_PI / 3;

  // Throws "<where>: ..." for non-positive sigmas or solver options Ceres refuses.
  void Validate(const std::string& where) const;
};

struct BodyJointFitSummary {
  int64_t frames = 0;
  double initial_joint_error_m = 0;  // mean |p_j - y_j| over the weighted entries, warm start
  double start_joint_error_m = 0;    // the same after the swing start
  double final_joint_error_m = 0;    // the same at the result
  double seconds = 0;                // wall time of the whole fit (set-up included)
  bool per_frame = false;            // solved frame by frame (then `solver` is empty)
  int64_t frame_iterations = 0;      // per frame: iterations summed over the frames
  int64_t frame_chord_steps = 0;     // per frame: accepted chord steps summed over the frames
  int64_t twist_resplits = 0;        // (frame, joint) twists re-split (twist_step_limit_rad)
  ceres::Solver::Summary solver;     // the clip solve, as Ceres reports it

  std::string OneLine() const;
  // Adds the fit of the next piece of the same clip (a long clip in segments): frames, times
  // and counts summed, the joint errors averaged by frames, `solver` left as it is.
  void Add(const BodyJointFitSummary& piece);
};

// targets: [N*kFitJoints*3] world metres (z up); weights: [N*kFitJoints] >= 0, or empty for
// all 1 (a non-finite target entry gets weight 0); start: [N] warm start and theta0; betas:
// [kFitBetas]; fps > 0. Returns the fitted [N] frames (pose | trans). The start's rotations
// are first unwrapped in time (each axis-angle moved by 2 pi about its axis where that brings
// it nearer the previous frame's), so that the smoothness term sees no jump of 2 pi.
// Throws mdvae::Error("body joint fit: ...") for mismatched sizes or bad options.
std::vector<FrameParams> FitBodyToJoints(const BodySkeleton& skeleton, const double* betas,
                                         const std::vector<double>& targets, const std::vector<double>& weights,
                                         const std::vector<FrameParams>& start, double fps,
                                         const BodyJointFitOptions& options, BodyJointFitSummary* summary = nullptr);

// The same sequence of axis-angles with each frame's k-th rotation (k = 0..kFitJoints-1)
// replaced by its equivalent (angle + 2 pi m, m in -1..1) nearest the previous frame's.
std::vector<FrameParams> UnwrapAxisAngles(const std::vector<FrameParams>& frames);

}  // namespace mdvae
