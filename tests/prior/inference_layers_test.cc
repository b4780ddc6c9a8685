#include "nn/inference_layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <iostream>

#include "common/error.h"
#include "nn/half_gemv.h"
#include "prior/inference_weights.h"
#include "prior/mlp.h"
#include "test_support.h"

namespace mdvae {
namespace {

torch::Tensor FromBuffer(const std::vector<float>& v, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32).clone();
}

std::vector<float> ToBuffer(const torch::Tensor& t) {
  const auto c = t.contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

TEST(WorkShare, SplitsIntoAlignedContiguousBlocksThatCoverEverything) {
  for (int size : {1, 2, 3}) {
    int64_t next = 0;
    for (int rank = 0; rank < size; ++rank) {
      const auto [begin, end] = WorkShare{rank, size, nullptr}.Range(100, 8);
      EXPECT_EQ(begin, next);
      EXPECT_TRUE(begin % 8 == 0 || begin == 100);
      next = end;
    }
    EXPECT_EQ(next, 100);
  }
  // 13 blocks of 8 over 3 members: 4, 4, 5 blocks; the last one ends at 100, not 104.
  const WorkShare last{2, 3, nullptr};
  const std::pair<int64_t, int64_t> want(64, 100);
  EXPECT_EQ(last.Range(100, 8), want);
}

TEST(InferenceLinear, ColumnSlicesOutputRangesAndAccumulationMatchTorch) {
  torch::manual_seed(1);
  const auto w = torch::randn({12, 10}), b = torch::randn({12});
  for (int64_t rows : {1, 5}) {
    const auto x = torch::randn({rows, 4});
    // Columns 3..6 of the weight: the share of an input concatenated at offset 3.
    const InferenceLinear part(WeightArrayOf(w), WeightArrayOf(b), 3, 4);
    std::vector<float> y = ToBuffer(torch::full({rows, 12}, 2.0f));
    part.ApplyOutputs(ToBuffer(x).data(), rows, 4, y.data(), 12, true, 5, 9);  // outputs 5..8 only
    auto want = torch::full({rows, 12}, 2.0f);
    want.narrow(1, 5, 4).add_(torch::linear(x, w.narrow(1, 3, 4), b).narrow(1, 5, 4));
    EXPECT_LT((FromBuffer(y, {rows, 12}) - want).abs().max().item<double>(), 1e-5) << rows;
  }
}

// A weight viewed where it lies (the runtime's mapped checkpoint: unaligned, and a part of its
// columns read with the whole matrix's row stride) computes what a copy of it does, in the
// one-row, many-row and half-precision products.
TEST(InferenceLinear, AViewedUnalignedWeightMatchesACopiedOne) {
  torch::manual_seed(2);
  const auto w = torch::randn({12, 10}), b = torch::randn({12});
  const std::vector<float> values = ToBuffer(w);
  auto bytes = std::make_shared<std::vector<char>>(values.size() * sizeof(float) + 1);
  std::memcpy(bytes->data() + 1, values.data(), values.size() * sizeof(float));  // off by one byte
  WeightArray viewed;
  viewed.shape = {12, 10};
  viewed.view = reinterpret_cast<const float*>(bytes->data() + 1);
  viewed.keep = bytes;
  EXPECT_EQ(viewed.numel(), 120);
  EXPECT_EQ(viewed.ToVector(), values);
  InferenceLinear from_view(viewed, WeightArrayOf(b), 3, 4);
  InferenceLinear from_copy(WeightArrayOf(w), WeightArrayOf(b), 3, 4);
  for (bool half : {false, true}) {
    if (half) {
      from_view.UseHalfPrecisionForOneRow();
      from_copy.UseHalfPrecisionForOneRow();
    }
    for (int64_t rows : {1, 5}) {
      const std::vector<float> x = ToBuffer(torch::randn({rows, 4}));
      std::vector<float> got(static_cast<size_t>(rows * 12)), want(got.size());
      from_view.Apply(x.data(), rows, got.data());
      from_copy.Apply(x.data(), rows, want.data());
      EXPECT_EQ(got, want) << rows << " rows, half " << half;
      const auto exact = torch::linear(FromBuffer(x, {rows, 4}), w.narrow(1, 3, 4), b);
      EXPECT_LT((FromBuffer(got, {rows, 12}) - exact).abs().max().item<double>(), half ? 1e-2 : 1e-5);
    }
  }
}

TEST(HalfGemv, ConvertsAsIeeeBinary16RoundsToNearestEven) {
  const std::vector<float> v = {1.0f, -2.0f, 65504.0f, 65520.0f, 1e-8f, std::ldexp(1.0f, -24), std::ldexp(1.0f, -25),
                                1.0f + std::ldexp(1.0f, -11), 1.0f + 3 * std::ldexp(1.0f, -11), 0.1f, INFINITY};
  const std::vector<uint16_t> want = {0x3c00, 0xc000, 0x7bff, 0x7c00, 0x0000, 0x0001, 0x0000,
                                      0x3c00, 0x3c02, 0x2e66, 0x7c00};
  EXPECT_EQ(HalfFromFloats(v.data(), static_cast<int64_t>(v.size())), want);
  // Every finite half converts to float and back to itself.
  for (uint32_t h = 0; h < 0x10000; ++h) {
    if ((h & 0x7c00) == 0x7c00) continue;  // inf, NaN
    const float f = HalfToFloat(static_cast<uint16_t>(h));
    ASSERT_EQ(HalfFromFloats(&f, 1)[0], h) << h;
  }
  EXPECT_EQ(HalfToFloat(0x3555), 0.333251953125f);
}

TEST(HalfGemv, AccumulatesTheProductOfTheHalfWeights) {
  torch::manual_seed(7);
  // 7 rows (4 + a remainder of 3) of 37 inputs (two 16-lane blocks + a tail of 5).
  const std::vector<float> w = ToBuffer(torch::randn({7, 37})), x = ToBuffer(torch::randn({37}));
  const std::vector<uint16_t> h = HalfFromFloats(w.data(), 7 * 37);
  std::vector<std::string> kernels = HalfGemvKernelsHere();
  EXPECT_EQ(kernels.front(), HalfGemvKernelName());
  EXPECT_EQ(kernels.back(), "portable");
  std::cout << "[ half     ] kernels here: " << ::testing::PrintToString(kernels) << "\n";
  kernels.push_back("");  // the chosen one, through HalfGemvAccumulate
  for (const std::string& kernel : kernels) {
    SCOPED_TRACE(kernel);
    std::vector<float> y(7, 1.5f);
    if (kernel.empty()) {
      HalfGemvAccumulate(h.data(), 7, 37, x.data(), y.data());
    } else {
      HalfGemvAccumulateOn(kernel, h.data(), 7, 37, x.data(), y.data());
    }
    for (int r = 0; r < 7; ++r) {
      double want = 1.5, scale = 0;
      for (int i = 0; i < 37; ++i) {
        want += static_cast<double>(HalfToFloat(h[r * 37 + i])) * x[i];
        scale += std::abs(w[r * 37 + i] * x[i]);
      }
      EXPECT_NEAR(y[r], want, 1e-6 * scale + 1e-6) << r;
    }
  }
  std::vector<float> y(7);
  EXPECT_EQ(mdvae::testing::ErrorOf([&] { HalfGemvAccumulateOn("sse1", h.data(), 7, 37, x.data(), y.data()); }),
            "half gemv: no kernel 'sse1' on this CPU");
}

TEST(InferenceLinear, HalfPrecisionServesOneRowWithinItsRounding) {
  torch::manual_seed(8);
  const auto w = torch::randn({40, 24}), b = torch::randn({40});
  InferenceLinear full(WeightArrayOf(w), WeightArrayOf(b));
  InferenceLinear half = full;
  half.UseHalfPrecisionForOneRow();
  for (int64_t rows : {1, 3}) {
    const std::vector<float> x = ToBuffer(torch::randn({rows, 24}));
    std::vector<float> a(static_cast<size_t>(rows * 40)), c(a.size());
    full.Apply(x.data(), rows, a.data());
    half.Apply(x.data(), rows, c.data());
    double worst = 0, bound = 0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max<double>(worst, std::abs(a[i] - c[i]));
    // Each weight off by at most 2^-11 of itself: |sum w x| moves by at most 2^-11 sum |w x|.
    const auto wx = torch::matmul(torch::from_blob(const_cast<float*>(x.data()), {rows, 24}).abs(), w.abs().t());
    bound = wx.max().item<double>() * std::ldexp(1.0, -11);
    if (rows == 1) {
      EXPECT_GT(worst, 0.0);
      EXPECT_LT(worst, bound);
    } else {
      EXPECT_EQ(worst, 0.0);  // many rows keep the float32 product
    }
  }
}

TEST(InferenceMlp, MatchesTheLibTorchMlp) {
  torch::manual_seed(2);
  Mlp mlp(MlpOptions(7, 5).hidden(32));
  NamedWeights t;
  for (const auto& p : mlp->named_parameters()) t.emplace("head." + p.key(), WeightArrayOf(p.value()));
  const InferenceMlp copy(t, "head.");
  for (int64_t rows : {1, 6}) {
    const auto x = torch::randn({rows, 7}) * 3;
    std::vector<float> y(rows * 5), first(rows * 32), second(rows * 32);
    copy.Forward(ToBuffer(x).data(), rows, y.data(), first.data(), second.data());
    torch::NoGradGuard no_grad;
    EXPECT_LT((FromBuffer(y, {rows, 5}) - mlp->forward(x)).abs().max().item<double>(), 1e-5) << rows;
  }
}

TEST(InferenceLstm, StepMatchesLstmCellWithAndWithoutTheInputProduct) {
  torch::manual_seed(3);
  torch::nn::LSTMCell cell(6, 8);
  const InferenceLstm copy(WeightArrayOf(cell->weight_ih), WeightArrayOf(cell->weight_hh), WeightArrayOf(cell->bias_ih),
                          WeightArrayOf(cell->bias_hh));
  const int64_t B = 3;
  const auto x = torch::randn({B, 6}), h = torch::randn({B, 8}), c = torch::randn({B, 8});
  torch::NoGradGuard no_grad;
  const auto [h_ref, c_ref] = cell(x, std::make_tuple(h, c));
  for (bool fused : {false, true}) {
    std::vector<float> gates(B * 32), h_out(B * 8), c_out = ToBuffer(c);
    const std::vector<float> x_buf = ToBuffer(x), h_buf = ToBuffer(h);
    if (!fused) copy.InputGates(x_buf.data(), B, 6, gates.data());
    copy.Step(h_buf.data(), c_out.data(), gates.data(), B, h_out.data(), c_out.data(), {},
              fused ? x_buf.data() : nullptr, 6);
    EXPECT_LT((FromBuffer(h_out, {B, 8}) - h_ref).abs().max().item<double>(), 1e-6) << fused;
    EXPECT_LT((FromBuffer(c_out, {B, 8}) - c_ref).abs().max().item<double>(), 1e-6) << fused;
  }
}

TEST(InferenceLinear, RefusesColumnsOutsideTheWeight) {
  EXPECT_THROW(InferenceLinear(WeightArrayOf(torch::zeros({4, 6})), WeightArray(), 4, 3), Error);
  EXPECT_THROW(InferenceLinear(WeightArrayOf(torch::zeros({4, 6})), WeightArrayOf(torch::zeros({5}))), Error);
}

}  // namespace
}  // namespace mdvae
