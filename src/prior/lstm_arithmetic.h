// The arithmetic of the networks' linear layers and LSTMs, written so that one row
// (one clip, one window: the optimisation mode and single-clip latency) takes BLAS's
// matrix-vector routine. LibTorch's Linear/LSTMCell send a 1-row input through sgemm,
// which packs the whole weight matrix on every call: measured here for a 1024x256
// weight, 104 us per addmm against 20 us per addmv (68 vs 16 us for the backward
// product), one OpenBLAS thread. The weights stay in the registered torch::nn modules
// (checkpoint keys unchanged); these functions only read them.
#pragma once

#include <torch/torch.h>

#include "prior/mlp.h"

namespace mdvae {

// x [N,in] -> x W^T + b [N,out] (b may be undefined); N = 1 through addmv. Same values
// and gradients as torch::linear.
torch::Tensor LinearRows(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias);

// The same for a torch::nn::Linear's parameters.
torch::Tensor LinearRows(const torch::Tensor& x, const torch::nn::Linear& layer);

// One LSTM step from precomputed input gates x_t W_ih^T + b_ih [B,4H], gate order
// (i, f, g, o) as torch::nn::LSTMCell: c' = s(f) c + s(i) tanh(g), h' = s(o) tanh(c').
LstmState LstmStepFromInputGates(const torch::Tensor& input_gates, const LstmState& state,
                                 const torch::Tensor& weight_hh, const torch::Tensor& bias_hh);

// One step of `cell` on input x_t [B,in]; equals cell(x_t, {h, c}).
LstmState LstmCellStep(const torch::nn::LSTMCell& cell, const torch::Tensor& x_t, const LstmState& state);

// `cell` over a whole known input sequence x [B,T,in] from `initial`: every x_t W_ih^T in
// one matrix product, then T recurrent steps. Returns h_1..h_T [B,T,H]; `last` gets
// (h_T, c_T) when given.
torch::Tensor LstmCellUnroll(const torch::nn::LSTMCell& cell, const torch::Tensor& x, const LstmState& initial,
                             LstmState* last = nullptr);

// A one-layer, unidirectional, batch-first torch::nn::LSTM over x [B,T,in] from zero
// states, by the same route: equals std::get<0>(lstm(x)).
torch::Tensor LstmUnroll(const torch::nn::LSTM& lstm, const torch::Tensor& x);

}  // namespace mdvae
