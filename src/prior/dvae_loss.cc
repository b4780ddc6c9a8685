#include "prior/dvae_loss.h"

#include "common/error.h"

namespace mdvae {
namespace {

// Sum over all dimensions but the first, mean over the first.
torch::Tensor SumPerItemMeanOverBatch(const torch::Tensor& per_element) {
  return per_element.reshape({per_element.size(0), -1}).sum(1).mean();
}

void CheckSameShape(const torch::Tensor& a, const torch::Tensor& b, const char* what) {
  if (a.sizes() != b.sizes()) {
    throw MakeError(what, "shape mismatch ", a.sizes(), " vs ", b.sizes());
  }
}

}  // namespace

torch::Tensor ReconstructionLoss(const torch::Tensor& mu_x, const torch::Tensor& x) {
  CheckSameShape(mu_x, x, "ReconstructionLoss");
  return SumPerItemMeanOverBatch((mu_x - x).square());
}

torch::Tensor GaussianKlPerEntry(const torch::Tensor& mu_q, const torch::Tensor& logvar_q,
                                 const torch::Tensor& mu_p, const torch::Tensor& logvar_p) {
  CheckSameShape(mu_q, logvar_q, "GaussianKl");
  CheckSameShape(mu_q, mu_p, "GaussianKl");
  CheckSameShape(mu_q, logvar_p, "GaussianKl");
  return 0.5 * (logvar_p - logvar_q + (logvar_q.exp() + (mu_q - mu_p).square()) * (-logvar_p).exp() - 1.0);
}

torch::Tensor GaussianKl(const torch::Tensor& mu_q, const torch::Tensor& logvar_q,
                         const torch::Tensor& mu_p, const torch::Tensor& logvar_p) {
  return SumPerItemMeanOverBatch(GaussianKlPerEntry(mu_q, logvar_q, mu_p, logvar_p));
}

torch::Tensor SmplRegulariserLoss(const torch::Tensor& mu_x, const torch::Tensor& x,
                                  const StateToBody& body) {
  CheckSameShape(mu_x, x, "SmplRegulariserLoss");
  if (!body) throw MakeError("SmplRegulariserLoss", "no body model function given");
  const int64_t B = x.size(0);
  const int64_t D = x.size(-1);
  // One body-model call on predictions and targets together.
  const auto states = torch::cat({mu_x.reshape({-1, D}), x.reshape({-1, D})}, 0);
  const BodyPoints points = body(states);
  auto term = [&](const torch::Tensor& p) {
    auto halves = p.chunk(2, 0);
    return (halves[0] - halves[1]).square().sum() / static_cast<double>(B);
  };
  if (!points.joints.defined()) throw MakeError("SmplRegulariserLoss", "body function gave no joints");
  auto loss = term(points.joints);
  if (points.vertices.defined()) loss = loss + term(points.vertices);
  return loss;
}

DvaeLossTerms DvaeLoss(const DvaeOutput& out, const torch::Tensor& window,
                       const DvaeLossOptions& options) {
  const auto x = window.slice(1, 1);
  DvaeLossTerms terms;
  terms.kl_weight = options.kl_weight;
  terms.reconstruction = ReconstructionLoss(out.mu_x, x);
  terms.kl = GaussianKl(out.mu_q, out.logvar_q, out.mu_p, out.logvar_p);
  terms.regulariser = options.body ? SmplRegulariserLoss(out.mu_x, x, options.body)
                                   : torch::zeros(std::vector<int64_t>{}, out.mu_x.options());
  terms.total = terms.reconstruction + options.kl_weight * terms.kl +
                options.reg_weight * terms.regulariser;
  return terms;
}

}  // namespace mdvae
