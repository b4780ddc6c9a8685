#include "prior/mlp.h"

#include "common/error.h"
#include "prior/lstm_arithmetic.h"

namespace mdvae {

MlpImpl::MlpImpl(const MlpOptions& options) : in_(options.in()), out_(options.out()) {
  const int64_t in = options.in(), hidden = options.hidden(), out = options.out();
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
  const auto y = FromFirstLayer(LinearRows(x.reshape({-1, in_}), hidden1_));
  lead.push_back(out_);
  return y.reshape(lead);
}

torch::Tensor MlpImpl::FirstLayerPart(const torch::Tensor& x, int64_t offset, bool with_bias) {
  const int64_t width = x.size(-1);
  TORCH_CHECK(offset >= 0 && offset + width <= in_, "Mlp: input part [", offset, ", ", offset + width,
              ") outside [0, ", in_, ")");
  auto lead = x.sizes().vec();
  lead.back() = hidden1_->weight.size(0);
  const auto w = hidden1_->weight.narrow(1, offset, width);
  return LinearRows(x.reshape({-1, width}), w, with_bias ? hidden1_->bias : torch::Tensor()).view(lead);
}

torch::Tensor MlpImpl::FromFirstLayer(const torch::Tensor& pre_activation) {
  // GroupNorm wants [N, C, L]; a feature vector is one position (L = 1).
  auto y = Dropped(torch::relu(norm1_(pre_activation.unsqueeze(-1)).squeeze(-1)));
  y = Dropped(torch::relu(norm2_(LinearRows(y, hidden2_).unsqueeze(-1)).squeeze(-1)));
  return LinearRows(y, output_);
}

torch::Tensor MlpImpl::Dropped(const torch::Tensor& y) {
  if (dropout_ <= 0 || !is_training()) return y;
  return torch::dropout(y, dropout_, /*train=*/true);
}

int SetMlpDropout(torch::nn::Module& root, double probability) {
  if (!(probability >= 0 && probability < 1)) {
    throw MakeError("--train_dropout", "must be in [0, 1), got ", probability);
  }
  int count = 0;
  auto visit = [&](torch::nn::Module& m) {
    if (auto* mlp = dynamic_cast<MlpImpl*>(&m)) {
      mlp->set_dropout(probability);
      ++count;
    }
  };
  visit(root);
  for (const auto& child : root.modules(/*include_self=*/false)) visit(*child);
  return count;
}

LstmInitialStateImpl::LstmInitialStateImpl(const LstmInitialStateOptions& options)
    : lstm_hidden_(options.lstm_hidden()) {
  mlp_ = register_module(
      "mlp", Mlp(MlpOptions(options.state_dim(), 2 * options.lstm_hidden()).hidden(options.mlp_hidden())));
}

LstmState LstmInitialStateImpl::forward(const torch::Tensor& x0) {
  auto hc = mlp_(x0).split(lstm_hidden_, -1);
  return {hc[0], hc[1]};
}

}  // namespace mdvae
