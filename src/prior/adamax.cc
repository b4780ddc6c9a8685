#include "prior/adamax.h"

#include <c10/util/string_utils.h>

#include "common/error.h"

namespace mdvae {
namespace {

// LibTorch's optimisers key their state by the TensorImpl address as a string.
std::string StateKey(const torch::Tensor& p) { return c10::guts::to_string(p.unsafeGetTensorImpl()); }

void CheckOptions(const AdamaxOptions& o) {
  const auto [b1, b2] = o.betas();
  if (!(o.lr() >= 0)) throw MakeError("Adamax", "invalid learning rate ", o.lr());
  if (!(o.eps() >= 0)) throw MakeError("Adamax", "invalid eps ", o.eps());
  if (!(b1 >= 0 && b1 < 1)) throw MakeError("Adamax", "invalid beta1 ", b1);
  if (!(b2 >= 0 && b2 < 1)) throw MakeError("Adamax", "invalid beta2 ", b2);
  if (!(o.weight_decay() >= 0)) throw MakeError("Adamax", "invalid weight_decay ", o.weight_decay());
}

}  // namespace

Adamax::Adamax(std::vector<torch::optim::OptimizerParamGroup> param_groups, AdamaxOptions defaults)
    : torch::optim::Optimizer(std::move(param_groups), std::make_unique<AdamaxOptions>(defaults)) {
  CheckOptions(defaults);
}

Adamax::Adamax(std::vector<torch::Tensor> params, AdamaxOptions defaults)
    : Adamax(std::vector<torch::optim::OptimizerParamGroup>{
                 torch::optim::OptimizerParamGroup(std::move(params))},
             defaults) {}

torch::Tensor Adamax::step(LossClosure closure) {
  torch::NoGradGuard no_grad;
  torch::Tensor loss = {};
  if (closure != nullptr) {
    torch::AutoGradMode enable_grad(true);
    loss = closure();
  }
  for (auto& group : param_groups_) {
    const auto& options = static_cast<const AdamaxOptions&>(group.options());
    const auto [beta1, beta2] = options.betas();
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      auto grad = p.grad();
      TORCH_CHECK(!grad.is_sparse(), "Adamax does not support sparse gradients");
      if (options.weight_decay() != 0) grad = grad.add(p, options.weight_decay());

      auto it = state_.find(StateKey(p));
      if (it == state_.end()) {
        auto s = std::make_unique<AdamaxParamState>();
        s->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        s->exp_inf(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        it = state_.emplace(StateKey(p), std::move(s)).first;
      }
      auto& s = static_cast<AdamaxParamState&>(*it->second);
      s.step(s.step() + 1);
      s.exp_avg().mul_(beta1).add_(grad, 1 - beta1);
      // u = max(b2 * u, |g| + eps), elementwise.
      torch::Tensor& u = s.exp_inf();
      u.mul_(beta2);
      torch::maximum_out(u, u, grad.abs().add_(options.eps()));
      const double bias_correction = 1 - std::pow(beta1, static_cast<double>(s.step()));
      p.addcdiv_(s.exp_avg(), s.exp_inf(), -options.lr() / bias_correction);
    }
  }
  return loss;
}

bool Adamax::Holds(const torch::Tensor& param) const {
  for (const auto& group : param_groups_) {
    for (const auto& p : group.params()) {
      if (p.unsafeGetTensorImpl() == param.unsafeGetTensorImpl()) return true;
    }
  }
  return false;
}

const AdamaxParamState* Adamax::StateOf(const torch::Tensor& param) const {
  auto it = state_.find(StateKey(param));
  return it == state_.end() ? nullptr : static_cast<const AdamaxParamState*>(it->second.get());
}

std::map<std::string, torch::Tensor> Adamax::ExportState(
    const torch::OrderedDict<std::string, torch::Tensor>& named_parameters,
    const std::string& prefix) const {
  std::map<std::string, torch::Tensor> out;
  for (const auto& item : named_parameters) {
    const AdamaxParamState* s = StateOf(item.value());
    if (s == nullptr) continue;
    const std::string key = prefix + item.key();
    out[key + ".exp_avg"] = s->exp_avg().detach().clone();
    out[key + ".exp_inf"] = s->exp_inf().detach().clone();
    out[key + ".step"] = torch::tensor(s->step(), torch::kInt64);
  }
  return out;
}

void Adamax::CheckState(const torch::OrderedDict<std::string, torch::Tensor>& named_parameters,
                        const std::map<std::string, torch::Tensor>& tensors, const std::string& where,
                        const std::string& prefix) const {
  for (const auto& item : named_parameters) {
    const std::string key = prefix + item.key();
    const auto avg = tensors.find(key + ".exp_avg");
    const auto inf = tensors.find(key + ".exp_inf");
    const auto step = tensors.find(key + ".step");
    const int present = (avg != tensors.end()) + (inf != tensors.end()) + (step != tensors.end());
    if (present == 0) continue;
    if (present != 3) {
      throw MakeError(where, "optimiser state of '", key, "' is incomplete (need .exp_avg, .exp_inf, .step)");
    }
    const torch::Tensor& p = item.value();
    if (!Holds(p)) throw MakeError(where, "parameter '", key, "' is not optimised by this Adamax");
    if (avg->second.sizes() != p.sizes() || inf->second.sizes() != p.sizes()) {
      throw MakeError(where, "optimiser state of '", key, "' has shape ", avg->second.sizes(),
                      " but the parameter is ", p.sizes());
    }
    if (step->second.numel() != 1) throw MakeError(where, "'", key, ".step' must be a scalar");
  }
}

void Adamax::ImportState(const torch::OrderedDict<std::string, torch::Tensor>& named_parameters,
                         const std::map<std::string, torch::Tensor>& tensors,
                         const std::string& where, const std::string& prefix) {
  CheckState(named_parameters, tensors, where, prefix);  // all of it first: a refusal changes nothing
  for (const auto& item : named_parameters) {
    const std::string key = prefix + item.key();
    const auto avg = tensors.find(key + ".exp_avg");
    if (avg == tensors.end()) continue;
    const torch::Tensor& p = item.value();
    auto s = std::make_unique<AdamaxParamState>();
    s->step(tensors.at(key + ".step").item<int64_t>());
    s->exp_avg(avg->second.to(p.options()).clone());
    s->exp_inf(tensors.at(key + ".exp_inf").to(p.options()).clone());
    state_[StateKey(p)] = std::move(s);
  }
}

}  // namespace mdvae
