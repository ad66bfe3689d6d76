#include "afShadedLanes.h"
#include "afAvx2.h"
#include "afBrickMapVector.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#ifdef AF_BRICK_VECTOR
#define AF_SHADED_AVX2 1
#endif

namespace af
{
namespace
{
/// A gradient's taps: the next voxel along x, y, z is 3, Sy, Sz floats further.
constexpr std::size_t Sy = 3 * BrickMap::Stored, Sz = Sy * BrickMap::Stored;
/// Strengths (squared norms) closer than this, relative, may be ordered differently in double.
constexpr float TieTolerance = 1e-4f;

/// The physical gradient at one point's taps, trilinear (InterpolateBricked's order of sums), then
/// the matrix; and its strength.
void PhysicalGradient(const float* gradients, const float m[9], std::size_t base, const float t[3],
                      float g[3], float& strength)
{
  float index[3];
  for (int c = 0; c < 3; ++c)
  {
    const float* p = gradients + base + c;
    const float a = p[0] + t[0] * (p[3] - p[0]);
    const float b = p[Sy] + t[0] * (p[Sy + 3] - p[Sy]);
    const float d = p[Sz] + t[0] * (p[Sz + 3] - p[Sz]);
    const float e = p[Sz + Sy] + t[0] * (p[Sz + Sy + 3] - p[Sz + Sy]);
    const float nearer = a + t[1] * (b - a), farther = d + t[1] * (e - d);
    index[c] = nearer + t[2] * (farther - nearer);
  }
  for (int r = 0; r < 3; ++r)
  {
    g[r] = (m[3 * r] * index[0] + m[3 * r + 1] * index[1]) + m[3 * r + 2] * index[2];
  }
  strength = (g[0] * g[0] + g[1] * g[1]) + g[2] * g[2];
}

/// Which of the two is stronger, and whether that is too close to call (std::max's NaN rules). Two
/// zero gradients (a uniform region) are no tie: either gives no surface.
bool Choose(const float strength[2], int& chosen)
{
  chosen = strength[1] > strength[0] ? 1 : 0;
  const float larger = std::max(strength[0], strength[1]);
  return std::abs(strength[1] - strength[0]) <= TieTolerance * larger && larger > 0.0f;
}

/// Lane q's two points (as ShadedLanes defines them) into lanes.Point; whether both lie inside
/// the bricked gradients.
inline bool Points(const ShadedLighting& l, ShadedLanes& lanes, int q)
{
  bool inside = true;
  for (int a = 0; a < 3; ++a)
  {
    const double x = lanes.Row[a] + (lanes.Pixel + q) * lanes.Step[a];
    const double xf = x + lanes.Front[a * lanes.Stride + q];
    lanes.Point[q][0][a] = x;
    lanes.Point[q][1][a] = xf;
    inside = inside && x >= 0.0 && x < l.Limit[a] && xf >= 0.0 && xf < l.Limit[a];
  }
  return inside;
}

/// Where lane q's two points read their gradients (3 BrickMap::At of their floors) and their
/// index fractions.
inline void Taps(const BrickMap& bricks, const ShadedLanes& lanes, int q, std::size_t base[2],
                 float t[2][3])
{
  for (int s = 0; s < 2; ++s)
  {
    const double* x = lanes.Point[q][s];
    const int floors[3] = { static_cast<int>(x[0]), static_cast<int>(x[1]),
                            static_cast<int>(x[2]) };
    base[s] = 3 * bricks.At(floors);
    for (int a = 0; a < 3; ++a)
    {
      t[s][a] = static_cast<float>(x[a] - floors[a]);
    }
  }
}

void ScalarLanes(const BrickMap& bricks, const ShadedLighting& l, ShadedLanes& lanes)
{
  float gradient[3][ShadedLanes::Width], strength[ShadedLanes::Width];
  for (int q = 0; q < lanes.Lanes; ++q)
  {
    strength[q] = 0.0f; // lanes not Fast: no surface
    gradient[0][q] = gradient[1][q] = gradient[2][q] = 0.0f;
    lanes.Tie[q] = false;
    lanes.Fast[q] = lanes.Shade[q] && Points(l, lanes, q) && !bricks.Gradients.empty();
    if (!lanes.Fast[q])
    {
      continue;
    }
    std::size_t base[2];
    float t[2][3], g[2][3], strengths[2];
    Taps(bricks, lanes, q, base, t);
    for (int s = 0; s < 2; ++s)
    {
      PhysicalGradient(bricks.Gradients.data(), l.Matrix, base[s], t[s], g[s], strengths[s]);
    }
    int chosen = 0;
    lanes.Tie[q] = Choose(strengths, chosen);
    for (int c = 0; c < 3; ++c)
    {
      gradient[c][q] = g[chosen][c];
    }
    strength[q] = strengths[chosen];
  }
  lanes.Double = 0;
  for (int q = 0; q < lanes.Lanes; ++q)
  {
    lanes.Double |= (lanes.Shade[q] && (!lanes.Fast[q] || lanes.Tie[q]) ? 1u : 0u) << q;
  }
  for (int q = 0; q < lanes.Lanes; ++q)
  {
    const float magnitude = std::sqrt(strength[q]);
    if (!(magnitude > 0.0f))
    {
      lanes.Light[q] = l.Ambient + l.Diffuse; // no surface: lit as if facing the light
      continue;
    }
    const float normal[3] = { gradient[0][q] / magnitude, gradient[1][q] / magnitude,
                              gradient[2][q] / magnitude };
    const std::size_t stride = lanes.Stride;
    float light = l.Ambient;
    for (std::size_t i = 0; i < l.Intensity.size(); ++i)
    {
      const float* L = lanes.Lit + 6 * i * stride + q;
      const float* H = L + 3 * stride;
      float term =
        l.Diffuse * std::abs((normal[0] * L[0] + normal[1] * L[stride]) + normal[2] * L[2 * stride]);
      if (l.Specular > 0.0f)
      {
        const float h =
          std::abs((normal[0] * H[0] + normal[1] * H[stride]) + normal[2] * H[2 * stride]);
        term = term +
          l.Specular * static_cast<float>(std::pow(static_cast<double>(h), l.SpecularPower));
      }
      light = light + l.Intensity[i] * term;
    }
    lanes.Light[q] = light;
  }
}

#ifdef AF_SHADED_AVX2
/// lo + t (hi - lo), as the scalar code computes it.
__attribute__((target("avx2"))) inline __m256 Lerp(__m256 lo, __m256 hi, __m256 t)
{
  return _mm256_add_ps(lo, _mm256_mul_ps(t, _mm256_sub_ps(hi, lo)));
}

/// Row o of both points' taps lerped along x: the sample's three components in the low half, the
/// front's in the high half (lane 3 of each half is the next voxel's, unused).
__attribute__((target("avx2"))) inline __m256 Row(const float* p0, const float* p1, std::size_t o,
                                                  __m256 tx)
{
  return Lerp(_mm256_loadu2_m128(p1 + o, p0 + o), _mm256_loadu2_m128(p1 + o + 3, p0 + o + 3), tx);
}

/// *low in the low half's four lanes, *high in the high half's.
__attribute__((target("avx2"))) inline __m256 Halves(const float* low, const float* high)
{
  return _mm256_setr_m128(_mm_broadcast_ss(low), _mm_broadcast_ss(high));
}

/// Both points' index gradients (lanes 0 to 2 of each half: the sample's in the low half, the
/// front's in the high half; lane 3 of each is the next voxel's, unused), trilinear as
/// PhysicalGradient interpolates them. Lane q's fractions are t[s][a][q].
__attribute__((target("avx2"))) inline __m256 IndexPair(const float* p0, const float* p1,
                                                        const float t[2][3][ShadedLanes::Width],
                                                        int q)
{
  const __m256 tx = Halves(t[0][0] + q, t[1][0] + q);
  const __m256 ty = Halves(t[0][1] + q, t[1][1] + q);
  const __m256 tz = Halves(t[0][2] + q, t[1][2] + q);
  const __m256 a = Row(p0, p1, 0, tx), b = Row(p0, p1, Sy, tx);
  const __m256 d = Row(p0, p1, Sz, tx), e = Row(p0, p1, Sz + Sy, tx);
  return Lerp(Lerp(a, b, ty), Lerp(d, e, ty), tz);
}

/// Each 128-bit half of r[0 .. 3] transposed (r[q]'s lane c to out[c]'s lane q), rows 0 to 2
/// kept: with lane q's vector in r[q % 4]'s half q / 4, out[c] holds component c of lanes 0 .. 7.
__attribute__((target("avx2"))) inline void Transpose3(const __m256 r[4], __m256 out[3])
{
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  out[0] = _mm256_shuffle_ps(t0, t2, 0x44);
  out[1] = _mm256_shuffle_ps(t0, t2, 0xEE);
  out[2] = _mm256_shuffle_ps(t1, t3, 0x44);
}

/// The eight lanes' points into lanes.Point, their taps' offsets (3 BrickMap::At, 32 bits) and
/// fractions, as Points and Taps compute them; returns the mask of lanes whose two points both lie
/// inside the bricked gradients (the others' offsets are not to be used).
__attribute__((target("avx2"))) int VectorTaps(const BrickMap& bricks, const ShadedLighting& l,
                                               ShadedLanes& lanes,
                                               std::int32_t base[2][ShadedLanes::Width],
                                               float t[2][3][ShadedLanes::Width])
{
  int inside = 0xFF;
  for (int s = 0; s < 2; ++s)
  {
    __m128i floors[3][2];
    for (int h = 0; h < 2; ++h)
    {
      const int p = lanes.Pixel + 4 * h;
      const __m256d pixels = _mm256_setr_pd(p, p + 1, p + 2, p + 3);
      for (int a = 0; a < 3; ++a)
      {
        __m256d x = _mm256_add_pd(_mm256_set1_pd(lanes.Row[a]),
                                  _mm256_mul_pd(pixels, _mm256_set1_pd(lanes.Step[a])));
        if (s == 1)
        {
          x = _mm256_add_pd(x, _mm256_loadu_pd(lanes.Front + a * lanes.Stride + 4 * h));
        }
        alignas(32) double points[4];
        _mm256_store_pd(points, x);
        for (int q = 0; q < 4; ++q)
        {
          lanes.Point[4 * h + q][s][a] = points[q];
        }
        const __m256d in = _mm256_and_pd(_mm256_cmp_pd(x, _mm256_setzero_pd(), _CMP_GE_OQ),
                                         _mm256_cmp_pd(x, _mm256_set1_pd(l.Limit[a]), _CMP_LT_OQ));
        inside &= _mm256_movemask_pd(in) << (4 * h) | (h == 0 ? 0xF0 : 0x0F);
        floors[a][h] = _mm256_cvttpd_epi32(x);
        _mm_store_ps(t[s][a] + 4 * h,
                     _mm256_cvtpd_ps(_mm256_sub_pd(x, _mm256_cvtepi32_pd(floors[a][h]))));
      }
    }
    // BrickMap::At for each lane, times 3.
    const __m256i f[3] = { _mm256_setr_m128i(floors[0][0], floors[0][1]),
                           _mm256_setr_m128i(floors[1][0], floors[1][1]),
                           _mm256_setr_m128i(floors[2][0], floors[2][1]) };
    const __m256i at = BrickOffsets8(bricks, f);
    _mm256_store_si256(reinterpret_cast<__m256i*>(base[s]),
                       _mm256_mullo_epi32(at, _mm256_set1_epi32(3)));
  }
  return inside;
}

/// (a0 b0 + a1 b1) + a2 b2, as the scalar code sums it.
__attribute__((target("avx2"))) inline __m256 Dot(const __m256 a[3], const float* b,
                                                  std::size_t stride)
{
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a[0], _mm256_loadu_ps(b)),
                                     _mm256_mul_ps(a[1], _mm256_loadu_ps(b + stride))),
                       _mm256_mul_ps(a[2], _mm256_loadu_ps(b + 2 * stride)));
}

__attribute__((target("avx2"))) inline __m256 Abs(__m256 v)
{
  return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
}

__attribute__((target("avx2"))) void VectorLanes(const BrickMap& bricks, const ShadedLighting& l,
                                                 ShadedLanes& lanes)
{
  alignas(32) std::int32_t base[2][ShadedLanes::Width];
  alignas(32) float t[2][3][ShadedLanes::Width];
  const int inside = VectorTaps(bricks, l, lanes, base, t);
  // Which lanes to light, as a mask; the others read voxel 0's taps at fraction 0 (every lane
  // goes through the same steps without a branch: which lanes shade is a coin toss to a
  // predictor) and give no surface.
  alignas(32) std::int32_t fastLanes[ShadedLanes::Width];
  unsigned shade = 0;
  for (int q = 0; q < ShadedLanes::Width; ++q)
  {
    lanes.Fast[q] = lanes.Shade[q] && (inside >> q & 1);
    fastLanes[q] = lanes.Fast[q] ? -1 : 0;
    shade |= (lanes.Shade[q] ? 1u : 0u) << q;
  }
  const __m256i fastMask = _mm256_load_si256(reinterpret_cast<const __m256i*>(fastLanes));
  const __m256 fast = _mm256_castsi256_ps(fastMask);
  for (int s = 0; s < 2; ++s)
  {
    __m256i* offsets = reinterpret_cast<__m256i*>(base[s]);
    _mm256_store_si256(offsets, _mm256_and_si256(_mm256_load_si256(offsets), fastMask));
    for (int a = 0; a < 3; ++a)
    {
      _mm256_store_ps(t[s][a], _mm256_and_ps(_mm256_load_ps(t[s][a]), fast));
    }
  }
  // Each lane's two index gradients, then all eight lanes' in registers as planes (component c
  // of point s for lanes 0 .. 7): the matrix, the strengths and the choice eight lanes at once.
  const float* gradients = bricks.Gradients.data();
  __m256 pair[ShadedLanes::Width];
  for (int q = 0; q < ShadedLanes::Width; ++q)
  {
    pair[q] = IndexPair(gradients + base[0][q], gradients + base[1][q], t, q);
  }
  // Lane q's point s, lanes q and q + 4 in one register: the sample's (low halves, 0x20) and the
  // front's (high halves, 0x31).
  __m256 index[2][3];
  const __m256 samples[4] = { _mm256_permute2f128_ps(pair[0], pair[4], 0x20),
                              _mm256_permute2f128_ps(pair[1], pair[5], 0x20),
                              _mm256_permute2f128_ps(pair[2], pair[6], 0x20),
                              _mm256_permute2f128_ps(pair[3], pair[7], 0x20) };
  Transpose3(samples, index[0]);
  const __m256 fronts[4] = { _mm256_permute2f128_ps(pair[0], pair[4], 0x31),
                             _mm256_permute2f128_ps(pair[1], pair[5], 0x31),
                             _mm256_permute2f128_ps(pair[2], pair[6], 0x31),
                             _mm256_permute2f128_ps(pair[3], pair[7], 0x31) };
  Transpose3(fronts, index[1]);
  // PhysicalGradient's matrix and strength, in its order of sums.
  const float* m = l.Matrix;
  __m256 physical[2][3], strength[2];
  for (int s = 0; s < 2; ++s)
  {
    for (int r = 0; r < 3; ++r)
    {
      physical[s][r] =
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(m[3 * r]), index[s][0]),
                                    _mm256_mul_ps(_mm256_set1_ps(m[3 * r + 1]), index[s][1])),
                      _mm256_mul_ps(_mm256_set1_ps(m[3 * r + 2]), index[s][2]));
    }
    strength[s] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(physical[s][0], physical[s][0]),
                                              _mm256_mul_ps(physical[s][1], physical[s][1])),
                                _mm256_mul_ps(physical[s][2], physical[s][2]));
  }
  // Choose's rule: the front's where strictly stronger; a tie where the two agree within the
  // tolerance of the larger (std::max's: the first unless the second is greater), not both zero.
  const __m256 front = _mm256_cmp_ps(strength[1], strength[0], _CMP_GT_OQ);
  const __m256 larger =
    _mm256_blendv_ps(strength[0], strength[1], _mm256_cmp_ps(strength[0], strength[1], _CMP_LT_OQ));
  const __m256 difference = Abs(_mm256_sub_ps(strength[1], strength[0]));
  const int tie = _mm256_movemask_ps(_mm256_and_ps(
    _mm256_cmp_ps(difference, _mm256_mul_ps(_mm256_set1_ps(TieTolerance), larger), _CMP_LE_OQ),
    _mm256_cmp_ps(larger, _mm256_setzero_ps(), _CMP_GT_OQ)));
  const unsigned fastBits = static_cast<unsigned>(_mm256_movemask_ps(fast));
  for (int q = 0; q < ShadedLanes::Width; ++q)
  {
    lanes.Tie[q] = lanes.Fast[q] && (tie >> q & 1);
  }
  lanes.Double = shade & (~fastBits | static_cast<unsigned>(tie)) & 0xFFu;
  __m256 gradient[3];
  for (int c = 0; c < 3; ++c)
  {
    gradient[c] = _mm256_and_ps(_mm256_blendv_ps(physical[0][c], physical[1][c], front), fast);
  }
  const __m256 magnitude =
    _mm256_sqrt_ps(_mm256_and_ps(_mm256_blendv_ps(strength[0], strength[1], front), fast));
  __m256 normal[3];
  for (int c = 0; c < 3; ++c)
  {
    normal[c] = _mm256_div_ps(gradient[c], magnitude);
  }
  __m256 light = _mm256_set1_ps(l.Ambient);
  const std::size_t stride = lanes.Stride;
  for (std::size_t i = 0; i < l.Intensity.size(); ++i)
  {
    const float* L = lanes.Lit + 6 * i * stride;
    __m256 term = _mm256_mul_ps(_mm256_set1_ps(l.Diffuse), Abs(Dot(normal, L, stride)));
    if (l.Specular > 0.0f)
    {
      alignas(32) float h[8];
      _mm256_store_ps(h, Abs(Dot(normal, L + 3 * stride, stride)));
      for (float& v : h)
      {
        v = static_cast<float>(std::pow(static_cast<double>(v), l.SpecularPower));
      }
      term = _mm256_add_ps(term, _mm256_mul_ps(_mm256_set1_ps(l.Specular), _mm256_load_ps(h)));
    }
    light = _mm256_add_ps(light, _mm256_mul_ps(_mm256_set1_ps(l.Intensity[i]), term));
  }
  // No surface (a zero or NaN strength): lit as if facing the light.
  const __m256 lit = _mm256_cmp_ps(magnitude, _mm256_setzero_ps(), _CMP_GT_OQ);
  light = _mm256_blendv_ps(_mm256_set1_ps(l.Ambient + l.Diffuse), light, lit);
  _mm256_storeu_ps(lanes.Light, light);
}

#endif
} // namespace

bool ShadedLanesVector(const BrickMap& bricks)
{
  return VectorKernelsRead(bricks.Gradients.size());
}

void ShadeLanes(const BrickMap& bricks, const ShadedLighting& lighting, ShadedLanes& lanes,
                bool vector)
{
#ifdef AF_SHADED_AVX2
  if (vector && lanes.Lanes == ShadedLanes::Width)
  {
    VectorLanes(bricks, lighting, lanes);
    return;
  }
#else
  (void)vector;
#endif
  ScalarLanes(bricks, lighting, lanes);
}
} // namespace af
