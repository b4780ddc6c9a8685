// The seed's MLP (Sec. 1.1): two hidden layers, each Linear -> GroupNorm(16)
// -> ReLU, then a linear output layer. Used for d_ini, d_x, d_z, e_ini, e_glob.
#pragma once

#include <torch/torch.h>

namespace mdvae {

constexpr int64_t kMlpGroupNormGroups = 16;

// Mlp's sizes, PyTorch style: the input and output widths (in that order, like Linear's) in
// the constructor, the hidden width as a named setter, so that no call site passes three
// bare widths in an order it has to remember.
struct MlpOptions {
  MlpOptions(int64_t in, int64_t out) : in_(in), out_(out) {}
  TORCH_ARG(int64_t, in);
  TORCH_ARG(int64_t, out);
  TORCH_ARG(int64_t, hidden) = 1024;  // both hidden layers; a multiple of kMlpGroupNormGroups
};

class MlpImpl : public torch::nn::Module {
 public:
  // hidden must be divisible by kMlpGroupNormGroups (throws mdvae::Error otherwise).
  explicit MlpImpl(const MlpOptions& options);

  // x: [..., in] (any leading dims, e.g. [B,C] or [B,T,C]) -> [..., out].
  // Leading dims are flattened: GroupNorm normalises each row on its own.
  torch::Tensor forward(const torch::Tensor& x);

  // forward() in two parts, for an input that is a concatenation [a, b] whose b is known
  // for many rows in advance: FirstLayerPart(b, offset) is b's share of the first layer
  // (columns offset.. of its weight, and the bias), computed once for all rows;
  // forward(cat(a, b)) == FromFirstLayer(FirstLayerPart(a, 0, false) + that share).
  torch::Tensor FirstLayerPart(const torch::Tensor& x, int64_t offset, bool with_bias);
  torch::Tensor FromFirstLayer(const torch::Tensor& pre_activation);

  int64_t in_features() const { return in_; }
  int64_t out_features() const { return out_; }

  // Dropout on both hidden layers' activations while the module is in training mode (inverted
  // dropout: eval() is unchanged). A training option, not a weight: checkpoints do not hold it.
  // Masks come from torch's global generator, which the trainer seeds per step.
  void set_dropout(double probability) { dropout_ = probability; }
  double dropout() const { return dropout_; }

 private:
  torch::Tensor Dropped(const torch::Tensor& y);

  int64_t in_, out_;
  double dropout_ = 0.0;
  // Parameter names (checkpoint keys): hidden1.*, norm1.*, hidden2.*, norm2.*, output.*
  torch::nn::Linear hidden1_{nullptr}, hidden2_{nullptr}, output_{nullptr};
  torch::nn::GroupNorm norm1_{nullptr}, norm2_{nullptr};
};
TORCH_MODULE(Mlp);

// set_dropout(probability) on every Mlp under root (itself included); the number of them.
// Throws mdvae::Error unless 0 <= probability < 1.
int SetMlpDropout(torch::nn::Module& root, double probability);

// An LSTM state (hidden, cell), each [B, H].
struct LstmState {
  torch::Tensor h;
  torch::Tensor c;
};

// An MLP that maps x0 [B,D] to BOTH initial states (h0, c0) of an LSTM: its
// output of size 2H is split as [h0 | c0]. The decoder's d_ini and the
// encoder's e_ini are two separate instances (DecoderInitialState,
// EncoderInitialState); the denoiser's q_omega(x0|y) is a different thing.
struct LstmInitialStateOptions {
  // From states of state_dim to LSTM states of lstm_hidden units (in -> out, as MlpOptions).
  LstmInitialStateOptions(int64_t state_dim, int64_t lstm_hidden)
      : state_dim_(state_dim), lstm_hidden_(lstm_hidden) {}
  TORCH_ARG(int64_t, state_dim);
  TORCH_ARG(int64_t, lstm_hidden);
  TORCH_ARG(int64_t, mlp_hidden) = 1024;
};

class LstmInitialStateImpl : public torch::nn::Module {
 public:
  explicit LstmInitialStateImpl(const LstmInitialStateOptions& options);
  LstmState forward(const torch::Tensor& x0);
  int64_t lstm_hidden() const { return lstm_hidden_; }

 private:
  int64_t lstm_hidden_;
  Mlp mlp_{nullptr};  // "mlp.*"
};
TORCH_MODULE(LstmInitialState);

using DecoderInitialState = LstmInitialState;  // d_ini (Eq. 1)
using EncoderInitialState = LstmInitialState;  // e_ini (Eq. 2)

}  // namespace mdvae
