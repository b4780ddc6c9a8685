// Frozen float32 copies of the networks' layers for inference without LibTorch: a Linear, the
// seed's MLP (Linear -> GroupNorm(16) -> ReLU, twice, then Linear) and an LSTM cell, computed
// with BLAS (sgemv for one row, sgemm for many) and Eigen loops on caller-owned buffers.
// Why: one 1-s clip through the denoiser is ~600 small layer calls in sequence; LibTorch
// spends more time dispatching and allocating for each than the arithmetic takes (the bare
// cpu-size forward took 7 ms of a 11 ms clip). These classes hold no state between calls, so
// one copy may serve many threads at once. Row-major buffers throughout: row r of a
// [rows, n] buffer starts at r * stride. LibTorch-free: built from WeightArrays
// (nn/weight_array.h), which prior/inference_weights.h makes from LibTorch modules and the
// runtime reads from a checkpoint.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/thread_team.h"
#include "nn/half_gemv.h"
#include "nn/weight_array.h"

namespace mdvae {

// prior/mlp.h's GroupNorm group count (the seed's MLP).
constexpr int64_t kInferenceMlpGroups = 16;

// One member's share of a layer when a ThreadTeam splits it: contiguous blocks of the outputs
// (whole GroupNorm groups, whole LSTM units), then a barrier. The default is the whole layer
// on one thread (no barrier).
struct WorkShare {
  int rank = 0, size = 1;
  ThreadTeam* team = nullptr;
  // This member's part [begin, end) of n outputs, in blocks of `align`.
  std::pair<int64_t, int64_t> Range(int64_t n, int64_t align = 1) const;
  void Sync() const {
    if (team != nullptr) team->Barrier();
  }
};

class InferenceLinear {
 public:
  InferenceLinear() = default;
  // weight [out, in] and bias [out] (or undefined); only the columns [first_column,
  // first_column + columns) of weight when columns >= 0 (a part of a concatenated input).
  InferenceLinear(const WeightArray& weight, const WeightArray& bias, int64_t first_column = 0,
                  int64_t columns = -1);

  // y = x W^T + b (accumulate: y += x W^T + b) for `rows` rows; x rows are ldx apart, y rows ldy.
  void Apply(const float* x, int64_t rows, int64_t ldx, float* y, int64_t ldy, bool accumulate = false) const {
    ApplyOutputs(x, rows, ldx, y, ldy, accumulate, 0, out_);
  }
  void Apply(const float* x, int64_t rows, float* y, bool accumulate = false) const {
    Apply(x, rows, in_, y, out_, accumulate);
  }
  // Only the output columns [begin, end) of y (a share of the work for one thread).
  void ApplyOutputs(const float* x, int64_t rows, int64_t ldx, float* y, int64_t ldy, bool accumulate,
                    int64_t begin, int64_t end) const;

  // One-row products (a clip's recurrent steps) from then on read a half-precision copy of the
  // weights (nn/half_gemv.h: half the bytes to stream, each weight rounded by up to 2^-11
  // relative); products of many rows keep the float32 weights.
  void UseHalfPrecisionForOneRow();

  int64_t in() const { return in_; }
  int64_t out() const { return out_; }

 private:
  int64_t in_ = 0, out_ = 0;
  // [out, in] row-major, rows ldw_ apart: a view of a checkpoint's mapped weight (ldw_ the whole
  // matrix's width, for a part of its columns) or a copy of its own (ldw_ = in_); keep_ holds
  // either, so copies of the layer share them.
  const float* weight_ = nullptr;
  int64_t ldw_ = 0;
  std::shared_ptr<const void> keep_;
  std::vector<float> bias_;    // [out] or empty
  std::vector<uint16_t> half_;  // weight_ in binary16, when UseHalfPrecisionForOneRow was called
};

// GroupNorm(groups) with its affine weight and bias, then ReLU, in place on [rows, channels].
class InferenceGroupNormRelu {
 public:
  InferenceGroupNormRelu() = default;
  InferenceGroupNormRelu(const WeightArray& weight, const WeightArray& bias, int64_t groups, double eps);
  // Channels [begin, end) only (whole groups).
  void Apply(float* x, int64_t rows, int64_t begin, int64_t end) const;
  int64_t group_width() const { return channels_ / groups_; }
  int64_t channels() const { return channels_; }

 private:
  int64_t groups_ = 0, channels_ = 0;
  float eps_ = 1e-5f;
  std::vector<float> weight_, bias_;
};

// prior/mlp.h's Mlp, read from the weights named prefix + "hidden1.weight" etc.
class InferenceMlp {
 public:
  InferenceMlp() = default;
  InferenceMlp(const NamedWeights& weights, const std::string& prefix);

  // x [rows, in] -> y [rows, out]; first and second are [rows, hidden] work buffers (shared
  // by the team when split). Returns after the share's last barrier: y is complete.
  void Forward(const float* x, int64_t rows, float* y, float* first, float* second,
               const WorkShare& share = {}) const;
  // The rest of Forward from the first layer's complete output pre [rows, hidden] (overwritten).
  void FromFirstLayer(float* pre, int64_t rows, float* y, float* second, const WorkShare& share = {}) const;
  // This member's columns of the first layer's output (whole GroupNorm groups).
  std::pair<int64_t, int64_t> HiddenRange(const WorkShare& share) const {
    return share.Range(hidden(), norm1_.group_width());
  }
  // Columns [first, first + width) of the first layer (with its bias when with_bias), for an
  // input that is a concatenation (prior/mlp.h FirstLayerPart).
  InferenceLinear FirstLayerPart(int64_t first, int64_t width, bool with_bias) const;
  // InferenceLinear::UseHalfPrecisionForOneRow for each of its layers.
  void UseHalfPrecisionForOneRow();

  int64_t in() const { return hidden1_.in(); }
  int64_t hidden() const { return hidden1_.out(); }
  int64_t out() const { return output_.out(); }

 private:
  WeightArray first_weight_, first_bias_;  // kept for FirstLayerPart
  InferenceLinear hidden1_, hidden2_, output_;
  InferenceGroupNormRelu norm1_, norm2_;
};

// An LSTM cell (gate order i, f, g, o as torch::nn::LSTMCell), its two biases folded into
// the input product. weight_ih [4H, in], weight_hh [4H, H].
class InferenceLstm {
 public:
  InferenceLstm() = default;
  // Either bias may be empty (absent).
  InferenceLstm(const WeightArray& weight_ih, const WeightArray& weight_hh, const WeightArray& bias_ih,
                const WeightArray& bias_hh);

  // gates [rows, 4H] = x W_ih^T + b_ih + b_hh: every step's input product at once (x rows
  // ldx apart). Returns after the share's barrier.
  void InputGates(const float* x, int64_t rows, int64_t ldx, float* gates, const WorkShare& share = {}) const;
  // One step for `batch` rows: gates (the step's input gates, overwritten) += h_prev W_hh^T,
  // then c = s(f) c_prev + s(i) tanh(g), h = s(o) tanh(c). x_t (rows ldx apart), when given,
  // adds its input product first (gates then need no prior content). A member computes its
  // own units; returns after the share's barrier. h may alias h_prev only on one thread.
  void Step(const float* h_prev, const float* c_prev, float* gates, int64_t batch, float* h, float* c,
            const WorkShare& share = {}, const float* x_t = nullptr, int64_t ldx = 0) const;

  // InferenceLinear::UseHalfPrecisionForOneRow for both products: a batch of one clip's steps.
  void UseHalfPrecisionForOneRow();

  int64_t in() const { return input_.in(); }
  int64_t hidden() const { return hidden_; }

 private:
  int64_t hidden_ = 0;
  InferenceLinear input_, recurrent_;
};

}  // namespace mdvae
