// M_beta on DVAE states as plain loops (no gradient): the 22 body joints (cm) of the body
// posed by each state's trans, root and body 6D blocks (Gram-Schmidt, then the FK chain of
// kernels/joint_chain_fk.h), in float64. denoise/state_joints.h is the tensor form (and the
// differentiable one); the runtime calls this directly. LibTorch-free.
#pragma once

#include <cstdint>

#include "kernels/analytic_joint_ik.h"
#include "kernels/rest_joints.h"

namespace mdvae {

// basis: the body's first 22 joints; x [n*D] states; betas [rows*k] (rows >= 1 dividing n:
// frame f uses row f / (n / rows); k = 0: the mean shape), as the body's dtype holds them
// (rounded by the caller) -> out [n*66] cm. `run` as AnalyticJointIkFrames'.
void StateJointFrames(const RestJointBasis& basis, const double* x, int64_t n, const double* betas, int64_t rows,
                      int64_t k, double* out, const FrameRangeRunner& run = {});

}  // namespace mdvae
