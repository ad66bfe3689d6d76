#include "afBrickMap.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace af
{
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
  map.Gradients.resize(3 * count * S * S * S);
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
