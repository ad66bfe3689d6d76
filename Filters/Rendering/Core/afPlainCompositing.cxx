#include "afPlainCompositing.h"

#include "afAvx2.h"
#include "afNegativeExp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define AF_PLAIN_AVX2 1
#include <immintrin.h>
#endif

namespace af
{
namespace
{
/// The table index of a scalar, clamped to the table; NaN reads as entry 0.
inline float TableIndex(float s, const PlainTable& table)
{
  float t = (s - table.Lowest) * table.ToIndex;
  t = t > 0.0f ? t : 0.0f;
  const float last = static_cast<float>(table.Entries - 1);
  return t < last ? t : last;
}

template <bool Lit>
int ScalarRow(const float* row, int begin, int count, const PlainTable& table, float zeroBelow,
              float zeroFrom, const float* exponent, float termination, const PlainState& s,
              const float* light)
{
  int terminated = 0;
  const float* packed = table.Packed;
  for (int i = begin; i < count; ++i)
  {
    if (!(s.T[i] >= termination))
    {
      continue;
    }
    const float t = TableIndex(row[i], table);
    if (!(t > zeroBelow && t < zeroFrom))
    {
      continue;
    }
    const int e = std::min(static_cast<int>(t), table.Entries - 2);
    const float f = t - static_cast<float>(e);
    const float* lo = packed + 4 * static_cast<std::size_t>(e);
    const float tau = lo[0] + f * (lo[4] - lo[0]);
    const float through = NegativeExp(-tau * exponent[i]);
    const float weight = s.T[i] * (1.0f - through);
    if (table.Colour)
    {
      const float lit = Lit ? weight * light[i] : weight;
      s.R[i] += lit * (lo[1] + f * (lo[5] - lo[1]));
      s.G[i] += lit * (lo[2] + f * (lo[6] - lo[2]));
      s.B[i] += lit * (lo[3] + f * (lo[7] - lo[3]));
    }
    s.A[i] += weight;
    s.T[i] *= through;
    terminated += s.T[i] < termination ? 1 : 0;
  }
  return terminated;
}

#ifdef AF_PLAIN_AVX2
/// Linear interpolation between the gathered entries e and e + 1 at offset `at` of each.
__attribute__((target("avx2"))) inline __m256 Lookup8(const float* packed, __m256i index,
                                                           int at, __m256 f)
{
  const __m256 lo = _mm256_i32gather_ps(packed + at, index, 4);
  const __m256 hi = _mm256_i32gather_ps(packed + at + 4, index, 4);
  return _mm256_add_ps(lo, _mm256_mul_ps(f, _mm256_sub_ps(hi, lo)));
}

/// Lookup8 of all four channels (tau, r, g, b): each lane's entries e and e + 1 are eight
/// neighbouring floats, read with one load and transposed into the channels (eight loads and 24
/// shuffles where the gathers would fetch 64 elements); the same arithmetic as Lookup8.
__attribute__((target("avx2"))) inline void LookupAll8(const float* packed, __m256i index, __m256 f,
                                                       __m256 channel[4])
{
  alignas(32) int at[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(at), index);
  __m256 r[8];
  for (int l = 0; l < 8; ++l)
  {
    r[l] = _mm256_loadu_ps(packed + at[l]); // entry e's tau r g b, then entry e + 1's
  }
  __m256 t[8], u[8];
  for (int q = 0; q < 4; ++q)
  {
    t[2 * q] = _mm256_unpacklo_ps(r[2 * q], r[2 * q + 1]);
    t[2 * q + 1] = _mm256_unpackhi_ps(r[2 * q], r[2 * q + 1]);
  }
  for (int h = 0; h < 2; ++h) // lanes 0-3, then 4-7
  {
    const __m256* a = t + 4 * h;
    u[4 * h + 0] = _mm256_shuffle_ps(a[0], a[2], _MM_SHUFFLE(1, 0, 1, 0));
    u[4 * h + 1] = _mm256_shuffle_ps(a[0], a[2], _MM_SHUFFLE(3, 2, 3, 2));
    u[4 * h + 2] = _mm256_shuffle_ps(a[1], a[3], _MM_SHUFFLE(1, 0, 1, 0));
    u[4 * h + 3] = _mm256_shuffle_ps(a[1], a[3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int c = 0; c < 4; ++c)
  {
    const __m256 lo = _mm256_permute2f128_ps(u[c], u[4 + c], 0x20);
    const __m256 hi = _mm256_permute2f128_ps(u[c], u[4 + c], 0x31);
    channel[c] = _mm256_add_ps(lo, _mm256_mul_ps(f, _mm256_sub_ps(hi, lo)));
  }
}

// The kernels target AVX2 without FMA, so no multiplication and addition fuse: the lanes compute
// exactly what ScalarRow computes.
template <bool Lit>
__attribute__((target("avx2"))) int VectorRow(const float* row, int count, const PlainTable& table,
                                              float zeroBelow, float zeroFrom,
                                              const float* exponent, float termination,
                                              const PlainState& s, const float* light, int& done)
{
  const __m256 lowest = _mm256_set1_ps(table.Lowest), toIndex = _mm256_set1_ps(table.ToIndex);
  const __m256 last = _mm256_set1_ps(static_cast<float>(table.Entries - 1));
  const __m256 below = _mm256_set1_ps(zeroBelow), from = _mm256_set1_ps(zeroFrom);
  const __m256 term = _mm256_set1_ps(termination), one = _mm256_set1_ps(1.0f);
  const __m256i lastEntry = _mm256_set1_epi32(table.Entries - 2);
  int terminated = 0, i = 0;
  for (; i + 8 <= count; i += 8)
  {
    const __m256 T = _mm256_loadu_ps(s.T + i);
    const __m256 active = _mm256_cmp_ps(T, term, _CMP_GE_OQ);
    if (_mm256_movemask_ps(active) == 0)
    {
      continue;
    }
    __m256 t = _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(row + i), lowest), toIndex);
    t = _mm256_min_ps(_mm256_max_ps(t, _mm256_setzero_ps()), last);
    const __m256 live = _mm256_and_ps(
      active, _mm256_and_ps(_mm256_cmp_ps(t, below, _CMP_GT_OQ), _mm256_cmp_ps(t, from, _CMP_LT_OQ)));
    if (_mm256_movemask_ps(live) == 0)
    {
      continue;
    }
    const __m256i e = _mm256_min_epi32(_mm256_cvttps_epi32(t), lastEntry);
    const __m256 f = _mm256_sub_ps(t, _mm256_cvtepi32_ps(e));
    const __m256i index = _mm256_slli_epi32(e, 2);
    __m256 looked[4] = { _mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps(),
                         _mm256_setzero_ps() };
    if (table.Colour)
    {
      LookupAll8(table.Packed, index, f, looked);
    }
    else
    {
      looked[0] = Lookup8(table.Packed, index, 0, f);
    }
    const __m256 tau = looked[0];
    const __m256 through =
      NegativeExp8(_mm256_mul_ps(_mm256_sub_ps(_mm256_setzero_ps(), tau), _mm256_loadu_ps(exponent + i)));
    const __m256 weight = _mm256_and_ps(live, _mm256_mul_ps(T, _mm256_sub_ps(one, through)));
    if (table.Colour)
    {
      float* channel[3] = { s.R, s.G, s.B };
      const __m256 lit = Lit ? _mm256_mul_ps(weight, _mm256_loadu_ps(light + i)) : weight;
      for (int c = 0; c < 3; ++c)
      {
        _mm256_storeu_ps(
          channel[c] + i,
          _mm256_add_ps(_mm256_loadu_ps(channel[c] + i), _mm256_mul_ps(lit, looked[1 + c])));
      }
    }
    _mm256_storeu_ps(s.A + i, _mm256_add_ps(_mm256_loadu_ps(s.A + i), weight));
    const __m256 next = _mm256_blendv_ps(T, _mm256_mul_ps(T, through), live);
    _mm256_storeu_ps(s.T + i, next);
    terminated += __builtin_popcount(
      static_cast<unsigned>(_mm256_movemask_ps(_mm256_and_ps(live, _mm256_cmp_ps(next, term, _CMP_LT_OQ)))));
  }
  done = i;
  return terminated;
}

/// VisibleLanes of eight lanes.
__attribute__((target("avx2"))) unsigned VisibleLanes8(const float* row, const PlainTable& table,
                                                       float zeroBelow, float zeroFrom,
                                                       const float* T, float termination)
{
  __m256 t = _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(row), _mm256_set1_ps(table.Lowest)),
                           _mm256_set1_ps(table.ToIndex));
  t = _mm256_min_ps(_mm256_max_ps(t, _mm256_setzero_ps()),
                    _mm256_set1_ps(static_cast<float>(table.Entries - 1)));
  const __m256 on =
    _mm256_and_ps(_mm256_cmp_ps(_mm256_loadu_ps(T), _mm256_set1_ps(termination), _CMP_GE_OQ),
                  _mm256_and_ps(_mm256_cmp_ps(t, _mm256_set1_ps(zeroBelow), _CMP_GT_OQ),
                                _mm256_cmp_ps(t, _mm256_set1_ps(zeroFrom), _CMP_LT_OQ)));
  return static_cast<unsigned>(_mm256_movemask_ps(on));
}
#endif
} // namespace

void TransparentEnds(const PlainTable& table, float& zeroBelow, float& zeroFrom)
{
  // tau(t) mixes entries floor(t) and floor(t) + 1 (the last two at the table's end): below the
  // first visible entry it is zero up to and including t = first - 1, above the last from
  // t = last + 1 on.
  int first = 0;
  while (first < table.Entries && !(table.Packed[4 * first] > 0.0f))
  {
    ++first;
  }
  int last = table.Entries - 1;
  while (last >= 0 && !(table.Packed[4 * last] > 0.0f))
  {
    --last;
  }
  if (first == table.Entries)
  {
    zeroBelow = HUGE_VALF; // nothing visible
    zeroFrom = -HUGE_VALF;
    return;
  }
  zeroBelow = static_cast<float>(first - 1);
  zeroFrom = last + 1 <= table.Entries - 1 ? static_cast<float>(last + 1) : HUGE_VALF;
}

bool PlainVectorKernel()
{
#ifdef AF_PLAIN_AVX2
  return ProcessorHasAvx2();
#else
  return false;
#endif
}

namespace
{
template <bool Lit>
int CompositeRow(const float* row, int count, const PlainTable& table, float zeroBelow,
                 float zeroFrom, const float* exponent, float termination, const PlainState& state,
                 bool vector, const float* light)
{
  int done = 0, terminated = 0;
#ifdef AF_PLAIN_AVX2
  if (vector && PlainVectorKernel())
  {
    terminated = VectorRow<Lit>(row, count, table, zeroBelow, zeroFrom, exponent, termination,
                                state, light, done);
  }
#else
  (void)vector;
#endif
  return terminated +
    ScalarRow<Lit>(row, done, count, table, zeroBelow, zeroFrom, exponent, termination, state,
                   light);
}
} // namespace

int CompositePlainRow(const float* row, int count, const PlainTable& table, float zeroBelow,
                      float zeroFrom, const float* exponent, float termination,
                      const PlainState& state, bool vector)
{
  return CompositeRow<false>(row, count, table, zeroBelow, zeroFrom, exponent, termination, state,
                             vector, nullptr);
}

int CompositeLitRow(const float* row, int count, const PlainTable& table, float zeroBelow,
                    float zeroFrom, const float* exponent, const float* light, float termination,
                    const PlainState& state, bool vector)
{
  return CompositeRow<true>(row, count, table, zeroBelow, zeroFrom, exponent, termination, state,
                            vector, light);
}

unsigned VisibleLanes(const float* row, int count, const PlainTable& table, float zeroBelow,
                      float zeroFrom, const float* T, float termination, bool vector)
{
#ifdef AF_PLAIN_AVX2
  if (vector && count == 8 && PlainVectorKernel())
  {
    return VisibleLanes8(row, table, zeroBelow, zeroFrom, T, termination);
  }
#else
  (void)vector;
#endif
  unsigned visible = 0;
  for (int i = 0; i < count; ++i)
  {
    const float t = TableIndex(row[i], table);
    const bool on = T[i] >= termination && t > zeroBelow && t < zeroFrom;
    visible |= (on ? 1u : 0u) << i;
  }
  return visible;
}
} // namespace af
