// The objective of the per-clip latent fit as a Ceres FirstOrderFunction: all windows of a
// clip in one parameter vector, value and gradient from ONE LibTorch forward + backward pass
// through the frozen decoder, latent prior and body model (no finite differences).
//
// Parameters, window after window's blocks: x0 [W, 135] (trans | root 6D | pose 6D of each
// window's first state; its 66 joint slots are not free but M_beta of those, so the decoder
// always reads a self-consistent x0), then z [W, T, Z]. Per window (seed Eq. 5, v integrated out):
//   E = sum_{t=0..T} sum_d m_td rho(y_td - M_beta(x_t)_d)          data, x_t = x0 (t=0), mu_x(z_{1:t}, x0)
//     + sum_{t=1..T} -log N(z_t; mu_p(z_{<t}, x0), exp(logvar_p))  motion prior
// with rho the Student-t negative log-likelihood (denoise/internal/latent_fit_densities.h). E is summed over
// windows (they share no parameter; one solve keeps the work BLAS-sized).
#pragma once

#include <ceres/first_order_function.h>
#include <torch/torch.h>

#include <vector>

#include "denoise/motion_denoiser.h"
#include "prior/motion_dvae.h"

namespace mdvae {

class BodyModel;

struct LatentNoiseModel {
  double lambda = 2.0;    // Student-t degrees of freedom = the IG prior's lambda
  double scale_cm = 1.0;  // Student-t scale s = the IG prior's scale
};

struct LatentFitTerms {
  double data_initial = 0;  // t = 0
  double data_motion = 0;   // t >= 1
  double motion_prior = 0;
  double total() const { return data_initial + data_motion + motion_prior; }
};

// The fitted windows decoded: what the result assembly needs.
struct LatentFitDecoded {
  torch::Tensor x0;      // [W,D] (joint slots = M_beta of the parameters)
  torch::Tensor z;       // [W,T,Z]
  torch::Tensor states;  // [W,L,D] x0, mu_x(1..T)
  torch::Tensor joints;  // [W,L,66] M_beta(states), cm
};

class LatentFitProblem final : public ceres::FirstOrderFunction {
 public:
  // dvae: frozen decoder and prior; its parameters' dtype is the compute dtype (float32 for
  // speed, float64 for gradient checks; the body model should match). batch: the clip's
  // windows (y, mask [W,L,66] canonical cm; betas [W,K] or undefined). Entries that are
  // masked or not finite carry no term.
  LatentFitProblem(MotionDvae dvae, const BodyModel& body, const DenoiserBatch& batch,
                   const LatentNoiseModel& noise);

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override;
  int NumParameters() const override { return static_cast<int>(num_parameters_); }

  static constexpr int64_t kX0Parameters = 135;  // StateLayout::kJoints.offset
  int64_t windows() const { return windows_; }
  int64_t steps() const { return steps_; }  // T = L - 1

  // x0 [W,D] or [W,135], z [W,T,Z] -> the parameter vector.
  std::vector<double> Pack(const torch::Tensor& x0, const torch::Tensor& z) const;
  LatentFitTerms Terms(const double* parameters) const;
  LatentFitDecoded Decode(const double* parameters) const;
  // x0 [W,135] -> [W,D] with joint slots M_beta(x0) (differentiable).
  torch::Tensor CompleteInitialState(const torch::Tensor& x0_params) const;

 private:
  struct Graph {
    torch::Tensor data_initial, data_motion, motion_prior;
    LatentFitDecoded decoded;
  };
  Graph Build(const torch::Tensor& params) const;  // params [num_parameters_] in dtype_

  MotionDvae dvae_;
  const BodyModel& body_;
  torch::Tensor y_, mask_, betas_;  // y_ zero where unobserved
  LatentNoiseModel noise_;
  torch::Dtype dtype_;
  int64_t windows_ = 0, steps_ = 0, latent_ = 0, num_parameters_ = 0;
};

}  // namespace mdvae
