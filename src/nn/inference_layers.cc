#include "nn/inference_layers.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/error.h"

// The Fortran BLAS interface (every BLAS has it; LibTorch calls the same symbols, which the
// programs bind to OpenBLAS first: cmake/MdvaeTargets.cmake).
extern "C" {
void sgemv_(const char* trans, const int* m, const int* n, const float* alpha, const float* a, const int* lda,
            const float* x, const int* incx, const float* beta, float* y, const int* incy);
void sgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const float* alpha,
            const float* a, const int* lda, const float* b, const int* ldb, const float* beta, float* c,
            const int* ldc);
}

namespace mdvae {
namespace {

using ArrayMap = Eigen::Map<Eigen::ArrayXf>;

}  // namespace

std::pair<int64_t, int64_t> WorkShare::Range(int64_t n, int64_t align) const {
  const int64_t blocks = (n + align - 1) / align;
  const auto edge = [&](int r) { return std::min(n, blocks * r / size * align); };
  return {edge(rank), edge(rank + 1)};
}

InferenceLinear::InferenceLinear(const WeightArray& weight, const WeightArray& bias, int64_t first_column,
                                 int64_t columns) {
  if (weight.dim() != 2) throw MakeError("InferenceLinear", "weight must be 2-d, got ", weight.ShapeText());
  const int64_t cols = weight.size(1);
  const int64_t width = columns < 0 ? cols - first_column : columns;
  if (first_column < 0 || width <= 0 || first_column + width > cols) {
    throw MakeError("InferenceLinear", "columns [", first_column, ", ", first_column + width, ") outside [0, ", cols,
                    ")");
  }
  out_ = weight.size(0);
  in_ = width;
  if (weight.view != nullptr) {
    // A viewed weight stays where it is: BLAS reads a part of its columns with lda = cols.
    weight_ = weight.view + first_column;
    ldw_ = cols;
    keep_ = weight.keep;
  } else {
    auto own = std::make_shared<std::vector<float>>(static_cast<size_t>(out_ * in_));
    for (int64_t r = 0; r < out_; ++r) {
      std::copy_n(weight.values.data() + r * cols + first_column, in_, own->data() + r * in_);
    }
    weight_ = own->data();
    ldw_ = in_;
    keep_ = std::move(own);
  }
  if (!bias.empty()) {
    if (bias.numel() != out_) throw MakeError("InferenceLinear", "bias has ", bias.numel(), " entries, not ", out_);
    bias_ = bias.ToVector();
  }
}

void InferenceLinear::ApplyOutputs(const float* x, int64_t rows, int64_t ldx, float* y, int64_t ldy,
                                   bool accumulate, int64_t begin, int64_t end) const {
  const int64_t width = end - begin;
  if (rows <= 0 || width <= 0) return;
  y += begin;
  for (int64_t r = 0; r < rows; ++r) {
    ArrayMap row(y + r * ldy, width);
    if (!accumulate) row.setZero();
    if (!bias_.empty()) row += Eigen::Map<const Eigen::ArrayXf>(bias_.data() + begin, width);
  }
  if (rows == 1 && !half_.empty()) {
    HalfGemvAccumulate(half_.data() + begin * in_, width, in_, x, y);
    return;
  }
  // Row-major [out, in] is column-major [in, out]: y^T = W x^T is op(A) = A^T.
  const float one = 1.0f;
  const float* w = weight_ + begin * ldw_;
  const int in = static_cast<int>(in_), out = static_cast<int>(width), inc = 1, lw = static_cast<int>(ldw_);
  if (rows == 1) {
    // One row: the matrix-vector routine (sgemm packs the whole weight on every call).
    sgemv_("T", &in, &out, &one, w, &lw, x, &inc, &one, y, &inc);
    return;
  }
  const int n = static_cast<int>(rows), lx = static_cast<int>(ldx), ly = static_cast<int>(ldy);
  sgemm_("T", "N", &out, &n, &in, &one, w, &lw, x, &lx, &one, y, &ly);
}

void InferenceLinear::UseHalfPrecisionForOneRow() {
  // Rows gathered with memcpy: a viewed weight may be unaligned and strided.
  std::vector<float> rows(static_cast<size_t>(out_ * in_));
  for (int64_t r = 0; r < out_; ++r) {
    std::memcpy(rows.data() + r * in_, weight_ + r * ldw_, static_cast<size_t>(in_) * sizeof(float));
  }
  half_ = HalfFromFloats(rows.data(), static_cast<int64_t>(rows.size()));
}

InferenceGroupNormRelu::InferenceGroupNormRelu(const WeightArray& weight, const WeightArray& bias,
                                               int64_t groups, double eps)
    : groups_(groups), channels_(weight.numel()), eps_(static_cast<float>(eps)), weight_(weight.ToVector()),
      bias_(bias.ToVector()) {
  if (groups <= 0 || channels_ % groups != 0 || bias.numel() != channels_) {
    throw MakeError("InferenceGroupNormRelu", channels_, " channels in ", groups, " groups with ", bias.numel(),
                    " biases");
  }
}

void InferenceGroupNormRelu::Apply(float* x, int64_t rows, int64_t begin, int64_t end) const {
  const int64_t width = channels_ / groups_;
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t first = begin; first < end; first += width) {
      ArrayMap v(x + r * channels_ + first, width);
      // Biased variance and eps inside the root, as torch's group_norm.
      const float mean = v.mean();
      const float inv = 1.0f / std::sqrt((v - mean).square().mean() + eps_);
      const Eigen::Map<const Eigen::ArrayXf> w(weight_.data() + first, width), b(bias_.data() + first, width);
      v = ((v - mean) * inv * w + b).max(0.0f);
    }
  }
}

InferenceMlp::InferenceMlp(const NamedWeights& t, const std::string& prefix) {
  const auto get = [&](const std::string& name) -> const WeightArray& { return WeightNamed(t, prefix + name); };
  first_weight_ = get("hidden1.weight");
  first_bias_ = get("hidden1.bias");
  hidden1_ = InferenceLinear(first_weight_, first_bias_);
  hidden2_ = InferenceLinear(get("hidden2.weight"), get("hidden2.bias"));
  output_ = InferenceLinear(get("output.weight"), get("output.bias"));
  // torch::nn::GroupNorm's default eps; the group count is the MLP's (prior/mlp.h).
  norm1_ = InferenceGroupNormRelu(get("norm1.weight"), get("norm1.bias"), kInferenceMlpGroups, 1e-5);
  norm2_ = InferenceGroupNormRelu(get("norm2.weight"), get("norm2.bias"), kInferenceMlpGroups, 1e-5);
  const int64_t M = hidden1_.out();
  if (hidden2_.in() != M || hidden2_.out() != M || output_.in() != M || norm1_.channels() != M ||
      norm2_.channels() != M) {
    throw MakeError("InferenceMlp", "'", prefix, "': layers of ", M, " hidden units do not chain");
  }
}

InferenceLinear InferenceMlp::FirstLayerPart(int64_t first, int64_t width, bool with_bias) const {
  return InferenceLinear(first_weight_, with_bias ? first_bias_ : WeightArray(), first, width);
}

void InferenceMlp::UseHalfPrecisionForOneRow() {
  hidden1_.UseHalfPrecisionForOneRow();
  hidden2_.UseHalfPrecisionForOneRow();
  output_.UseHalfPrecisionForOneRow();
}

void InferenceMlp::Forward(const float* x, int64_t rows, float* y, float* first, float* second,
                           const WorkShare& share) const {
  const auto [begin, end] = HiddenRange(share);
  hidden1_.ApplyOutputs(x, rows, in(), first, hidden(), false, begin, end);
  share.Sync();
  FromFirstLayer(first, rows, y, second, share);
}

void InferenceMlp::FromFirstLayer(float* pre, int64_t rows, float* y, float* second, const WorkShare& share) const {
  const int64_t M = hidden();
  const auto [begin, end] = HiddenRange(share);
  // Each member normalises its own groups; the next layer reads every column.
  norm1_.Apply(pre, rows, begin, end);
  share.Sync();
  hidden2_.ApplyOutputs(pre, rows, M, second, M, false, begin, end);
  norm2_.Apply(second, rows, begin, end);
  share.Sync();
  const auto [o_begin, o_end] = share.Range(out());
  output_.ApplyOutputs(second, rows, M, y, out(), false, o_begin, o_end);
  share.Sync();
}

InferenceLstm::InferenceLstm(const WeightArray& weight_ih, const WeightArray& weight_hh,
                             const WeightArray& bias_ih, const WeightArray& bias_hh) {
  if (weight_ih.dim() != 2 || weight_hh.dim() != 2 || weight_ih.size(0) != 4 * weight_hh.size(1) ||
      weight_hh.size(0) != 4 * weight_hh.size(1)) {
    throw MakeError("InferenceLstm", "weights ", weight_ih.ShapeText(), " and ", weight_hh.ShapeText(),
                    " are not [4H, in] and [4H, H]");
  }
  hidden_ = weight_hh.size(1);
  input_ = InferenceLinear(weight_ih, !bias_ih.empty() && !bias_hh.empty() ? SumOf(bias_ih, bias_hh)
                                      : !bias_ih.empty()                    ? bias_ih
                                                                            : bias_hh);
  recurrent_ = InferenceLinear(weight_hh, WeightArray());
}

void InferenceLstm::UseHalfPrecisionForOneRow() {
  input_.UseHalfPrecisionForOneRow();
  recurrent_.UseHalfPrecisionForOneRow();
}

void InferenceLstm::InputGates(const float* x, int64_t rows, int64_t ldx, float* gates, const WorkShare& share) const {
  const auto [begin, end] = share.Range(4 * hidden_);
  input_.ApplyOutputs(x, rows, ldx, gates, 4 * hidden_, false, begin, end);
  share.Sync();
}

void InferenceLstm::Step(const float* h_prev, const float* c_prev, float* gates, int64_t batch, float* h, float* c,
                         const WorkShare& share, const float* x_t, int64_t ldx) const {
  const int64_t H = hidden_, G = 4 * H;
  // A member owns units [u0, u1): rows u0..u1 of each of the four gate blocks, so the cell
  // update needs no other member's gates.
  const auto [u0, u1] = share.Range(H, 8);
  const int64_t n = u1 - u0;
  for (int64_t k = 0; k < 4; ++k) {
    if (x_t != nullptr) input_.ApplyOutputs(x_t, batch, ldx, gates, G, false, k * H + u0, k * H + u1);
    recurrent_.ApplyOutputs(h_prev, batch, H, gates, G, true, k * H + u0, k * H + u1);
  }
  for (int64_t r = 0; r < batch && n > 0; ++r) {
    float* g = gates + r * G + u0;
    ArrayMap i(g, n), f(g + H, n), u(g + 2 * H, n), o(g + 3 * H, n);
    const Eigen::Map<const Eigen::ArrayXf> c_old(c_prev + r * H + u0, n);
    ArrayMap c_new(c + r * H + u0, n), h_new(h + r * H + u0, n);
    c_new = f.logistic() * c_old + i.logistic() * u.tanh();
    h_new = o.logistic() * c_new.tanh();
  }
  share.Sync();
}

}  // namespace mdvae
