#include "prior/mlp.h"

#include "common/error.h"

namespace mdvae {

MlpImpl::MlpImpl(int64_t in, int64_t hidden, int64_t out) : in_(in), out_(out) {
  if (in <= 0 || hidden <= 0 || out <= 0) {
    throw MakeError("Mlp", "sizes must be positive (in ", in, ", hidden ", hidden, ", out ", out, ")");
  }
  if (hidden % kMlpGroupNormGroups != 0) {
    throw MakeError("Mlp", "hidden width ", hidden, " is not divisible by ", kMlpGroupNormGroups,
                    " GroupNorm groups");
  }
  hidden1_ = register_module("hidden1", torch::nn::Linear(in, hidden));
  norm1_ = register_module("norm1", torch::nn::GroupNorm(kMlpGroupNormGroups, hidden));
  hidden2_ = register_module("hidden2", torch::nn::Linear(hidden, hidden));
  norm2_ = register_module("norm2", torch::nn::GroupNorm(kMlpGroupNormGroups, hidden));
  output_ = register_module("output", torch::nn::Linear(hidden, out));
}

torch::Tensor MlpImpl::forward(const torch::Tensor& x) {
  TORCH_CHECK(x.dim() >= 1 && x.size(-1) == in_, "Mlp: expected [..., ", in_, "], got ", x.sizes());
  auto lead = x.sizes().vec();
  lead.pop_back();
  // GroupNorm wants [N, C, L]; a feature vector is one position (L = 1).
  auto y = x.reshape({-1, in_});
  y = torch::relu(norm1_(hidden1_(y).unsqueeze(-1)).squeeze(-1));
  y = torch::relu(norm2_(hidden2_(y).unsqueeze(-1)).squeeze(-1));
  y = output_(y);
  lead.push_back(out_);
  return y.reshape(lead);
}

LstmInitialStateImpl::LstmInitialStateImpl(int64_t state_dim, int64_t mlp_hidden,
                                           int64_t lstm_hidden)
    : lstm_hidden_(lstm_hidden) {
  mlp_ = register_module("mlp", Mlp(state_dim, mlp_hidden, 2 * lstm_hidden));
}

LstmState LstmInitialStateImpl::forward(const torch::Tensor& x0) {
  auto hc = mlp_(x0).split(lstm_hidden_, -1);
  return {hc[0], hc[1]};
}

}  // namespace mdvae
