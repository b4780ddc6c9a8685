#include "denoise/latent_fit_problem.h"

#include <cmath>

#include "common/error.h"
#include "denoise/state_joints.h"
#include "denoise/internal/latent_fit_densities.h"
#include "motion/motion_state.h"

namespace mdvae {

static_assert(LatentFitProblem::kX0Parameters == StateLayout::kJoints.offset, "x0 parameter block");

LatentFitProblem::LatentFitProblem(MotionDvae dvae, const BodyModel& body, const DenoiserBatch& batch,
                                   const LatentNoiseModel& noise)
    : dvae_(std::move(dvae)), body_(body), noise_(noise) {
  if (!batch.y.defined() || batch.y.dim() != 3 || batch.y.size(2) != 66 || batch.y.size(1) < 2) {
    throw MakeError("latent fit", "observations must be [W,L>=2,66], got ",
                    batch.y.defined() ? batch.y.sizes() : c10::IntArrayRef{});
  }
  if (!batch.mask.defined() || batch.mask.sizes() != batch.y.sizes()) {
    throw MakeError("latent fit", "mask must match the observations' shape ", batch.y.sizes());
  }
  if (!(noise.lambda > 0) || !(noise.scale_cm > 0)) {
    throw MakeError("latent fit", "noise lambda and scale must be > 0");
  }
  dtype_ = dvae_->parameters().front().scalar_type();
  windows_ = batch.y.size(0);
  steps_ = batch.y.size(1) - 1;
  latent_ = dvae_->config().latent_dim;
  num_parameters_ = windows_ * (kX0Parameters + steps_ * latent_);
  const auto y = batch.y.to(dtype_);
  const auto observed = (batch.mask > 0).logical_and(torch::isfinite(y));
  mask_ = observed.to(dtype_);
  y_ = torch::where(observed, y, torch::zeros_like(y));
  if (batch.betas.defined() && batch.betas.numel() > 0) betas_ = batch.betas;
}

torch::Tensor LatentFitProblem::CompleteInitialState(const torch::Tensor& x0_params) const {
  const auto pad = torch::zeros({x0_params.size(0), StateLayout::kJoints.size}, x0_params.options());
  const auto joints = StateJointsCm(body_, torch::cat({x0_params, pad}, 1), betas_);
  return torch::cat({x0_params, joints}, 1);
}

LatentFitProblem::Graph LatentFitProblem::Build(const torch::Tensor& params) const {
  const int64_t nx = windows_ * kX0Parameters;
  const auto x0 = CompleteInitialState(params.narrow(0, 0, nx).view({windows_, kX0Parameters}));
  const auto z = params.narrow(0, nx, num_parameters_ - nx).view({windows_, steps_, latent_});
  const DecoderOutput dec = dvae_.ptr()->Decode(x0, z);
  Graph g;
  const auto j0 = StateLayout::kJoints.Of(x0).unsqueeze(1);        // [W,1,66] = M_beta(x0)
  const auto jt = StateJointsCm(body_, dec.mu_x, betas_);         // [W,T,66]
  g.data_initial = StudentTNegLogLikelihood(y_.narrow(1, 0, 1) - j0, mask_.narrow(1, 0, 1),
                                            noise_.lambda, noise_.scale_cm).sum();
  g.data_motion = StudentTNegLogLikelihood(y_.narrow(1, 1, steps_) - jt, mask_.narrow(1, 1, steps_),
                                           noise_.lambda, noise_.scale_cm).sum();
  g.motion_prior = GaussianNegLogDensity(z, dec.mu_p, dec.logvar_p).sum();
  g.decoded.x0 = x0;
  g.decoded.z = z;
  g.decoded.states = torch::cat({x0.unsqueeze(1), dec.mu_x}, 1);
  g.decoded.joints = torch::cat({j0, jt}, 1);
  return g;
}

bool LatentFitProblem::Evaluate(const double* parameters, double* cost, double* gradient) const {
  // Wraps Ceres's buffer without a copy; for a float32 model .to() is the one conversion.
  const auto wrapped = torch::from_blob(const_cast<double*>(parameters), {num_parameters_}, torch::kFloat64);
  if (gradient == nullptr) {
    torch::NoGradGuard no_grad;
    const Graph g = Build(wrapped.to(dtype_));
    *cost = (g.data_initial + g.data_motion + g.motion_prior).item<double>();
    return std::isfinite(*cost);
  }
  const auto leaf = (dtype_ == torch::kFloat64 ? wrapped.detach() : wrapped.to(dtype_)).requires_grad_(true);
  const Graph g = Build(leaf);
  const auto total = g.data_initial + g.data_motion + g.motion_prior;
  *cost = total.item<double>();
  // grad() with explicit inputs runs only the backward functions that lead to them: the frozen
  // weights' gradients are never formed.
  const auto grad = torch::autograd::grad({total}, {leaf})[0];
  torch::from_blob(gradient, {num_parameters_}, torch::kFloat64).copy_(grad);
  return std::isfinite(*cost) && torch::isfinite(grad).all().item<bool>();
}

std::vector<double> LatentFitProblem::Pack(const torch::Tensor& x0, const torch::Tensor& z) const {
  if (x0.dim() != 2 || x0.size(0) != windows_ || x0.size(1) < kX0Parameters) {
    throw MakeError("latent fit", "x0 must be [", windows_, ",>=", kX0Parameters, "], got ", x0.sizes());
  }
  if (z.dim() != 3 || z.size(0) != windows_ || z.size(1) != steps_ || z.size(2) != latent_) {
    throw MakeError("latent fit", "z must be [", windows_, ",", steps_, ",", latent_, "], got ", z.sizes());
  }
  const auto flat = torch::cat({x0.narrow(1, 0, kX0Parameters).reshape({-1}), z.reshape({-1})})
                        .detach().to(torch::kFloat64).contiguous();
  return std::vector<double>(flat.data_ptr<double>(), flat.data_ptr<double>() + flat.numel());
}

LatentFitTerms LatentFitProblem::Terms(const double* parameters) const {
  torch::NoGradGuard no_grad;
  const auto p = torch::from_blob(const_cast<double*>(parameters), {num_parameters_}, torch::kFloat64);
  const Graph g = Build(p.to(dtype_));
  return {g.data_initial.item<double>(), g.data_motion.item<double>(), g.motion_prior.item<double>()};
}

LatentFitDecoded LatentFitProblem::Decode(const double* parameters) const {
  torch::NoGradGuard no_grad;
  const auto p = torch::from_blob(const_cast<double*>(parameters), {num_parameters_}, torch::kFloat64);
  LatentFitDecoded d = Build(p.to(dtype_)).decoded;
  d.z = d.z.clone();  // a view of `parameters` for a float64 model
  return d;
}

}  // namespace mdvae
