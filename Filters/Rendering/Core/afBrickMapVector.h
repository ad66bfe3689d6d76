/**
 * @file afBrickMapVector.h
 * @brief BrickMap::At for eight lanes at once (AVX2), for the kernels that read the bricks eight
 * samples at a time (afBrickMap.cxx, afShadedLanes.cxx). Include only where AF_BRICK_VECTOR is
 * defined below (GCC or Clang on x86), from functions compiled for AVX2.
 */
#pragma once

#include "afBrickMap.h"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define AF_BRICK_VECTOR 1
#include <immintrin.h>

namespace af
{
/// BrickMap::At of eight lanes' index floors f[0 .. 2] (x, y, z; each in [0, n - 2]).
__attribute__((target("avx2"))) inline __m256i BrickOffsets8(const BrickMap& bricks,
                                                             const __m256i f[3])
{
  constexpr int S = BrickMap::Stored;
  const __m256i local = _mm256_set1_epi32(BrickMap::Size - 1);
  __m256i brick = _mm256_srli_epi32(f[2], BrickMap::Shift);
  brick = _mm256_add_epi32(_mm256_mullo_epi32(brick, _mm256_set1_epi32(bricks.Bricks[1])),
                           _mm256_srli_epi32(f[1], BrickMap::Shift));
  brick = _mm256_add_epi32(_mm256_mullo_epi32(brick, _mm256_set1_epi32(bricks.Bricks[0])),
                           _mm256_srli_epi32(f[0], BrickMap::Shift));
  __m256i at = _mm256_mullo_epi32(brick, _mm256_set1_epi32(S * S * S));
  at = _mm256_add_epi32(at, _mm256_and_si256(f[0], local));
  at = _mm256_add_epi32(at,
                        _mm256_mullo_epi32(_mm256_and_si256(f[1], local), _mm256_set1_epi32(S)));
  return _mm256_add_epi32(
    at, _mm256_mullo_epi32(_mm256_and_si256(f[2], local), _mm256_set1_epi32(S * S)));
}
} // namespace af
#endif
