#include "prior/mlp.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace mdvae {
namespace {

// GroupNorm by hand: per row, per group of C/16 consecutive channels.
torch::Tensor GroupNormByHand(const torch::Tensor& x, const torch::Tensor& gamma,
                              const torch::Tensor& beta) {
  const int64_t n = x.size(0), c = x.size(1), per = c / 16;
  auto out = torch::empty_like(x);
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t g = 0; g < 16; ++g) {
      double mean = 0, var = 0;
      for (int64_t k = 0; k < per; ++k) mean += x[i][g * per + k].item<double>();
      mean /= per;
      for (int64_t k = 0; k < per; ++k) var += std::pow(x[i][g * per + k].item<double>() - mean, 2);
      var /= per;  // biased, as GroupNorm
      for (int64_t k = 0; k < per; ++k) {
        const int64_t ch = g * per + k;
        out[i][ch] = (x[i][ch].item<double>() - mean) / std::sqrt(var + 1e-5) *
                         gamma[ch].item<double>() + beta[ch].item<double>();
      }
    }
  }
  return out;
}

TEST(Mlp, MatchesLinearGroupNormReluComputedByHand) {
  torch::manual_seed(1);
  Mlp mlp(MlpOptions(5, 3).hidden(64));
  mlp->to(torch::kDouble);
  auto params = mlp->named_parameters();
  // Non-trivial affine GroupNorm parameters.
  {
    torch::NoGradGuard g;
    params["norm1.weight"].uniform_(0.5, 1.5);
    params["norm1.bias"].uniform_(-0.5, 0.5);
    params["norm2.weight"].uniform_(0.5, 1.5);
    params["norm2.bias"].uniform_(-0.5, 0.5);
  }
  const auto x = torch::randn({4, 5}, torch::kDouble);
  auto lin = [&](const std::string& n, const torch::Tensor& v) {
    return v.matmul(params[n + ".weight"].t()) + params[n + ".bias"];
  };
  auto h = torch::relu(GroupNormByHand(lin("hidden1", x), params["norm1.weight"], params["norm1.bias"]));
  h = torch::relu(GroupNormByHand(lin("hidden2", h), params["norm2.weight"], params["norm2.bias"]));
  const auto expected = lin("output", h);
  EXPECT_TRUE(torch::allclose(mlp(x), expected, 1e-9, 1e-9));
}

TEST(Mlp, LeadingDimensionsAreIndependentRows) {
  torch::manual_seed(2);
  Mlp mlp(MlpOptions(6, 4).hidden(32));
  const auto x = torch::randn({3, 2, 6});  // [T,B,C]
  const auto y = mlp(x);
  ASSERT_EQ(y.sizes(), (std::vector<int64_t>{3, 2, 4}));
  for (int64_t t = 0; t < 3; ++t) {
    EXPECT_TRUE(torch::allclose(y[t], mlp(x[t]), 1e-5, 1e-6));
  }
}

TEST(Mlp, FirstLayerInTwoPartsEqualsForwardOnTheConcatenation) {
  torch::manual_seed(4);
  Mlp mlp(MlpOptions(10, 5).hidden(32));
  mlp->to(torch::kFloat64);
  for (int64_t rows : {1, 3}) {
    const auto a = torch::randn({rows, 4}, torch::kFloat64).requires_grad_(true);
    const auto b = torch::randn({rows, 6}, torch::kFloat64).requires_grad_(true);
    const auto whole = mlp(torch::cat({a, b}, 1));
    const auto parts = mlp->FromFirstLayer(mlp->FirstLayerPart(a, 0, false) + mlp->FirstLayerPart(b, 4, true));
    EXPECT_LT((whole - parts).abs().max().item<double>(), 1e-12) << rows;
    const auto w = torch::randn({rows, 5}, torch::kFloat64);
    const auto g_whole = torch::autograd::grad({(whole * w).sum()}, {a, b});
    const auto g_parts = torch::autograd::grad({(parts * w).sum()}, {a, b});
    EXPECT_LT((g_whole[0] - g_parts[0]).abs().max().item<double>(), 1e-12) << rows;
    EXPECT_LT((g_whole[1] - g_parts[1]).abs().max().item<double>(), 1e-12) << rows;
  }
  // Leading dimensions are kept, and a part must lie inside the input.
  EXPECT_EQ(mlp->FirstLayerPart(torch::zeros({2, 3, 6}, torch::kFloat64), 4, true).sizes(),
            (std::vector<int64_t>{2, 3, 32}));
  EXPECT_THROW(mlp->FirstLayerPart(torch::zeros({1, 6}, torch::kFloat64), 5, true), c10::Error);
}

TEST(Mlp, ParameterNamesAreStable) {
  Mlp mlp(MlpOptions(2, 2).hidden(16));
  std::vector<std::string> names;
  for (const auto& p : mlp->named_parameters()) names.push_back(p.key());
  EXPECT_EQ(names, (std::vector<std::string>{"hidden1.weight", "hidden1.bias", "norm1.weight",
                                             "norm1.bias", "hidden2.weight", "hidden2.bias",
                                             "norm2.weight", "norm2.bias", "output.weight",
                                             "output.bias"}));
}

TEST(Mlp, HiddenWidthMustDivideIntoGroups) {
  try {
    Mlp mlp(MlpOptions(2, 2).hidden(40));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Mlp: hidden width 40 is not divisible by 16 GroupNorm groups");
  }
}

TEST(Mlp, DropoutActsOnlyInTrainingModeAndFollowsTheGlobalSeed) {
  torch::manual_seed(11);
  Mlp mlp(MlpOptions(6, 4).hidden(32));
  const auto x = torch::randn({50, 6});
  mlp->eval();
  const auto plain = mlp(x);
  mlp->train();
  EXPECT_TRUE(torch::equal(mlp(x), plain));  // GroupNorm keeps no running statistics
  mlp->set_dropout(0.5);
  torch::manual_seed(3);
  const auto dropped = mlp(x);
  torch::manual_seed(3);
  EXPECT_TRUE(torch::equal(mlp(x), dropped));
  EXPECT_GT((dropped - plain).abs().max().item<double>(), 1e-3);
  mlp->eval();
  EXPECT_TRUE(torch::equal(mlp(x), plain));
  // Every Mlp under a module, and bad probabilities with the flag's name.
  LstmInitialState init(LstmInitialStateOptions(5, 7).mlp_hidden(32));
  EXPECT_EQ(SetMlpDropout(*init, 0.2), 1);
  EXPECT_EQ(std::dynamic_pointer_cast<MlpImpl>(init->named_children()["mlp"])->dropout(), 0.2);
  EXPECT_EQ(SetMlpDropout(*mlp, 0.0), 1);
  try {
    SetMlpDropout(*mlp, 1.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--train_dropout: must be in [0, 1), got 1");
  }
}

TEST(LstmInitialState, SplitsOutputIntoHiddenAndCell) {
  torch::manual_seed(3);
  EncoderInitialState init(LstmInitialStateOptions(5, 7).mlp_hidden(32));
  const auto x0 = torch::randn({2, 5});
  const LstmState s = init(x0);
  ASSERT_EQ(s.h.sizes(), (std::vector<int64_t>{2, 7}));
  ASSERT_EQ(s.c.sizes(), (std::vector<int64_t>{2, 7}));
  Mlp mlp = std::dynamic_pointer_cast<MlpImpl>(init->named_children()["mlp"]);
  const auto full = mlp(x0);
  EXPECT_TRUE(torch::equal(s.h, full.slice(1, 0, 7)));
  EXPECT_TRUE(torch::equal(s.c, full.slice(1, 7, 14)));
}

}  // namespace
}  // namespace mdvae
