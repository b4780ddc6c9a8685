// Adamax (Kingma & Ba 2015, Algorithm 2) as a torch::optim::Optimizer;
// LibTorch 1.13 has none. The update matches PyTorch's torch.optim.Adamax:
//   g   = grad + weight_decay * theta
//   m   = b1 * m + (1 - b1) * g
//   u   = max(b2 * u, |g| + eps)        (eps inside the max, as PyTorch)
//   theta -= lr / (1 - b1^t) * m / u
// HuMoR's settings (lr 1e-4, betas 0.9/0.999) are the defaults.
#pragma once

#include <map>
#include <string>
#include <tuple>

#include <torch/torch.h>

namespace mdvae {

struct AdamaxOptions : public torch::optim::OptimizerCloneableOptions<AdamaxOptions> {
  AdamaxOptions(double lr = 1e-4) : lr_(lr) {}
  TORCH_ARG(double, lr) = 1e-4;
  typedef std::tuple<double, double> betas_t;
  TORCH_ARG(betas_t, betas) = std::make_tuple(0.9, 0.999);
  TORCH_ARG(double, eps) = 1e-8;
  TORCH_ARG(double, weight_decay) = 0.0;

 public:
  double get_lr() const override { return lr(); }
  void set_lr(const double lr) override { this->lr(lr); }
};

struct AdamaxParamState : public torch::optim::OptimizerCloneableParamState<AdamaxParamState> {
  TORCH_ARG(int64_t, step) = 0;
  TORCH_ARG(torch::Tensor, exp_avg);  // m
  TORCH_ARG(torch::Tensor, exp_inf);  // u
};

class Adamax : public torch::optim::Optimizer {
 public:
  // Throws mdvae::Error("Adamax: ...") on invalid options.
  explicit Adamax(std::vector<torch::optim::OptimizerParamGroup> param_groups,
                  AdamaxOptions defaults = {});
  explicit Adamax(std::vector<torch::Tensor> params, AdamaxOptions defaults = {});

  torch::Tensor step(LossClosure closure = nullptr) override;

  // The per-parameter state as named tensors, for .npz checkpoints: for each
  // parameter NAME that has state, "<prefix>NAME.exp_avg", "<prefix>NAME.exp_inf"
  // and "<prefix>NAME.step" (0-d int64). `named_parameters` names the
  // optimiser's parameters (e.g. module->named_parameters()).
  std::map<std::string, torch::Tensor> ExportState(
      const torch::OrderedDict<std::string, torch::Tensor>& named_parameters,
      const std::string& prefix = "") const;
  // The checks ImportState makes, alone: throws mdvae::Error("<where>: ...") for
  // incomplete state, a key with the wrong shape or a parameter this optimiser does
  // not hold, so that a loader can check everything before it changes anything.
  void CheckState(const torch::OrderedDict<std::string, torch::Tensor>& named_parameters,
                  const std::map<std::string, torch::Tensor>& tensors, const std::string& where,
                  const std::string& prefix = "") const;
  // The inverse of ExportState. Parameters whose keys are absent start fresh; what
  // CheckState refuses throws before any state changes.
  void ImportState(const torch::OrderedDict<std::string, torch::Tensor>& named_parameters,
                   const std::map<std::string, torch::Tensor>& tensors, const std::string& where,
                   const std::string& prefix = "");

  // The state of one parameter, or nullptr before its first step.
  const AdamaxParamState* StateOf(const torch::Tensor& param) const;

 private:
  bool Holds(const torch::Tensor& param) const;
};

}  // namespace mdvae
