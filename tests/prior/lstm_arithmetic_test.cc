// LinearRows / LstmCellStep / LstmCellUnroll / LstmUnroll against LibTorch's own Linear,
// LSTMCell and LSTM: the same values and gradients for one row (the matrix-vector route)
// and several rows (the matrix-product route).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "common/error.h"
#include "prior/lstm_arithmetic.h"
#include "test_support.h"

namespace mdvae {
namespace {

double MaxDiff(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

class LstmArithmetic : public ::testing::TestWithParam<int64_t> {};  // the batch size

TEST_P(LstmArithmetic, LinearRowsIsLinear) {
  torch::manual_seed(1);
  torch::nn::Linear layer(torch::nn::LinearOptions(7, 5));
  layer->to(torch::kFloat64);
  const auto x = torch::randn({GetParam(), 7}, torch::kFloat64).requires_grad_(true);
  const auto w = torch::randn({GetParam(), 5}, torch::kFloat64);
  const auto ours = LinearRows(x, layer), theirs = layer(x);
  ASSERT_EQ(ours.sizes(), theirs.sizes());
  EXPECT_LT(MaxDiff(ours, theirs), 1e-13);
  const auto g_ours = torch::autograd::grad({(ours * w).sum()}, {x, layer->weight, layer->bias});
  const auto g_theirs = torch::autograd::grad({(theirs * w).sum()}, {x, layer->weight, layer->bias});
  for (size_t k = 0; k < g_ours.size(); ++k) EXPECT_LT(MaxDiff(g_ours[k], g_theirs[k]), 1e-13) << k;
  // Without a bias too.
  EXPECT_LT(MaxDiff(LinearRows(x, layer->weight, torch::Tensor()), torch::linear(x, layer->weight)), 1e-13);
}

TEST_P(LstmArithmetic, CellStepAndUnrollAreLstmCell) {
  torch::manual_seed(2);
  const int64_t B = GetParam(), T = 4;
  torch::nn::LSTMCell cell(torch::nn::LSTMCellOptions(3, 6));
  cell->to(torch::kFloat64);
  const auto x = torch::randn({B, T, 3}, torch::kFloat64).requires_grad_(true);
  const LstmState s0{torch::randn({B, 6}, torch::kFloat64), torch::randn({B, 6}, torch::kFloat64)};
  const auto w = torch::randn({B, T, 6}, torch::kFloat64);

  std::vector<torch::Tensor> theirs_h, ours_h;
  std::tuple<torch::Tensor, torch::Tensor> theirs{s0.h, s0.c};
  LstmState ours = s0;
  for (int64_t t = 0; t < T; ++t) {
    theirs = cell(x.select(1, t), theirs);
    ours = LstmCellStep(cell, x.select(1, t), ours);
    theirs_h.push_back(std::get<0>(theirs));
    ours_h.push_back(ours.h);
  }
  const auto h_theirs = torch::stack(theirs_h, 1), h_steps = torch::stack(ours_h, 1);
  LstmState last;
  const auto h_unroll = LstmCellUnroll(cell, x, s0, &last);
  EXPECT_LT(MaxDiff(h_steps, h_theirs), 1e-13);
  EXPECT_LT(MaxDiff(h_unroll, h_theirs), 1e-13);
  EXPECT_LT(MaxDiff(last.c, std::get<1>(theirs)), 1e-13);
  const auto inputs = std::vector<torch::Tensor>{x, cell->weight_hh, cell->bias_ih};
  const auto g_theirs = torch::autograd::grad({(h_theirs * w).sum() + std::get<1>(theirs).sum()}, inputs);
  const auto g_ours = torch::autograd::grad({(h_unroll * w).sum() + last.c.sum()}, inputs);
  for (size_t k = 0; k < g_ours.size(); ++k) {
    EXPECT_LT(MaxDiff(g_ours[k], g_theirs[k]), 1e-12) << k;
    EXPECT_GT(g_theirs[k].abs().max().item<double>(), 1e-3) << k;
  }
}

TEST_P(LstmArithmetic, UnrollIsABatchFirstLstm) {
  torch::manual_seed(3);
  const int64_t B = GetParam(), T = 5;
  torch::nn::LSTM lstm(torch::nn::LSTMOptions(4, 6).batch_first(true));
  lstm->to(torch::kFloat64);
  const auto x = torch::randn({B, T, 4}, torch::kFloat64).requires_grad_(true);
  const auto w = torch::randn({B, T, 6}, torch::kFloat64);
  const auto theirs = std::get<0>(lstm(x)), ours = LstmUnroll(lstm, x);
  ASSERT_EQ(ours.sizes(), theirs.sizes());
  EXPECT_LT(MaxDiff(ours, theirs), 1e-13);
  const auto g_theirs = torch::autograd::grad({(theirs * w).sum()}, {x})[0];
  const auto g_ours = torch::autograd::grad({(ours * w).sum()}, {x})[0];
  EXPECT_LT(MaxDiff(g_ours, g_theirs), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(OneAndSeveralRows, LstmArithmetic, ::testing::Values(1, 3));

TEST(LstmArithmeticErrors, UnrollRefusesWhatItDoesNotImplement) {
  torch::nn::LSTM bidirectional(torch::nn::LSTMOptions(4, 6).batch_first(true).bidirectional(true));
  EXPECT_EQ(testing::ErrorOf([&] { LstmUnroll(bidirectional, torch::zeros({1, 2, 4})); }),
            "LSTM: LstmUnroll takes one batch-first unidirectional layer");
  torch::nn::LSTMCell cell(torch::nn::LSTMCellOptions(3, 6));
  EXPECT_EQ(testing::ErrorOf([&] { LstmCellUnroll(cell, torch::zeros({2, 3}), {}); }),
            "LSTM: input must be [B,T,in], got [2, 3]");
}

}  // namespace
}  // namespace mdvae
