#include "afRayMarching.h"

#include "afPlainCompositing.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace af
{
namespace
{
/// Beyond this much past the half-voxel border a sample is the fill whatever the tolerance (as
/// the pyramid's linear slice resampler decides).
constexpr double Margin = 1e-3;
/// FillBeyondOuterSamples' tolerance.
constexpr double OuterTolerance = 1e-6;

/// The plain kernel's table index of a scalar (afPlainCompositing's arithmetic).
inline float TableIndex(float s, float lowest, float toIndex, int entries)
{
  float t = (s - lowest) * toIndex;
  t = t > 0.0f ? t : 0.0f;
  const float last = static_cast<float>(entries - 1);
  return t < last ? t : last;
}
} // namespace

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
            const std::size_t b = (static_cast<std::size_t>(bz) * map.Bricks[1] + by) * map.Bricks[0] + bx;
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
  return map;
}

std::string CheckMarch(const PyramidGeometry& pyramid, const PyramidParams& pp, const CompositeParams& p)
{
  if (pp.Interpolation != Kernel::Linear)
  {
    return "the interpolation is not linear";
  }
  if (pyramid.Supersampling != 1 || pyramid.BlurSigma() > 0)
  {
    return "the pyramid is antialiased or feathered";
  }
  if (p.Mode != CompositeMode::ColourOpacity && p.Mode != CompositeMode::OpacityOnly &&
      p.Mode != CompositeMode::Additive)
  {
    return "the mode needs gradients";
  }
  if (p.Mode != CompositeMode::Additive &&
      (p.Preintegrated || p.Second || p.Mask || !p.Mattes.empty()))
  {
    return "pre-integration, a second variable, a mask or a matte is set";
  }
  return "";
}

RayMarch::RayMarch(const float* voxels, const GridGeometry& volume, const BrickMap& bricks,
                   const PyramidGeometry& pyramid, const PyramidParams& pp, const CompositeParams& p,
                   const CompositeTables& tables)
  : Voxels(voxels)
  , Volume(volume)
  , Bricks(bricks)
  , Pyramid(pyramid)
  , Params(pp)
  , Composite(p)
{
  this->Maps.resize(pyramid.Slices);
  for (int k = 0; k < pyramid.Slices; ++k)
  {
    this->Maps[k] = SliceIndexMap(volume, pyramid, k);
  }
  this->Minv = pyramid.P.leftCols<3>().inverse();
  this->Empty.assign(bricks.Minimum.size(), 0);
  if (p.Mode == CompositeMode::Additive)
  {
    return; // every sample adds: nothing is skipped
  }
  const TransferTable& table = p.Table;
  this->Packed = tables.Packed.data();
  this->Entries = table.Entries();
  this->Lowest = static_cast<float>(table.Minimum);
  this->ToIndex = static_cast<float>((this->Entries - 1) / (table.Maximum - table.Minimum));
  PlainTable plain;
  plain.Packed = this->Packed;
  plain.Entries = this->Entries;
  TransparentEnds(plain, this->ZeroBelow, this->ZeroFrom);

  // Which table intervals have extinction (an interval e mixes entries e and e + 1), counted
  // cumulatively so that a range of intervals is tested at once.
  std::vector<int> visible(this->Entries, 0); // visible[e]: visible intervals below e
  for (int e = 0; e + 1 < this->Entries; ++e)
  {
    const bool on = this->Packed[4 * e] > 0.0f || this->Packed[4 * e + 4] > 0.0f;
    visible[e + 1] = visible[e] + (on ? 1 : 0);
  }
  const auto anyVisible = [&](double lo, double hi)
  {
    // Widened by a hundredth of an entry: interpolation rounds within an ulp of its taps.
    const double last = this->Entries - 1;
    const double t0 = std::clamp((lo - table.Minimum) * this->ToIndex - 0.01, 0.0, last);
    const double t1 = std::clamp((hi - table.Minimum) * this->ToIndex + 0.01, 0.0, last);
    const int e0 = std::min(static_cast<int>(t0), this->Entries - 2);
    const int e1 = std::min(static_cast<int>(t1), this->Entries - 2);
    return visible[e1 + 1] - visible[e0] > 0;
  };
  for (std::size_t b = 0; b < this->Empty.size(); ++b)
  {
    const float lo = bricks.Minimum[b], hi = bricks.Maximum[b];
    this->Empty[b] = !std::isnan(lo) && !anyVisible(lo, hi) ? 1 : 0;
  }
  const float t = TableIndex(pp.Fill, this->Lowest, this->ToIndex, this->Entries);
  this->FillVisible = !std::isnan(pp.Fill) && t > this->ZeroBelow && t < this->ZeroFrom &&
    anyVisible(pp.Fill, pp.Fill);
}

double RayMarch::EmptyBrickShare() const
{
  if (this->Empty.empty())
  {
    return 0.0;
  }
  return static_cast<double>(std::count(this->Empty.begin(), this->Empty.end(), 1)) / this->Empty.size();
}

bool RayMarch::EmptyBrick(const int f[3]) const
{
  const std::array<int, 3>& n = this->Bricks.Bricks;
  const std::size_t b = (static_cast<std::size_t>(f[2] / BrickMap::Size) * n[1] + f[1] / BrickMap::Size) * n[0] +
    f[0] / BrickMap::Size;
  return this->Empty[b] != 0;
}

float RayMarch::Sample(int i, int j, int k, const double x[3], std::vector<float>& row) const
{
  const GridGeometry& g = this->Volume;
  const int nx = g.Dimensions[0], ny = g.Dimensions[1], nz = g.Dimensions[2];
  const Mat4& map = this->Maps[k];
  const float fill = this->Params.Fill;
  if (this->Params.EndAtOuterSamples)
  {
    // As FillBeyondOuterSamples tests it.
    const Vec3 u = map.block<3, 1>(0, 3) + i * map.block<3, 1>(0, 0) + j * map.block<3, 1>(0, 1);
    for (int a = 0; a < 3; ++a)
    {
      if (u(a) < -OuterTolerance || u(a) > g.Dimensions[a] - 1 + OuterTolerance)
      {
        return fill;
      }
    }
  }
  const int fx = static_cast<int>(x[0] + 1.0) - 1, fy = static_cast<int>(x[1] + 1.0) - 1,
            fz = static_cast<int>(x[2] + 1.0) - 1;
  if (fx < 0 || fy < 0 || fz < 0 || fx > nx - 2 || fy > ny - 2 || fz > nz - 2)
  {
    // The border shell: the general resampler, on this slice row as the pyramid's resampler calls
    // it (its row start computed the same way, so the same sample).
    Mat4 rowMap = map;
    rowMap.block<3, 1>(0, 3) = map.block<3, 1>(0, 3) + static_cast<double>(j) * map.block<3, 1>(0, 1) +
      0.0 * map.block<3, 1>(0, 2);
    const std::array<int, 3> dims{ static_cast<int>(row.size()), 1, 1 };
    ResampleIndexMap(this->Voxels, g, dims, rowMap, Kernel::Linear, fill, i, i + 1, row.data());
    return row[i];
  }
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * ny;
  const float tx = static_cast<float>(x[0] - fx), ty = static_cast<float>(x[1] - fy),
              tz = static_cast<float>(x[2] - fz);
  const float* p = this->Voxels + fx + fy * sy + fz * sz;
  const float a = p[0] + tx * (p[1] - p[0]);
  const float b = p[sy] + tx * (p[sy + 1] - p[sy]);
  const float c = p[sz] + tx * (p[sz + 1] - p[sz]);
  const float d = p[sz + sy] + tx * (p[sz + sy + 1] - p[sz + sy]);
  const float nearer = a + ty * (b - a), farther = c + ty * (d - c);
  return nearer + tz * (farther - nearer);
}

void RayMarch::Ray(int ii, int jj, std::vector<float>& row, float* out, std::size_t& samples) const
{
  const PyramidGeometry& pyramid = this->Pyramid;
  const CompositeParams& p = this->Composite;
  const int n = pyramid.Slices;
  const GridGeometry& g = this->Volume;
  const Vec3 direction = this->Minv * Vec3(pyramid.I0 + ii, pyramid.J0 + jj, 1.0);
  const auto indexAt = [&](int k, double x[3])
  {
    // As the pyramid's linear slice resampler computes it: the row's start, then the column.
    const Mat4& m = this->Maps[k];
    for (int a = 0; a < 3; ++a)
    {
      x[a] = (m(a, 3) + jj * m(a, 1)) + ii * m(a, 0);
    }
  };
  const double lo = -0.5 - Margin;
  const auto outside = [&](const double x[3])
  {
    return x[0] < lo || x[1] < lo || x[2] < lo || x[0] > g.Dimensions[0] - 0.5 + Margin ||
      x[1] > g.Dimensions[1] - 0.5 + Margin || x[2] > g.Dimensions[2] - 0.5 + Margin;
  };

  if (p.Mode == CompositeMode::Additive)
  {
    // The line integral over every slice (the fill outside the volume included, as the
    // materialised pyramid holds it).
    const double segment = pyramid.DepthStep() * direction.norm();
    double sum = 0.0;
    for (int k = n - 1; k >= 0; --k)
    {
      double x[3];
      indexAt(k, x);
      const float value = outside(x) ? this->Params.Fill : this->Sample(ii, jj, k, x, row);
      sum += (value + p.AdditiveOffset) * segment;
    }
    samples += n;
    out[0] = static_cast<float>(sum);
    return;
  }

  // The slices where the ray is inside the volume (one more either side against rounding), when
  // the fill outside adds nothing; the index moves linearly from slice to slice.
  double first[3], last[3], velocity[3];
  indexAt(n - 1, first);
  indexAt(0, last);
  int kBegin = n - 1, kEnd = 0; // front to back: kBegin down to kEnd
  for (int a = 0; a < 3; ++a)
  {
    velocity[a] = (last[a] - first[a]) / (n - 1); // per slice towards the back
  }
  if (!this->FillVisible)
  {
    double s0 = 0.0, s1 = n - 1; // steps from the front slice
    for (int a = 0; a < 3 && s0 <= s1; ++a)
    {
      const double h = g.Dimensions[a] - 0.5 + Margin;
      if (std::abs(velocity[a]) < 1e-12)
      {
        if (first[a] < lo || first[a] > h)
        {
          s1 = -1.0;
        }
        continue;
      }
      double e0 = (lo - first[a]) / velocity[a], e1 = (h - first[a]) / velocity[a];
      if (e0 > e1)
      {
        std::swap(e0, e1);
      }
      s0 = std::max(s0, e0);
      s1 = std::min(s1, e1);
    }
    if (s0 > s1)
    {
      out[0] = out[1] = out[2] = out[3] = 0.0f;
      return;
    }
    kBegin = std::min(n - 1, n - 1 - static_cast<int>(std::floor(s0)) + 1);
    kEnd = std::max(0, n - 1 - static_cast<int>(std::ceil(s1)) - 1);
  }

  // Front to back with the plain kernel's arithmetic.
  const float exponent = static_cast<float>(pyramid.DepthStep() * direction.norm() / p.Table.UnitDistance);
  const float termination = static_cast<float>(p.TerminationTransmittance);
  const bool colour = p.Mode != CompositeMode::OpacityOnly;
  float T = 1.0f, R = 0.0f, G = 0.0f, B = 0.0f, A = 0.0f;
  for (int k = kBegin; k >= kEnd;)
  {
    double x[3];
    indexAt(k, x);
    float value = this->Params.Fill;
    if (!outside(x))
    {
      const int f[3] = { static_cast<int>(x[0] + 1.0) - 1, static_cast<int>(x[1] + 1.0) - 1,
                         static_cast<int>(x[2] + 1.0) - 1 };
      const bool interior = f[0] >= 0 && f[1] >= 0 && f[2] >= 0 && f[0] <= g.Dimensions[0] - 2 &&
        f[1] <= g.Dimensions[1] - 2 && f[2] <= g.Dimensions[2] - 2;
      if (interior && this->EmptyBrick(f))
      {
        // Jump to the first slice whose sample may lie in another brick.
        double steps = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a)
        {
          const int b = f[a] / BrickMap::Size;
          if (velocity[a] > 1e-12)
          {
            // The brick's far face, or where the interior ends (floor n - 2) when that is nearer:
            // beyond it lie the border shell and the fill, which are not the brick's.
            const double face = std::min(BrickMap::Size * (b + 1), g.Dimensions[a] - 1);
            steps = std::min(steps, (face - x[a]) / velocity[a]);
          }
          else if (velocity[a] < -1e-12)
          {
            steps = std::min(steps, (x[a] - BrickMap::Size * b) / -velocity[a]);
          }
        }
        k -= std::max(1, static_cast<int>(std::min(1e9, std::ceil(steps - 1e-6))));
        continue;
      }
      value = this->Sample(ii, jj, k, x, row);
      ++samples;
    }
    else if (!this->FillVisible)
    {
      --k;
      continue;
    }
    --k;
    const float t = TableIndex(value, this->Lowest, this->ToIndex, this->Entries);
    if (!(t > this->ZeroBelow && t < this->ZeroFrom))
    {
      continue;
    }
    const int e = std::min(static_cast<int>(t), this->Entries - 2);
    const float frac = t - static_cast<float>(e);
    const float* entry = this->Packed + 4 * static_cast<std::size_t>(e);
    const float tau = entry[0] + frac * (entry[4] - entry[0]);
    const float through = NegativeExp(-tau * exponent);
    const float weight = T * (1.0f - through);
    if (colour)
    {
      R += weight * (entry[1] + frac * (entry[5] - entry[1]));
      G += weight * (entry[2] + frac * (entry[6] - entry[2]));
      B += weight * (entry[3] + frac * (entry[7] - entry[3]));
    }
    A += weight;
    T *= through;
    if (!(T >= termination))
    {
      break;
    }
  }
  out[0] = colour ? R : A;
  out[1] = colour ? G : A;
  out[2] = colour ? B : A;
  out[3] = A;
}

std::size_t RayMarch::Rows(int rowBegin, int rowEnd, float* image) const
{
  const int w = this->Pyramid.Width();
  const int components = CompositeComponents(this->Composite.Mode);
  std::vector<float> row(static_cast<std::size_t>(w));
  std::size_t samples = 0;
  for (int jj = rowBegin; jj < rowEnd; ++jj)
  {
    float* out = image + static_cast<std::size_t>(jj) * w * components;
    for (int ii = 0; ii < w; ++ii)
    {
      this->Ray(ii, jj, row, out + static_cast<std::size_t>(ii) * components, samples);
    }
  }
  return samples;
}
} // namespace af
