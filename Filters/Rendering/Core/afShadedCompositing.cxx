#include "afShadedCompositing.h"

#include "afNegativeExp.h"
#include "afOverCompositing.h"

#include <algorithm>

namespace af
{
namespace
{
bool ScalarClassify(const ShadedTable& table, const float* values, const float* live, int lanes,
                    ShadedClasses& c)
{
  bool any = false;
  for (int q = 0; q < lanes; ++q)
  {
    c.Shade[q] = false;
    if (!(live[q] > 0.0f))
    {
      continue;
    }
    const double t = TableCoordinate(values[q], table.Minimum, table.Scale, table.Entries);
    const int e = std::min(static_cast<int>(t), table.Entries - 2);
    const double f = t - e;
    c.Entry[q] = e;
    c.Fraction[q] = f;
    c.Tau[q] = (1.0 - f) * table.Extinction[e] + f * table.Extinction[e + 1];
    c.Shade[q] = c.Tau[q] > 0.0;
    any = any || c.Shade[q];
  }
  return any;
}

int ScalarComposite(const ShadedTable& table, const ShadedClasses& c, const double light[8],
                    int lanes, const ShadedPixels& p, double termination)
{
  int terminated = 0;
  for (int q = 0; q < lanes; ++q)
  {
    if (!c.Shade[q])
    {
      continue;
    }
    const double a = 1.0 - NegativeExp(static_cast<float>(-c.Tau[q] * p.Segment[q]));
    const double weight = p.T[q] * a;
    const double f = c.Fraction[q];
    const float* lo = table.Colour + 3 * c.Entry[q];
    for (int k = 0; k < 3; ++k)
    {
      const double colour = (1.0 - f) * lo[k] + f * lo[3 + k];
      p.C[k][q] += weight * light[q] * colour;
    }
    p.A[q] += weight;
    p.T[q] *= 1.0 - a;
    if (p.T[q] < termination)
    {
      p.Live[q] = 0.0f;
      ++terminated;
    }
  }
  return terminated;
}

#ifdef AF_NEGATIVE_EXP_AVX2
/// Four lanes' float mask widened to doubles.
__attribute__((target("avx2"))) inline __m256d Widen(__m128 mask)
{
  return _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_castps_si128(mask)));
}

/// base[index] for four lanes (the masked gather: GCC 12's plain one reads an undefined register).
__attribute__((target("avx2"))) inline __m256d Gather(const double* base, __m128i index)
{
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, index, all, 8);
}

__attribute__((target("avx2"))) bool VectorClassify(const ShadedTable& table, const float* values,
                                                    const float* live, ShadedClasses& c)
{
  const __m256d minimum = _mm256_set1_pd(table.Minimum), scale = _mm256_set1_pd(table.Scale);
  const __m256d last = _mm256_set1_pd(table.Entries - 1.0), one = _mm256_set1_pd(1.0);
  const __m128i lastEntry = _mm_set1_epi32(table.Entries - 2);
  int shade = 0;
  for (int h = 0; h < 2; ++h)
  {
    const __m128 alive = _mm_cmpgt_ps(_mm_loadu_ps(live + 4 * h), _mm_setzero_ps());
    __m256d t = _mm256_mul_pd(
      _mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(values + 4 * h)), minimum), scale);
    // TableCoordinate: t > 0 ? min(t, last) : 0, NaN to 0.
    t = _mm256_and_pd(_mm256_cmp_pd(t, _mm256_setzero_pd(), _CMP_GT_OQ), _mm256_min_pd(t, last));
    const __m128i e = _mm_min_epi32(_mm256_cvttpd_epi32(t), lastEntry);
    const __m256d f = _mm256_sub_pd(t, _mm256_cvtepi32_pd(e));
    const __m256d lo = Gather(table.Extinction, e), hi = Gather(table.Extinction + 1, e);
    const __m256d tau =
      _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, f), lo), _mm256_mul_pd(f, hi));
    const __m256d adds =
      _mm256_and_pd(Widen(alive), _mm256_cmp_pd(tau, _mm256_setzero_pd(), _CMP_GT_OQ));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(c.Entry + 4 * h), e);
    _mm256_storeu_pd(c.Fraction + 4 * h, f);
    _mm256_storeu_pd(c.Tau + 4 * h, tau);
    shade |= _mm256_movemask_pd(adds) << (4 * h);
  }
  for (int q = 0; q < ShadedClasses::Width; ++q)
  {
    c.Shade[q] = (shade >> q & 1) != 0;
  }
  return shade != 0;
}

__attribute__((target("avx2"))) int VectorComposite(const ShadedTable& table,
                                                    const ShadedClasses& c, const double light[8],
                                                    const ShadedPixels& p, double termination)
{
  const __m256d one = _mm256_set1_pd(1.0), term = _mm256_set1_pd(termination);
  const __m256d sign = _mm256_set1_pd(-0.0);
  // The exponents of all eight lanes, then one NegativeExp8.
  const __m128 low = _mm256_cvtpd_ps(
    _mm256_mul_pd(_mm256_xor_pd(_mm256_loadu_pd(c.Tau), sign), _mm256_loadu_pd(p.Segment)));
  const __m128 high = _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_xor_pd(_mm256_loadu_pd(c.Tau + 4), sign),
                                                    _mm256_loadu_pd(p.Segment + 4)));
  const __m256 through = NegativeExp8(_mm256_setr_m128(low, high));
  int terminated = 0;
  for (int h = 0; h < 2; ++h)
  {
    const int o = 4 * h;
    const __m256d adds = _mm256_castsi256_pd(_mm256_setr_epi64x(
      c.Shade[o] ? -1 : 0, c.Shade[o + 1] ? -1 : 0, c.Shade[o + 2] ? -1 : 0,
      c.Shade[o + 3] ? -1 : 0));
    const __m256d a = _mm256_sub_pd(
      one, _mm256_cvtps_pd(h == 0 ? _mm256_castps256_ps128(through)
                                  : _mm256_extractf128_ps(through, 1)));
    const __m256d T = _mm256_loadu_pd(p.T + o);
    const __m256d weight = _mm256_mul_pd(T, a);
    const __m256d lit = _mm256_mul_pd(weight, _mm256_loadu_pd(light + o));
    const __m256d f = _mm256_loadu_pd(c.Fraction + o), g = _mm256_sub_pd(one, f);
    const __m128i index = _mm_mullo_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c.Entry + o)),
                                          _mm_set1_epi32(3));
    for (int k = 0; k < 3; ++k)
    {
      const __m256d lo = _mm256_cvtps_pd(_mm_i32gather_ps(table.Colour + k, index, 4));
      const __m256d hi = _mm256_cvtps_pd(_mm_i32gather_ps(table.Colour + 3 + k, index, 4));
      const __m256d colour = _mm256_add_pd(_mm256_mul_pd(g, lo), _mm256_mul_pd(f, hi));
      const __m256d C = _mm256_loadu_pd(p.C[k] + o);
      _mm256_storeu_pd(p.C[k] + o,
                       _mm256_blendv_pd(C, _mm256_add_pd(C, _mm256_mul_pd(lit, colour)), adds));
    }
    const __m256d A = _mm256_loadu_pd(p.A + o);
    _mm256_storeu_pd(p.A + o, _mm256_blendv_pd(A, _mm256_add_pd(A, weight), adds));
    const __m256d next = _mm256_blendv_pd(T, _mm256_mul_pd(T, _mm256_sub_pd(one, a)), adds);
    _mm256_storeu_pd(p.T + o, next);
    const int ends = _mm256_movemask_pd(_mm256_and_pd(adds, _mm256_cmp_pd(next, term, _CMP_LT_OQ)));
    for (int q = 0; q < 4; ++q)
    {
      if (ends >> q & 1)
      {
        p.Live[o + q] = 0.0f;
        ++terminated;
      }
    }
  }
  return terminated;
}
#endif
} // namespace

bool ClassifyShaded(const ShadedTable& table, const float* values, const float* live, int lanes,
                    ShadedClasses& classes, bool vector)
{
#ifdef AF_NEGATIVE_EXP_AVX2
  if (vector && lanes == ShadedClasses::Width)
  {
    return VectorClassify(table, values, live, classes);
  }
#else
  (void)vector;
#endif
  return ScalarClassify(table, values, live, lanes, classes);
}

int CompositeShaded(const ShadedTable& table, const ShadedClasses& classes, const double light[8],
                    int lanes, const ShadedPixels& pixels, double termination, bool vector)
{
#ifdef AF_NEGATIVE_EXP_AVX2
  if (vector && lanes == ShadedClasses::Width)
  {
    return VectorComposite(table, classes, light, pixels, termination);
  }
#else
  (void)vector;
#endif
  return ScalarComposite(table, classes, light, lanes, pixels, termination);
}
} // namespace af
