#include "afCubicSlices.h"

#include "afAffineResample.h"
#include "afAvx2.h"

#include <cstddef>

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define AF_CUBIC_AVX2 1
#include <immintrin.h>
#endif

namespace af
{
namespace
{
constexpr float Sixth = 1.0f / 6.0f;

/// The four weights of one axis at fraction t in [0, 1) (taps floor - 1 .. floor + 2). The vector
/// path repeats these products and sums in this order.
template <Kernel K>
inline void AxisWeights4(float t, float w[4])
{
  const float t2 = t * t, t3 = t2 * t;
  if constexpr (K == Kernel::CubicBSpline)
  {
    const float s = 1.0f - t;
    w[0] = s * s * s * Sixth;
    w[1] = ((4.0f - 6.0f * t2) + 3.0f * t3) * Sixth;
    w[2] = (((1.0f + 3.0f * t) + 3.0f * t2) - 3.0f * t3) * Sixth;
    w[3] = t3 * Sixth;
  }
  else
  {
    // Catmull-Rom, a = -0.5.
    w[0] = 0.5f * ((2.0f * t2 - t) - t3);
    w[1] = 0.5f * ((2.0f - 5.0f * t2) + 3.0f * t3);
    w[2] = 0.5f * ((t + 4.0f * t2) - 3.0f * t3);
    w[3] = 0.5f * (t3 - t2);
  }
}

/// Where a sample's 64 taps begin (floors f, each in [1, n - 3]).
inline std::size_t FirstTap(const int f[3], std::size_t sy, std::size_t sz)
{
  return static_cast<std::size_t>(f[0] - 1) + static_cast<std::size_t>(f[1] - 1) * sy +
    static_cast<std::size_t>(f[2] - 1) * sz;
}

/// The interpolated value from the first tap p and the weights w[axis][tap], in the order the
/// vector path sums: per plane c, the four rows weighted by y (s_c); the planes weighted by z and
/// summed as (s_0 + s_2) + (s_1 + s_3); then the four x taps, (v_0 + v_1) + (v_2 + v_3).
inline float Combine(const float* p, std::size_t sy, std::size_t sz, const float w[3][4])
{
  float v[4];
  for (int a = 0; a < 4; ++a)
  {
    float s[4];
    for (int c = 0; c < 4; ++c)
    {
      const float* plane = p + c * sz + a;
      float sum = w[1][0] * plane[0];
      sum = sum + w[1][1] * plane[sy];
      sum = sum + w[1][2] * plane[2 * sy];
      sum = sum + w[1][3] * plane[3 * sy];
      s[c] = sum * w[2][c];
    }
    v[a] = ((s[0] + s[2]) + (s[1] + s[3])) * w[0][a];
  }
  return (v[0] + v[1]) + (v[2] + v[3]);
}

/// One interior sample at continuous index x (every floor in [1, n - 3]).
template <Kernel K>
inline float CubicAt(const float* samples, std::size_t sy, std::size_t sz, const double x[3])
{
  int f[3];
  float w[3][4];
  for (int a = 0; a < 3; ++a)
  {
    f[a] = static_cast<int>(x[a]); // x >= 1: truncation is the floor
    AxisWeights4<K>(static_cast<float>(x[a] - f[a]), w[a]);
  }
  return Combine(samples + FirstTap(f, sy, sz), sy, sz, w);
}

template <Kernel K>
void Cubic8Scalar(const float* samples, std::size_t sy, std::size_t sz, const double row[3],
                  const double step[3], int i, float* out)
{
  for (int l = 0; l < 8; ++l)
  {
    const double x[3] = { row[0] + (i + l) * step[0], row[1] + (i + l) * step[1],
                          row[2] + (i + l) * step[2] };
    out[l] = CubicAt<K>(samples, sy, sz, x);
  }
}

#ifdef AF_CUBIC_AVX2
// Lambdas do not take the function's target: the operations as functions of their own.
__attribute__((target("avx2"))) inline __m256 mul(__m256 a, __m256 b)
{
  return _mm256_mul_ps(a, b);
}
__attribute__((target("avx2"))) inline __m256 add(__m256 a, __m256 b)
{
  return _mm256_add_ps(a, b);
}
__attribute__((target("avx2"))) inline __m256 sub(__m256 a, __m256 b)
{
  return _mm256_sub_ps(a, b);
}
__attribute__((target("avx2"))) inline __m256 c(float v)
{
  return _mm256_set1_ps(v);
}

/// AxisWeights4 for eight lanes.
template <Kernel K>
__attribute__((target("avx2"))) inline void AxisWeights8(__m256 t, __m256 w[4])
{
  const __m256 t2 = mul(t, t), t3 = mul(t2, t);
  if constexpr (K == Kernel::CubicBSpline)
  {
    const __m256 s = sub(c(1.0f), t);
    w[0] = mul(mul(mul(s, s), s), c(Sixth));
    w[1] = mul(add(sub(c(4.0f), mul(c(6.0f), t2)), mul(c(3.0f), t3)), c(Sixth));
    w[2] =
      mul(sub(add(add(c(1.0f), mul(c(3.0f), t)), mul(c(3.0f), t2)), mul(c(3.0f), t3)), c(Sixth));
    w[3] = mul(t3, c(Sixth));
  }
  else
  {
    w[0] = mul(c(0.5f), sub(sub(mul(c(2.0f), t2), t), t3));
    w[1] = mul(c(0.5f), add(sub(c(2.0f), mul(c(5.0f), t2)), mul(c(3.0f), t3)));
    w[2] = mul(c(0.5f), sub(add(t, mul(c(4.0f), t2)), mul(c(3.0f), t3)));
    w[3] = mul(c(0.5f), sub(t3, t2));
  }
}

/// Rows of four x taps on two planes: (plane0's row in the low half, plane1's in the high half).
__attribute__((target("avx2"))) inline __m256 TwoRows(const float* plane0, const float* plane1)
{
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(plane0)), _mm_loadu_ps(plane1),
                              1);
}

/// Cubic8Scalar's values with AVX2 (no FMA: the same products and sums in the same order).
template <Kernel K>
__attribute__((target("avx2"))) void Cubic8(const float* samples, std::size_t sy, std::size_t sz,
                                            const double row[3], const double step[3], int i,
                                            float* out)
{
  const __m256d lanes[2] = { _mm256_set_pd(i + 3, i + 2, i + 1, i),
                             _mm256_set_pd(i + 7, i + 6, i + 5, i + 4) };
  alignas(32) int floors[3][8];
  alignas(32) float weights[3][4][8];
  for (int a = 0; a < 3; ++a)
  {
    __m128i f[2];
    __m128 t[2];
    for (int h = 0; h < 2; ++h)
    {
      const __m256d x =
        _mm256_add_pd(_mm256_set1_pd(row[a]), _mm256_mul_pd(lanes[h], _mm256_set1_pd(step[a])));
      f[h] = _mm256_cvttpd_epi32(x);
      t[h] = _mm256_cvtpd_ps(_mm256_sub_pd(x, _mm256_cvtepi32_pd(f[h])));
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(floors[a]), _mm256_set_m128i(f[1], f[0]));
    __m256 w[4];
    AxisWeights8<K>(_mm256_set_m128(t[1], t[0]), w);
    for (int q = 0; q < 4; ++q)
    {
      _mm256_store_ps(weights[a][q], w[q]);
    }
  }
  for (int l = 0; l < 8; ++l)
  {
    const int f[3] = { floors[0][l], floors[1][l], floors[2][l] };
    const float* p = samples + FirstTap(f, sy, sz);
    const __m256 wy[4] = { _mm256_broadcast_ss(&weights[1][0][l]),
                           _mm256_broadcast_ss(&weights[1][1][l]),
                           _mm256_broadcast_ss(&weights[1][2][l]),
                           _mm256_broadcast_ss(&weights[1][3][l]) };
    // Planes 0 and 1 in one register, 2 and 3 in the other: s_c in lanes 4 (c % 2) .. + 3.
    __m256 s[2];
    for (int pair = 0; pair < 2; ++pair)
    {
      const float* p0 = p + (2 * pair) * sz;
      const float* p1 = p0 + sz;
      __m256 sum = _mm256_mul_ps(wy[0], TwoRows(p0, p1));
      for (int b = 1; b < 4; ++b)
      {
        sum = _mm256_add_ps(sum, _mm256_mul_ps(wy[b], TwoRows(p0 + b * sy, p1 + b * sy)));
      }
      const __m256 wz = _mm256_set_m128(_mm_broadcast_ss(&weights[2][2 * pair + 1][l]),
                                        _mm_broadcast_ss(&weights[2][2 * pair][l]));
      s[pair] = _mm256_mul_ps(sum, wz);
    }
    // (s_0 + s_2) in the low half, (s_1 + s_3) in the high half, then their sum per x tap.
    const __m256 planes = _mm256_add_ps(s[0], s[1]);
    const __m128 u = _mm_add_ps(_mm256_castps256_ps128(planes), _mm256_extractf128_ps(planes, 1));
    const __m128 wx =
      _mm_set_ps(weights[0][3][l], weights[0][2][l], weights[0][1][l], weights[0][0][l]);
    const __m128 v = _mm_mul_ps(u, wx);
    const __m128 pairs = _mm_hadd_ps(v, v); // (v0 + v1, v2 + v3, ...)
    out[l] = _mm_cvtss_f32(_mm_hadd_ps(pairs, pairs));
  }
}

#endif

template <Kernel K>
void Slice(const float* samples, const GridGeometry& volume, const std::array<int, 3>& sliceDims,
           const Mat4& map, float fill, bool vector, float* slice)
{
  const int nx = volume.Dimensions[0], ny = volume.Dimensions[1], nz = volume.Dimensions[2];
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * ny;
  const int w = sliceDims[0];
  const double step[3] = { map(0, 0), map(1, 0), map(2, 0) };
  for (int j = 0; j < sliceDims[1]; ++j)
  {
    const double row[3] = { map(0, 3) + j * map(0, 1), map(1, 3) + j * map(1, 1),
                            map(2, 3) + j * map(2, 1) };
    float* out = slice + static_cast<std::size_t>(j) * w;
    int i = 0;
    while (i < w)
    {
      if (i + 8 <= w && RunInside(volume, row, step, i, 8, 1))
      {
#ifdef AF_CUBIC_AVX2
        if (vector)
        {
          Cubic8<K>(samples, sy, sz, row, step, i, out + i);
          i += 8;
          continue;
        }
#endif
        Cubic8Scalar<K>(samples, sy, sz, row, step, i, out + i);
        i += 8;
        continue;
      }
      const double x[3] = { row[0] + i * step[0], row[1] + i * step[1], row[2] + i * step[2] };
      if (x[0] >= 1.0 && x[1] >= 1.0 && x[2] >= 1.0 && x[0] < nx - 2.0 && x[1] < ny - 2.0 &&
          x[2] < nz - 2.0)
      {
        out[i] = CubicAt<K>(samples, sy, sz, x);
      }
      else
      {
        // Mirrored taps, the border half-voxels and the fill (NaN indices included).
        out[i] = ResampleAt(samples, volume, K, x, fill);
      }
      ++i;
    }
  }
}
} // namespace

void ResampleSliceCubic(const float* samples, const GridGeometry& volume,
                        const std::array<int, 3>& sliceDims, const Mat4& map, Kernel kernel,
                        float fill, bool vector, float* slice)
{
  vector = vector && ProcessorHasAvx2();
  if (kernel == Kernel::CubicBSpline)
  {
    Slice<Kernel::CubicBSpline>(samples, volume, sliceDims, map, fill, vector, slice);
  }
  else
  {
    Slice<Kernel::CatmullRom>(samples, volume, sliceDims, map, fill, vector, slice);
  }
}
} // namespace af
