// Matrix-vector products on half-precision (IEEE binary16) weights with float32 inputs and
// sums: the one-row products of a recurrent network's steps (nn/inference_layers.h), where the
// time goes into reading the weights, not into arithmetic. Why: a streamed frame
// (runtime/streaming_denoiser.h) runs one window of one clip, ~120 LSTM steps whose 1 MB
// float32 recurrent matrices do not stay in a 1 MB L2 cache, so every step streams its matrix
// from L3; at half the bytes each matrix stays in L2 for its 30 steps (measured on the
// development machine: the 120 steps 2.4 times faster than OpenBLAS's sgemv on float32).
// OpenBLAS (Debian's 0.3.21) has no half-precision routine, so the kernels are here: AVX-512F
// or AVX2 + F16C + FMA, chosen once at run time, and a portable loop elsewhere. A weight's
// relative rounding is 2^-11 (4.9e-4); the sums are float32.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

// binary16 bit patterns, round to nearest even (overflow to +-inf, as the hardware converts).
std::vector<uint16_t> HalfFromFloats(const float* values, int64_t count);
float HalfToFloat(uint16_t h);

// y[r] += sum_i w[r * in + i] * x[i] for r in [0, rows): w is [rows, in] row-major halves.
void HalfGemvAccumulate(const uint16_t* w, int64_t rows, int64_t in, const float* x, float* y);

// Which kernel HalfGemvAccumulate runs here: "avx512f", "avx2" or "portable". The portable
// loop converts each weight in scalar code and is slower than float32 BLAS: callers that use
// half precision for speed ask HalfGemvIsVectorised first.
const char* HalfGemvKernelName();
bool HalfGemvIsVectorised();

// The kernels this CPU can run ("avx512f", "avx2", "portable": the chosen one first), and
// HalfGemvAccumulate on a given one of them, so that a test can hold each to the others.
// Throws mdvae::Error("half gemv: ...") for a kernel this CPU cannot run.
std::vector<std::string> HalfGemvKernelsHere();
void HalfGemvAccumulateOn(const std::string& kernel, const uint16_t* w, int64_t rows, int64_t in, const float* x,
                          float* y);

}  // namespace mdvae
