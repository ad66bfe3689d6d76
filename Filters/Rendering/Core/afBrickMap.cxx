#include "afBrickMap.h"
#include "afAvx2.h"
#include "afBrickMapVector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef AF_BRICK_VECTOR
#define AF_BRICK_AVX2 1
#endif

namespace af
{
namespace
{
#ifdef AF_BRICK_AVX2
/// The eight lanes' taps at base + offset and their neighbours along x (base + offset + 1), which
/// the bricks hold next to each other: four 64-bit gathers of both at once, which move half the
/// elements of eight 32-bit ones, then sorted into the lanes.
__attribute__((target("avx2"))) inline void TapPair8(const float* voxels, __m256i base, int offset,
                                                     __m256& tap, __m256& next)
{
  const __m256i at = _mm256_add_epi32(base, _mm256_set1_epi32(offset));
  const auto* pairs = reinterpret_cast<const long long*>(voxels);
  // (tap, next) of lanes 0-3, then of lanes 4-7.
  const __m256 low =
    _mm256_castsi256_ps(_mm256_i32gather_epi64(pairs, _mm256_castsi256_si128(at), 4));
  const __m256 high =
    _mm256_castsi256_ps(_mm256_i32gather_epi64(pairs, _mm256_extracti128_si256(at, 1), 4));
  // Per 128-bit half: lanes (0 1 4 5 | 2 3 6 7), then in order.
  const __m256d taps = _mm256_castps_pd(_mm256_shuffle_ps(low, high, _MM_SHUFFLE(2, 0, 2, 0)));
  const __m256d nexts = _mm256_castps_pd(_mm256_shuffle_ps(low, high, _MM_SHUFFLE(3, 1, 3, 1)));
  tap = _mm256_castpd_ps(_mm256_permute4x64_pd(taps, _MM_SHUFFLE(3, 1, 2, 0)));
  next = _mm256_castpd_ps(_mm256_permute4x64_pd(nexts, _MM_SHUFFLE(3, 1, 2, 0)));
}

/// lo + t (hi - lo), as the scalar interpolation computes it.
__attribute__((target("avx2"))) inline __m256 Lerp8(__m256 lo, __m256 hi, __m256 t)
{
  return _mm256_add_ps(lo, _mm256_mul_ps(t, _mm256_sub_ps(hi, lo)));
}

__attribute__((target("avx2"))) void Interpolate8(const BrickMap& bricks, const double row[3],
                                                  const double step[3], int i, float* out)
{
  const __m256d lanes[2] = { _mm256_set_pd(i + 3, i + 2, i + 1, i),
                             _mm256_set_pd(i + 7, i + 6, i + 5, i + 4) };
  __m128i floors[3][2];
  __m128 fractions[3][2];
  for (int a = 0; a < 3; ++a)
  {
    for (int h = 0; h < 2; ++h)
    {
      const __m256d x =
        _mm256_add_pd(_mm256_set1_pd(row[a]), _mm256_mul_pd(lanes[h], _mm256_set1_pd(step[a])));
      floors[a][h] = _mm256_cvttpd_epi32(x);
      fractions[a][h] = _mm256_cvtpd_ps(_mm256_sub_pd(x, _mm256_cvtepi32_pd(floors[a][h])));
    }
  }
  const __m256i f[3] = { _mm256_set_m128i(floors[0][1], floors[0][0]),
                         _mm256_set_m128i(floors[1][1], floors[1][0]),
                         _mm256_set_m128i(floors[2][1], floors[2][0]) };
  const __m256 tx = _mm256_set_m128(fractions[0][1], fractions[0][0]);
  const __m256 ty = _mm256_set_m128(fractions[1][1], fractions[1][0]);
  const __m256 tz = _mm256_set_m128(fractions[2][1], fractions[2][0]);
  // BrickMap::At for each lane.
  constexpr int S = BrickMap::Stored;
  const __m256i base = BrickOffsets8(bricks, f);
  const float* voxels = bricks.Voxels.data();
  __m256 p0, p1, p2, p3, p4, p5, p6, p7;
  TapPair8(voxels, base, 0, p0, p1);
  TapPair8(voxels, base, S, p2, p3);
  TapPair8(voxels, base, S * S, p4, p5);
  TapPair8(voxels, base, S * S + S, p6, p7);
  const __m256 a = Lerp8(p0, p1, tx);
  const __m256 b = Lerp8(p2, p3, tx);
  const __m256 c = Lerp8(p4, p5, tx);
  const __m256 d = Lerp8(p6, p7, tx);
  const __m256 nearer = Lerp8(a, b, ty), farther = Lerp8(c, d, ty);
  _mm256_storeu_ps(out, Lerp8(nearer, farther, tz));
}

#endif
} // namespace

float InterpolateBricked(const BrickMap& bricks, const int f[3], const double x[3])
{
  constexpr std::size_t sy = BrickMap::Stored, sz = sy * sy;
  const float tx = static_cast<float>(x[0] - f[0]), ty = static_cast<float>(x[1] - f[1]),
              tz = static_cast<float>(x[2] - f[2]);
  const float* p = bricks.Voxels.data() + bricks.At(f);
  const float a = p[0] + tx * (p[1] - p[0]);
  const float b = p[sy] + tx * (p[sy + 1] - p[sy]);
  const float c = p[sz] + tx * (p[sz + 1] - p[sz]);
  const float d = p[sz + sy] + tx * (p[sz + sy + 1] - p[sz + sy]);
  const float nearer = a + ty * (b - a), farther = c + ty * (d - c);
  return nearer + tz * (farther - nearer);
}

void InterpolateBrickedGradient(const BrickMap& bricks, const int f[3], const double x[3],
                                double out[3])
{
  const double tx = x[0] - f[0], ty = x[1] - f[1], tz = x[2] - f[2];
  constexpr std::size_t sy = 3 * BrickMap::Stored, sz = sy * BrickMap::Stored;
  const float* p = bricks.Gradients.data() + 3 * bricks.At(f);
  for (int c = 0; c < 3; ++c)
  {
    const double a = p[c] + tx * (p[3 + c] - p[c]);
    const double b = p[sy + c] + tx * (p[sy + 3 + c] - p[sy + c]);
    const double d = p[sz + c] + tx * (p[sz + 3 + c] - p[sz + c]);
    const double e = p[sz + sy + c] + tx * (p[sz + sy + 3 + c] - p[sz + sy + c]);
    const double nearer = a + ty * (b - a), farther = d + ty * (e - d);
    out[c] = nearer + tz * (farther - nearer);
  }
}

bool BrickedVectorKernel(const BrickMap& bricks)
{
  return VectorKernelsRead(bricks.Voxels.size());
}

void InterpolateBricked8(const BrickMap& bricks, const double row[3], const double step[3], int i,
                         float* out)
{
#ifdef AF_BRICK_AVX2
  Interpolate8(bricks, row, step, i, out);
#else
  (void)bricks;
  (void)row;
  (void)step;
  (void)i;
  (void)out;
#endif
}

BrickMap BuildBrickMap(const float* voxels, const GridGeometry& volume)
{
  BrickMap map;
  const int n[3] = { volume.Dimensions[0], volume.Dimensions[1], volume.Dimensions[2] };
  for (int a = 0; a < 3; ++a)
  {
    // Index floors 0 .. n - 2 (a sample's linear taps floor and floor + 1).
    map.Bricks[a] = std::max(1, (n[a] - 2) / BrickMap::Size + 1);
  }
  const std::size_t count = static_cast<std::size_t>(map.Bricks[0]) * map.Bricks[1] * map.Bricks[2];
  map.Minimum.assign(count, std::numeric_limits<float>::infinity());
  map.Maximum.assign(count, -std::numeric_limits<float>::infinity());
  const std::size_t sy = static_cast<std::size_t>(n[0]), sz = sy * n[1];
  // A voxel v is read by the samples whose floors are v - 1 and v: bricks floor((v - 1) / 8) and
  // floor(v / 8) on each axis.
  const auto bricksOf = [&](int v, int a, int& first, int& last)
  {
    last = std::min(v / BrickMap::Size, map.Bricks[a] - 1);
    first = v > 0 ? std::min((v - 1) / BrickMap::Size, map.Bricks[a] - 1) : 0;
  };
  for (int z = 0; z < n[2]; ++z)
  {
    int z0, z1;
    bricksOf(z, 2, z0, z1);
    for (int y = 0; y < n[1]; ++y)
    {
      int y0, y1;
      bricksOf(y, 1, y0, y1);
      const float* row = voxels + z * sz + y * sy;
      for (int bx = 0; bx < map.Bricks[0]; ++bx)
      {
        // The voxels of this brick's x range in this row, [8 bx, 8 bx + 8].
        const int x0 = bx * BrickMap::Size, x1 = std::min(n[0] - 1, x0 + BrickMap::Size);
        float lo = row[x0], hi = row[x0];
        bool nan = std::isnan(row[x0]);
        for (int x = x0 + 1; x <= x1; ++x)
        {
          lo = std::min(lo, row[x]);
          hi = std::max(hi, row[x]);
          nan = nan || std::isnan(row[x]);
        }
        if (nan)
        {
          lo = hi = std::numeric_limits<float>::quiet_NaN();
        }
        for (int bz = z0; bz <= z1; ++bz)
        {
          for (int by = y0; by <= y1; ++by)
          {
            const std::size_t b =
              (static_cast<std::size_t>(bz) * map.Bricks[1] + by) * map.Bricks[0] + bx;
            if (std::isnan(lo) || std::isnan(map.Minimum[b]))
            {
              map.Minimum[b] = map.Maximum[b] = std::numeric_limits<float>::quiet_NaN();
              continue;
            }
            map.Minimum[b] = std::min(map.Minimum[b], lo);
            map.Maximum[b] = std::max(map.Maximum[b], hi);
          }
        }
      }
    }
  }

  // The voxels brick by brick, with the next brick's first layer (clamped at the volume's end,
  // where no interior sample reads it).
  constexpr int S = BrickMap::Stored;
  map.Voxels.resize(count * S * S * S);
  for (int bz = 0; bz < map.Bricks[2]; ++bz)
    for (int by = 0; by < map.Bricks[1]; ++by)
      for (int bx = 0; bx < map.Bricks[0]; ++bx)
      {
        const std::size_t b =
          (static_cast<std::size_t>(bz) * map.Bricks[1] + by) * map.Bricks[0] + bx;
        float* out = map.Voxels.data() + b * S * S * S;
        for (int z = 0; z < S; ++z)
        {
          const int vz = std::min(n[2] - 1, bz * BrickMap::Size + z);
          for (int y = 0; y < S; ++y)
          {
            const int vy = std::min(n[1] - 1, by * BrickMap::Size + y);
            const float* row = voxels + vz * sz + vy * sy;
            for (int x = 0; x < S; ++x)
            {
              *out++ = row[std::min(n[0] - 1, bx * BrickMap::Size + x)];
            }
          }
        }
      }
  return map;
}

void AddBrickedGradients(BrickMap& map, const float* gradient, const GridGeometry& volume)
{
  const int n[3] = { volume.Dimensions[0], volume.Dimensions[1], volume.Dimensions[2] };
  constexpr int S = BrickMap::Stored;
  const std::size_t count = static_cast<std::size_t>(map.Bricks[0]) * map.Bricks[1] * map.Bricks[2];
  // One float more: the Shaded kernel (afShadedLanes) reads four floats for a tap's three
  // components.
  map.Gradients.assign(3 * count * S * S * S + 1, 0.0f);
  float* out = map.Gradients.data();
  for (int bz = 0; bz < map.Bricks[2]; ++bz)
    for (int by = 0; by < map.Bricks[1]; ++by)
      for (int bx = 0; bx < map.Bricks[0]; ++bx)
        for (int z = 0; z < S; ++z)
        {
          const int vz = std::min(n[2] - 1, bz * BrickMap::Size + z);
          for (int y = 0; y < S; ++y)
          {
            const int vy = std::min(n[1] - 1, by * BrickMap::Size + y);
            for (int x = 0; x < S; ++x)
            {
              const int vx = std::min(n[0] - 1, bx * BrickMap::Size + x);
              const float* g =
                gradient + 3 * ((static_cast<std::size_t>(vz) * n[1] + vy) * n[0] + vx);
              *out++ = g[0];
              *out++ = g[1];
              *out++ = g[2];
            }
          }
        }
}
} // namespace af
