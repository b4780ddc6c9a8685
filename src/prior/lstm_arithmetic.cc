#include "prior/lstm_arithmetic.h"

#include "common/error.h"

namespace mdvae {
namespace {

torch::Tensor StepsFromInputGates(const torch::Tensor& gates_x, LstmState state, const torch::Tensor& weight_hh,
                                  const torch::Tensor& bias_hh, LstmState* last) {
  // unbind, not T selects: the backward of a select fills a whole [B,T,4H] gradient per step.
  const std::vector<torch::Tensor> steps = gates_x.unbind(1);
  std::vector<torch::Tensor> hs;
  hs.reserve(steps.size());
  for (const torch::Tensor& gates_t : steps) {
    state = LstmStepFromInputGates(gates_t, state, weight_hh, bias_hh);
    hs.push_back(state.h);
  }
  if (last) *last = state;
  return torch::stack(hs, 1);
}

// x [B,T,in] -> x W_ih^T + b_ih [B,T,4H] in one product.
torch::Tensor InputGates(const torch::Tensor& x, const torch::Tensor& weight_ih, const torch::Tensor& bias_ih) {
  if (x.dim() != 3) throw MakeError("LSTM", "input must be [B,T,in], got ", x.sizes());
  const int64_t B = x.size(0), T = x.size(1);
  return LinearRows(x.reshape({B * T, x.size(2)}), weight_ih, bias_ih).view({B, T, -1});
}

}  // namespace

torch::Tensor LinearRows(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias) {
  if (x.dim() == 2 && x.size(0) == 1) {
    const auto row = x.select(0, 0);
    return (bias.defined() ? torch::addmv(bias, weight, row) : torch::mv(weight, row)).unsqueeze(0);
  }
  return torch::linear(x, weight, bias);
}

torch::Tensor LinearRows(const torch::Tensor& x, const torch::nn::Linear& layer) {
  return LinearRows(x, layer->weight, layer->bias);
}

LstmState LstmStepFromInputGates(const torch::Tensor& input_gates, const LstmState& state,
                                 const torch::Tensor& weight_hh, const torch::Tensor& bias_hh) {
  const auto gates = input_gates + LinearRows(state.h, weight_hh, bias_hh);
  const auto g = gates.chunk(4, 1);
  const auto c = torch::sigmoid(g[1]) * state.c + torch::sigmoid(g[0]) * torch::tanh(g[2]);
  return {torch::sigmoid(g[3]) * torch::tanh(c), c};
}

LstmState LstmCellStep(const torch::nn::LSTMCell& cell, const torch::Tensor& x_t, const LstmState& state) {
  return LstmStepFromInputGates(LinearRows(x_t, cell->weight_ih, cell->bias_ih), state, cell->weight_hh,
                                cell->bias_hh);
}

torch::Tensor LstmCellUnroll(const torch::nn::LSTMCell& cell, const torch::Tensor& x, const LstmState& initial,
                             LstmState* last) {
  return StepsFromInputGates(InputGates(x, cell->weight_ih, cell->bias_ih), initial, cell->weight_hh,
                             cell->bias_hh, last);
}

torch::Tensor LstmUnroll(const torch::nn::LSTM& lstm, const torch::Tensor& x) {
  const auto& o = lstm->options;
  if (o.num_layers() != 1 || o.bidirectional() || !o.batch_first() || o.proj_size() != 0) {
    throw MakeError("LSTM", "LstmUnroll takes one batch-first unidirectional layer");
  }
  const auto& w = lstm->all_weights();  // w_ih, w_hh[, b_ih, b_hh]
  const torch::Tensor b_ih = o.bias() ? w[2] : torch::Tensor(), b_hh = o.bias() ? w[3] : torch::Tensor();
  const auto gates_x = InputGates(x, w[0], b_ih);
  const auto zero = torch::zeros({x.size(0), o.hidden_size()}, gates_x.options());
  return StepsFromInputGates(gates_x, {zero, zero}, w[1], b_hh, nullptr);
}

}  // namespace mdvae
