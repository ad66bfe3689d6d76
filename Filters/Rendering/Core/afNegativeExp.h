/**
 * @file afNegativeExp.h
 * @brief The compositing's exponential: a segment's transmittance exp(-tau ds) in single
 * precision, the same bits from the scalar function and from the eight-lane AVX2 one, so that an
 * image does not depend on the kernel that made it. Every compositing loop uses it (the plain
 * kernel, the general rows, the fused path's Shaded lanes).
 *
 * exp(x) = 2^n exp(r), n = round(x log2 e), r = x - n ln 2 in two parts (Cody and Waite), and
 * exp(r) on |r| <= ln 2 / 2 by the minimax polynomial of the Cephes library's expf: relative error
 * below 2e-7 for x <= 0. Below -87 (2^-125, still a normal number) x is clamped.
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define AF_NEGATIVE_EXP_AVX2 1
#include <immintrin.h>
#endif

namespace af
{
namespace negative_exp
{
constexpr float Log2E = 1.44269504088896341f;
constexpr float Ln2High = 0.693359375f;
constexpr float Ln2Low = -2.12194440e-4f;
constexpr float Lowest = -87.0f;
constexpr float Poly[6] = { 1.9875691500e-4f, 1.3981999507e-3f, 8.3334519073e-3f,
                            4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f };
} // namespace negative_exp

/// exp(x) for x <= 0 in single precision (relative error below 2e-7).
inline float NegativeExp(float x)
{
  using namespace negative_exp;
  x = std::max(x, Lowest);
  const float n = std::floor(x * Log2E + 0.5f);
  float r = x - n * Ln2High;
  r = r - n * Ln2Low;
  float p = Poly[0];
  for (int q = 1; q < 6; ++q)
  {
    p = p * r + Poly[q];
  }
  const float y = p * r * r + r + 1.0f;
  const std::uint32_t bits = static_cast<std::uint32_t>(static_cast<int>(n) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return y * scale;
}

#ifdef AF_NEGATIVE_EXP_AVX2
/// NegativeExp of eight lanes, the same bits lane by lane (AVX2 without fused multiply-add; call
/// only where the processor has AVX2).
__attribute__((target("avx2"))) inline __m256 NegativeExp8(__m256 x)
{
  using namespace negative_exp;
  x = _mm256_max_ps(x, _mm256_set1_ps(Lowest));
  const __m256 n = _mm256_floor_ps(
    _mm256_add_ps(_mm256_mul_ps(x, _mm256_set1_ps(Log2E)), _mm256_set1_ps(0.5f)));
  __m256 r = _mm256_sub_ps(x, _mm256_mul_ps(n, _mm256_set1_ps(Ln2High)));
  r = _mm256_sub_ps(r, _mm256_mul_ps(n, _mm256_set1_ps(Ln2Low)));
  __m256 p = _mm256_set1_ps(Poly[0]);
  for (int q = 1; q < 6; ++q)
  {
    p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(Poly[q]));
  }
  const __m256 y = _mm256_add_ps(
    _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(p, r), r), r), _mm256_set1_ps(1.0f));
  const __m256i bits =
    _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(y, _mm256_castsi256_ps(bits));
}
#endif
} // namespace af
