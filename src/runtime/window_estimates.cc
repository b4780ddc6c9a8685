#include "runtime/window_estimates.h"

#include <algorithm>

#include "common/error.h"
#include "kernels/state_joints.h"
#include "kernels/state_layout.h"

namespace mdvae {

WindowEstimateArrays RunWindowArrays(const RegressionNetwork& network, const RestJointBasis& basis,
                                     const WindowArrays& w, double decoder_variance_cm2, bool per_frame,
                                     int64_t batch_size, int threads) {
  const RegressionNetworkConfig& c = network.config();
  constexpr int64_t D = StateLayout::kDim, C = 66, J = 22;
  if (c.state_dim != D || c.observation_dim != C) {
    throw MakeError("denoise", "the network reads states of ", c.state_dim, " and observations of ",
                    c.observation_dim, " values, the runtime ", D, " and ", C);
  }
  const int64_t count = w.count, L = w.length, T = L - 1;
  if (L < 2) throw MakeError("denoise", "windows must be [B, L >= 2, ...] with T >= 1");
  WindowEstimateArrays e;
  e.count = count;
  e.length = L;
  e.states.resize(static_cast<size_t>(count * L * D));
  e.decoded.resize(static_cast<size_t>(count * L * C));
  e.variance.resize(static_cast<size_t>(count * L * J));
  if (per_frame) e.fused.resize(static_cast<size_t>(count * L * C));
  const int64_t passes = (count + std::max<int64_t>(1, batch_size) - 1) / std::max<int64_t>(1, batch_size);
  const int64_t per_pass = (count + passes - 1) / passes;
  const float dv = static_cast<float>(decoder_variance_cm2);
  for (int64_t s = 0; s < count; s += per_pass) {
    const int64_t len = std::min<int64_t>(per_pass, count - s);
    const RegressionOutputs out = network.Forward(w.states.data() + s * L * D, w.y.data() + s * L * C,
                                                  w.mask.data() + s * L * C, len, L, threads);
    // x = [x0 | mu_x] per window, frames 0..T.
    float* x = e.states.data() + s * L * D;
    for (int64_t b = 0; b < len; ++b) {
      std::copy_n(out.x0.data() + b * D, D, x + b * L * D);
      std::copy_n(out.mu_x.data() + b * T * D, T * D, x + (b * L + 1) * D);
    }
    // M_beta in float64 on the float32 states, kept in float32 (StateJointsCm's dtype).
    const std::vector<double> x64(x, x + len * L * D);
    // One betas row per window (a zero row for the mean shape, which adds nothing).
    const std::vector<double> betas(w.window_betas.begin() + s * w.betas,
                                    w.window_betas.begin() + (s + len) * w.betas);
    std::vector<double> m(static_cast<size_t>(len * L * C));
    StateJointFrames(basis, x64.data(), len * L, betas.data(), len, w.betas, m.data());
    float* dec = e.decoded.data() + s * L * C;
    for (size_t i = 0; i < m.size(); ++i) dec[i] = static_cast<float>(m[i]);
    // E[v] of IG(alpha, beta) in cm^2, then its mean over x, y, z per joint.
    const int64_t rows = len * L;
    float* var = e.variance.data() + s * L * J;
    for (int64_t r = 0; r < rows; ++r) {
      for (int64_t j = 0; j < J; ++j) {
        float sum = 0.0f;
        for (int d = 0; d < 3; ++d) {
          const int64_t i = r * C + 3 * j + d;
          const float v = out.beta[i] / (out.alpha[i] - 1.0f);
          sum += v;
          if (per_frame) {
            const float y = w.y[s * L * C + i], mk = w.mask[s * L * C + i];
            e.fused[s * L * C + i] = mk > 0 ? (v * dec[i] + dv * y) / (v + dv) : dec[i];
          }
        }
        var[r * J + j] = sum / 3.0f;
      }
    }
  }
  return e;
}

}  // namespace mdvae
