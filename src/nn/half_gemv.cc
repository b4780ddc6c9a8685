#include "nn/half_gemv.h"

#include <cmath>
#include <cstring>

#include "common/error.h"

#if defined(__x86_64__) || defined(__i386__)
#if defined(__GNUC__) && !defined(__clang__)
// GCC 12's own AVX-512 conversion intrinsics start from _mm512_undefined_ps and warn about it
// (a known false positive of its headers), once per call site.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <cpuid.h>
#include <immintrin.h>
#define MDVAE_HALF_X86 1
#endif

namespace mdvae {
namespace {

// IEEE 754 binary32 -> binary16, round to nearest even; what F16C's vcvtps2ph does with
// rounding mode 0, written out so that machines without it store the same bits.
uint16_t FloatToHalf(float f) {
  uint32_t x;
  std::memcpy(&x, &f, 4);
  const uint32_t sign = (x >> 16) & 0x8000u;
  const uint32_t abs = x & 0x7fffffffu;
  if (abs >= 0x7f800000u) return static_cast<uint16_t>(sign | (abs > 0x7f800000u ? 0x7e00u : 0x7c00u));  // NaN, inf
  if (abs >= 0x477ff000u) return static_cast<uint16_t>(sign | 0x7c00u);  // rounds beyond 65504: inf
  if (abs < 0x38800000u) {  // below 2^-14: a subnormal half (or zero)
    if (abs < 0x33000000u) return static_cast<uint16_t>(sign);  // under half the smallest subnormal
    const uint32_t mantissa = (abs & 0x7fffffu) | 0x800000u;
    const int shift = 126 - static_cast<int>(abs >> 23);  // 14 + 112 - exponent, so 14..24
    const uint32_t kept = mantissa >> shift, rest = mantissa & ((1u << shift) - 1), half = 1u << (shift - 1);
    return static_cast<uint16_t>(sign | (kept + (rest > half || (rest == half && (kept & 1u)))));
  }
  const uint32_t rebased = abs - (112u << 23);  // exponent 127 -> 15
  const uint32_t kept = rebased >> 13, rest = rebased & 0x1fffu;
  return static_cast<uint16_t>(sign | (kept + (rest > 0x1000u || (rest == 0x1000u && (kept & 1u)))));
}

void PortableGemv(const uint16_t* w, int64_t rows, int64_t in, const float* x, float* y) {
  for (int64_t r = 0; r < rows; ++r) {
    float sum = 0.0f;
    for (int64_t i = 0; i < in; ++i) sum += HalfToFloat(w[r * in + i]) * x[i];
    y[r] += sum;
  }
}

#ifdef MDVAE_HALF_X86
// Four rows at a time against one load of x (16 lanes), the tail of each row in scalar.
__attribute__((target("avx512f"))) void Avx512Gemv(const uint16_t* w, int64_t rows, int64_t in, const float* x,
                                                   float* y) {
  const int64_t body = in / 16 * 16;
  int64_t r = 0;
  for (; r + 4 <= rows; r += 4) {
    const uint16_t* w0 = w + r * in;
    __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (int64_t i = 0; i < body; i += 16) {
      // (Spelled out: a lambda would not inherit the function's target.)
      const __m512 xv = _mm512_loadu_ps(x + i);
      a0 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w0 + i))), xv, a0);
      a1 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w0 + in + i))), xv, a1);
      a2 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w0 + 2 * in + i))), xv, a2);
      a3 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(w0 + 3 * in + i))), xv, a3);
    }
    float s[4] = {_mm512_reduce_add_ps(a0), _mm512_reduce_add_ps(a1), _mm512_reduce_add_ps(a2),
                  _mm512_reduce_add_ps(a3)};
    for (int64_t k = 0; k < 4; ++k) {
      for (int64_t i = body; i < in; ++i) s[k] += HalfToFloat(w0[k * in + i]) * x[i];
      y[r + k] += s[k];
    }
  }
  PortableGemv(w + r * in, rows - r, in, x, y + r);
}

__attribute__((target("avx2,fma,f16c"))) float Sum8(__m256 v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}

__attribute__((target("avx2,fma,f16c"))) void Avx2Gemv(const uint16_t* w, int64_t rows, int64_t in, const float* x,
                                                       float* y) {
  const int64_t body = in / 8 * 8;
  int64_t r = 0;
  for (; r + 4 <= rows; r += 4) {
    const uint16_t* w0 = w + r * in;
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (int64_t i = 0; i < body; i += 8) {
      const __m256 xv = _mm256_loadu_ps(x + i);
      a0 = _mm256_fmadd_ps(_mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w0 + i))), xv, a0);
      a1 = _mm256_fmadd_ps(_mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w0 + in + i))), xv, a1);
      a2 = _mm256_fmadd_ps(_mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w0 + 2 * in + i))), xv, a2);
      a3 = _mm256_fmadd_ps(_mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w0 + 3 * in + i))), xv, a3);
    }
    float s[4] = {Sum8(a0), Sum8(a1), Sum8(a2), Sum8(a3)};
    for (int64_t k = 0; k < 4; ++k) {
      for (int64_t i = body; i < in; ++i) s[k] += HalfToFloat(w0[k * in + i]) * x[i];
      y[r + k] += s[k];
    }
  }
  PortableGemv(w + r * in, rows - r, in, x, y + r);
}
#endif

using GemvKernel = void (*)(const uint16_t*, int64_t, int64_t, const float*, float*);

struct Choice {
  GemvKernel kernel;
  const char* name;
};

// The kernels this CPU runs, fastest first.
std::vector<Choice> Available() {
  std::vector<Choice> out;
#ifdef MDVAE_HALF_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) out.push_back({Avx512Gemv, "avx512f"});
  // F16C by CPUID leaf 1 (ECX bit 29): clang's __builtin_cpu_supports does not know it. The
  // AVX2 check also covers the OS saving the AVX state, which F16C needs too.
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  const bool f16c = __get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx & (1u << 29)) != 0;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && f16c) out.push_back({Avx2Gemv, "avx2"});
#endif
  out.push_back({PortableGemv, "portable"});
  return out;
}

const Choice& Chosen() {
  static const Choice chosen = Available().front();
  return chosen;
}

}  // namespace

float HalfToFloat(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
  uint32_t bits;
  if (exponent == 0x1fu) {
    bits = sign | 0x7f800000u | (mantissa << 13);  // inf, NaN
  } else if (exponent != 0) {
    bits = sign | ((exponent + 112u) << 23) | (mantissa << 13);
  } else {
    // Zero or a subnormal half: mantissa x 2^-24, exact in float32.
    const float v = std::ldexp(static_cast<float>(mantissa), -24);
    return sign ? -v : v;
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

std::vector<uint16_t> HalfFromFloats(const float* values, int64_t count) {
  std::vector<uint16_t> out(static_cast<size_t>(count));
  for (int64_t i = 0; i < count; ++i) out[i] = FloatToHalf(values[i]);
  return out;
}

void HalfGemvAccumulate(const uint16_t* w, int64_t rows, int64_t in, const float* x, float* y) {
  if (rows <= 0 || in <= 0) return;
  Chosen().kernel(w, rows, in, x, y);
}

const char* HalfGemvKernelName() { return Chosen().name; }

bool HalfGemvIsVectorised() { return Chosen().kernel != PortableGemv; }

std::vector<std::string> HalfGemvKernelsHere() {
  std::vector<std::string> names;
  for (const Choice& c : Available()) names.push_back(c.name);
  return names;
}

void HalfGemvAccumulateOn(const std::string& kernel, const uint16_t* w, int64_t rows, int64_t in, const float* x,
                          float* y) {
  for (const Choice& c : Available()) {
    if (kernel == c.name) {
      if (rows > 0 && in > 0) c.kernel(w, rows, in, x, y);
      return;
    }
  }
  throw Error("half gemv", "no kernel '" + kernel + "' on this CPU");
}

}  // namespace mdvae
