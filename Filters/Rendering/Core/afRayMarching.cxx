#include "afRayMarching.h"

#include "afPerspectivePyramid.h"
#include "afPlainCompositing.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace af
{
namespace
{
/// Beyond this much past the half-voxel border a sample is the fill whatever the tolerance (as
/// the pyramid's linear slice resampler decides).
constexpr double Margin = 1e-3;

/// The plain kernel's table index of a scalar (afPlainCompositing's arithmetic).
inline float TableIndex(float s, float lowest, float toIndex, int entries)
{
  float t = (s - lowest) * toIndex;
  t = t > 0.0f ? t : 0.0f;
  const float last = static_cast<float>(entries - 1);
  return t < last ? t : last;
}

/// Samples ii .. ii + 7 of a tile row (continuous index row + ii step, all taps inside the
/// volume) into values[0 .. 7] by the vector kernel, unless all eight rays have terminated
/// (transmittances T[0 .. 7]).
void EightSamples(const BrickMap& bricks, const double row[3], const double step[3], int ii,
                  const float* T, float termination, float* values, std::size_t& samples)
{
  int live = 0;
  for (int q = 0; q < 8; ++q)
  {
    live += T[q] >= termination ? 1 : 0;
  }
  if (live > 0)
  {
    InterpolateBricked8(bricks, row, step, ii, values);
    samples += live;
  }
}
} // namespace

std::string CheckMarch(const PyramidGeometry& pyramid, const PyramidParams& pp,
                       const CompositeParams& p)
{
  if (pp.Interpolation != Kernel::Linear)
  {
    return "the interpolation is not linear";
  }
  if (pyramid.Supersampling != 1 || pyramid.BlurSigma() > 0)
  {
    return "the pyramid is antialiased or feathered";
  }
  if (p.Mode == CompositeMode::Gradient || (p.Mode == CompositeMode::Shaded && !p.SourceGradient))
  {
    return "the mode needs the pyramid's own gradients";
  }
  if (p.Mode != CompositeMode::Additive &&
      (p.Preintegrated || p.Second || p.Mask || !p.Mattes.empty()))
  {
    return "pre-integration, a second variable, a mask or a matte is set";
  }
  return "";
}

RayMarch::RayMarch(const float* voxels, const GridGeometry& volume, const BrickMap& bricks,
                   const PyramidGeometry& pyramid, const PyramidParams& pp,
                   const CompositeParams& p, const CompositeTables& tables)
  : Voxels(voxels)
  , Volume(volume)
  , Bricks(bricks)
  , Pyramid(pyramid)
  , Params(pp)
  , Composite(p)
  , Tables(tables)
{
  this->LastSlice = pyramid.Slices - 1;
  this->Maps.resize(pyramid.Slices);
  for (int k = 0; k < pyramid.Slices; ++k)
  {
    this->Maps[k] = SliceIndexMap(volume, pyramid, k);
  }
  this->Minv = pyramid.P.leftCols<3>().inverse();
  this->Source = -this->Minv * pyramid.P.col(3);
  this->Vector = BrickedVectorKernel(bricks);
  this->Empty.assign(bricks.Minimum.size(), 0);
  if (p.Mode == CompositeMode::Additive)
  {
    return; // every sample adds: nothing is skipped
  }
  const TransferTable& table = p.Table;
  if (p.Mode == CompositeMode::Shaded)
  {
    this->Gradients.emplace(p.SourceGradient, p.SourceGrid);
    this->GradientFromIndex =
      (p.SourceGrid.Spacing.cwiseInverse().asDiagonal() * p.SourceGrid.Direction.inverse())
        .transpose();
    ShadedLighting& l = this->LanesLighting;
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        l.Matrix[3 * r + c] = static_cast<float>(this->GradientFromIndex(r, c));
      }
    }
    l.Ambient = static_cast<float>(p.Ambient);
    l.Diffuse = static_cast<float>(p.Diffuse);
    l.Specular = static_cast<float>(p.Specular);
    l.SpecularPower = p.SpecularPower;
    for (const CompositeLight& light : p.Lights)
    {
      l.Intensity.push_back(static_cast<float>(light.Intensity));
    }
    for (int a = 0; a < 3; ++a)
    {
      l.Limit[a] = volume.Dimensions[a] - 1;
    }
    this->LanesVector = this->Vector && ShadedLanesVector(bricks);
  }
  this->Packed = tables.Packed.data();
  this->Entries = table.Entries();
  this->Lowest = static_cast<float>(table.Minimum);
  this->ToIndex = static_cast<float>((this->Entries - 1) / (table.Maximum - table.Minimum));
  this->Table.Packed = this->Packed;
  this->Table.Entries = this->Entries;
  this->Table.Lowest = this->Lowest;
  this->Table.ToIndex = this->ToIndex;
  this->Table.Colour = p.Mode != CompositeMode::OpacityOnly;
  TransparentEnds(this->Table, this->ZeroBelow, this->ZeroFrom);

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

std::size_t RayMarch::TileSlot(int i0, int j0) const
{
  const int across = (this->Pyramid.Width() + TileWidth - 1) / TileWidth;
  return static_cast<std::size_t>(j0) * across + i0 / TileWidth;
}

void RayMarch::KeepSamples(KeptSamples& keep)
{
  if (this->Composite.Mode == CompositeMode::Additive)
  {
    return; // its rays are not marched by tiles
  }
  const int across = (this->Pyramid.Width() + TileWidth - 1) / TileWidth;
  keep.Tiles.resize(static_cast<std::size_t>(this->Pyramid.Height()) * across);
  for (KeptSamples::Tile& tile : keep.Tiles)
  {
    tile.Box[1] = tile.Box[0] - 1; // no tile until this march keeps it
  }
  keep.Arenas.resize(KeptSamples::MostArenas);
  keep.Free.clear();
  for (std::size_t a = KeptSamples::MostArenas; a-- > 0;)
  {
    keep.Free.push_back(a); // arena 0 is taken first
  }
  for (KeptSamples::Arena& arena : keep.Arenas)
  {
    arena.Reset(); // its blocks stay
  }
  keep.Empty = this->Empty;
  keep.Light = this->Composite.Mode == CompositeMode::Shaded;
  keep.Lighting = this->LightingKey();
  keep.Width = this->Pyramid.Width();
  keep.Height = this->Pyramid.Height();
  keep.Stored = 0;
  this->Keep = &keep;
  this->Kept = nullptr;
}

bool RayMarch::ReadKeptSamples(const KeptSamples& kept)
{
  if (this->Composite.Mode == CompositeMode::Additive || kept.Width != this->Pyramid.Width() ||
      kept.Height != this->Pyramid.Height() || kept.Empty.size() != this->Empty.size())
  {
    return false;
  }
  for (std::size_t b = 0; b < this->Empty.size(); ++b)
  {
    if (kept.Empty[b] && !this->Empty[b])
    {
      return false; // its samples hold the brick's minimum, not what this table may show
    }
  }
  this->Kept = &kept;
  this->Keep = nullptr;
  this->KeptLight = kept.Light && this->Composite.Mode == CompositeMode::Shaded &&
    kept.Lighting == this->LightingKey();
  return true;
}

std::vector<double> RayMarch::LightingKey() const
{
  const CompositeParams& p = this->Composite;
  std::vector<double> key = { p.Ambient, p.Diffuse, p.Specular, p.SpecularPower };
  for (const CompositeLight& light : p.Lights)
  {
    key.insert(key.end(),
               { light.AtViewer ? 1.0 : 0.0, light.Direction.x(), light.Direction.y(),
                 light.Direction.z(), light.Intensity });
  }
  return key;
}

void RayMarch::UseVectorKernel(bool on)
{
  this->Vector = on && BrickedVectorKernel(this->Bricks);
  this->LanesVector = this->Vector && ShadedLanesVector(this->Bricks);
}

void RayMarch::MarchSlices(int first, int last)
{
  this->FirstSlice = std::max(0, first);
  this->LastSlice = std::min(this->Pyramid.Slices - 1, last);
}

double RayMarch::EmptyBrickShare() const
{
  if (this->Empty.empty())
  {
    return 0.0;
  }
  return static_cast<double>(std::count(this->Empty.begin(), this->Empty.end(), 1)) /
    this->Empty.size();
}

bool RayMarch::Outside(const double x[3]) const
{
  // Beyond the half-voxel border by more than the margin: the fill, whatever the tolerance.
  const GridGeometry& g = this->Volume;
  const double lo = -0.5 - Margin;
  return x[0] < lo || x[1] < lo || x[2] < lo || x[0] > g.Dimensions[0] - 0.5 + Margin ||
    x[1] > g.Dimensions[1] - 0.5 + Margin || x[2] > g.Dimensions[2] - 0.5 + Margin;
}

bool RayMarch::EmptyBrick(const int f[3]) const
{
  return this->Empty[this->BrickIndex(f)] != 0;
}

float RayMarch::Sample(int i, int j, int k, const double x[3]) const
{
  const GridGeometry& g = this->Volume;
  const int nx = g.Dimensions[0], ny = g.Dimensions[1], nz = g.Dimensions[2];
  const Mat4& map = this->Maps[k];
  const float fill = this->Params.Fill;
  if (this->Params.EndAtOuterSamples)
  {
    // As the warp tests it.
    double u[3];
    SliceSampleIndex(map, i, j, u);
    if (!SampleInsideVolume(u, g, true))
    {
      return fill;
    }
  }
  const int fx = static_cast<int>(x[0] + 1.0) - 1, fy = static_cast<int>(x[1] + 1.0) - 1,
            fz = static_cast<int>(x[2] + 1.0) - 1;
  if (fx < 0 || fy < 0 || fz < 0 || fx > nx - 2 || fy > ny - 2 || fz > nz - 2)
  {
    // The border shell: the general resampler's sample at the same index, as the pyramid's
    // resampler takes it.
    return ResampleAt(this->Voxels, g, Kernel::Linear, x, fill);
  }
  const int f[3] = { fx, fy, fz };
  return InterpolateBricked(this->Bricks, f, x);
}

void RayMarch::Ray(int ii, int jj, float* out, std::size_t& samples) const
{
  // The line integral over the slices, summed as the Additive mode sums the pyramid's: every
  // slice, or with the volume's grid given only the samples inside the volume.
  const PyramidGeometry& pyramid = this->Pyramid;
  const Vec3 direction = this->Minv * Vec3(pyramid.I0 + ii, pyramid.J0 + jj, 1.0);
  const double segment = pyramid.DepthStep() * direction.norm();
  double sum = 0.0;
  for (int k = this->LastSlice; k >= this->FirstSlice; --k)
  {
    const Mat4& m = this->Maps[k];
    double x[3];
    for (int a = 0; a < 3; ++a)
    {
      x[a] = (m(a, 3) + jj * m(a, 1)) + ii * m(a, 0);
    }
    if (this->Composite.AdditiveVolume.Dimensions[0] > 0 &&
        !SampleInsideVolume(x, this->Composite.AdditiveVolume,
                            this->Composite.AdditiveEndsAtOuterSamples))
    {
      continue; // the fill: a radiograph of the volume alone leaves it out
    }
    const float value = this->Outside(x) ? this->Params.Fill : this->Sample(ii, jj, k, x);
    if (std::isnan(value))
    {
      continue; // a sample with no value adds nothing, as the materialised path leaves it out
    }
    sum += (value + this->Composite.AdditiveOffset) * segment;
  }
  samples += std::max(0, this->LastSlice - this->FirstSlice + 1);
  out[0] = static_cast<float>(sum);
}

float RayMarch::Interpolate(const int f[3], const double x[3]) const
{
  return InterpolateBricked(this->Bricks, f, x);
}

void RayMarch::InteriorSamples(int i0, int i1, int j0, int j1, int k, const float* T,
                               float termination, float* values, std::size_t& samples) const
{
  // Every sample's taps lie inside the volume: no bounds, no fill, no border shell.
  const Mat4& m = this->Maps[k];
  const int tw = i1 - i0;
  const double step[3] = { m(0, 0), m(1, 0), m(2, 0) };
  for (int jj = j0; jj < j1; ++jj)
  {
    const double row[3] = { m(0, 3) + jj * m(0, 1), m(1, 3) + jj * m(1, 1),
                            m(2, 3) + jj * m(2, 1) };
    int ii = i0;
    if (this->Vector)
    {
      // Eight rays at a time; a group whose rays have all terminated is passed over.
      for (; ii + 8 <= i1; ii += 8)
      {
        const int at = (jj - j0) * tw + ii - i0;
        EightSamples(this->Bricks, row, step, ii, T + at, termination, values + at, samples);
      }
    }
    for (; ii < i1; ++ii)
    {
      const int at = (jj - j0) * tw + ii - i0;
      if (!(T[at] >= termination))
      {
        continue;
      }
      const double x[3] = { row[0] + ii * m(0, 0), row[1] + ii * m(1, 0), row[2] + ii * m(2, 0) };
      const int f[3] = { static_cast<int>(x[0]), static_cast<int>(x[1]), static_cast<int>(x[2]) };
      const std::size_t brick = this->BrickIndex(f);
      if (this->Empty[brick])
      {
        // A value of the brick's range: the table gives it no extinction, as it gives the sample
        // itself, so the compositing leaves the pixel as it is.
        values[at] = this->Bricks.Minimum[brick];
        continue;
      }
      values[at] = this->Interpolate(f, x);
      ++samples;
    }
  }
}

void RayMarch::BorderSamples(int i0, int i1, int j0, int j1, int k, const float* T,
                             float termination, float* values,
                             std::size_t& samples) const
{
  const GridGeometry& g = this->Volume;
  const Mat4& m = this->Maps[k];
  const int tw = i1 - i0;
  const double step[3] = { m(0, 0), m(1, 0), m(2, 0) };
  for (int jj = j0; jj < j1; ++jj)
  {
    const double start[3] = { m(0, 3) + jj * m(0, 1), m(1, 3) + jj * m(1, 1),
                              m(2, 3) + jj * m(2, 1) };
    for (int ii = i0; ii < i1; ++ii)
    {
      const int at = (jj - j0) * tw + ii - i0;
      // Eight rays at a time where all their taps lie inside the volume (most of a border tile
      // is), as InteriorSamples does.
      if (this->Vector && (ii - i0) % 8 == 0 && ii + 8 <= i1 &&
          RunInside(g, start, step, ii, 8, 0))
      {
        EightSamples(this->Bricks, start, step, ii, T + at, termination, values + at, samples);
        ii += 7;
        continue;
      }
      if (!(T[at] >= termination))
      {
        continue;
      }
      double x[3];
      for (int a = 0; a < 3; ++a)
      {
        x[a] = (m(a, 3) + jj * m(a, 1)) + ii * m(a, 0);
      }
      if (this->Outside(x))
      {
        values[at] = this->Params.Fill;
        continue;
      }
      const int f[3] = { static_cast<int>(x[0] + 1.0) - 1, static_cast<int>(x[1] + 1.0) - 1,
                         static_cast<int>(x[2] + 1.0) - 1 };
      const bool inner = f[0] >= 0 && f[1] >= 0 && f[2] >= 0 && f[0] <= g.Dimensions[0] - 2 &&
        f[1] <= g.Dimensions[1] - 2 && f[2] <= g.Dimensions[2] - 2;
      if (inner && this->EmptyBrick(f))
      {
        values[at] = this->Bricks.Minimum[this->BrickIndex(f)];
        continue;
      }
      // Interior floors lie within the outer sample centres: only the shell needs Sample's tests.
      values[at] = inner ? this->Interpolate(f, x) : this->Sample(ii, jj, k, x);
      ++samples;
    }
  }
}

template <bool Shaded>
void RayMarch::Tile(int i0, int i1, int j0, int j1, Scratch& scratch, float* image,
                    std::size_t& samples) const
{
  const PyramidGeometry& pyramid = this->Pyramid;
  const CompositeParams& p = this->Composite;
  const GridGeometry& g = this->Volume;
  const int n = pyramid.Slices, tw = i1 - i0, th = j1 - j0, count = tw * th;
  // Per pixel of the tile: its segment's exponent, the accumulators, the slice's samples.
  float exponent[TileWidth * TileHeight], values[TileWidth * TileHeight];
  float lights[TileWidth * TileHeight]; // Shaded: the light of a slice's samples, to keep
  float T[TileWidth * TileHeight], R[TileWidth * TileHeight], G[TileWidth * TileHeight],
    B[TileWidth * TileHeight], A[TileWidth * TileHeight];
  for (int jj = j0; jj < j1; ++jj)
  {
    for (int ii = i0; ii < i1; ++ii)
    {
      const Vec3 direction = this->Minv * Vec3(pyramid.I0 + ii, pyramid.J0 + jj, 1.0);
      exponent[(jj - j0) * tw + ii - i0] =
        static_cast<float>(pyramid.DepthStep() * direction.norm() / p.Table.UnitDistance);
    }
  }
  if (Shaded)
  {
    // Each ray's constants: direction, segment, lighting, and the index step to its segments'
    // front ends (half the index step between the nearest and the farthest slice per slice).
    const Mat4& nearest = this->Maps[n - 1];
    const Mat4& farthest = this->Maps[0];
    for (int jj = j0; jj < j1; ++jj)
    {
      for (int ii = i0; ii < i1; ++ii)
      {
        const int at = (jj - j0) * tw + ii - i0;
        const Vec3 direction = this->Minv * Vec3(pyramid.I0 + ii, pyramid.J0 + jj, 1.0);
        scratch.Direction[at] = direction;
        RayLighting& lighting = scratch.Lighting[at];
        PrepareLighting(p, direction, lighting);
        const std::size_t stride = scratch.Direction.size();
        for (std::size_t l = 0; l < lighting.Towards.size(); ++l)
        {
          for (int c = 0; c < 3; ++c)
          {
            scratch.Lit[(6 * l + c) * stride + at] = static_cast<float>(lighting.Towards[l](c));
            scratch.Lit[(6 * l + 3 + c) * stride + at] = static_cast<float>(lighting.Half[l](c));
          }
        }
        for (int a = 0; a < 3; ++a)
        {
          const double xn = (nearest(a, 3) + jj * nearest(a, 1)) + ii * nearest(a, 0);
          const double xo = (farthest(a, 3) + jj * farthest(a, 1)) + ii * farthest(a, 0);
          scratch.Front[a * stride + at] = 0.5 * (xn - xo) / (n - 1);
        }
      }
    }
  }
  std::fill(T, T + count, 1.0f);
  std::fill(R, R + count, 0.0f);
  std::fill(G, G + count, 0.0f);
  std::fill(B, B + count, 0.0f);
  std::fill(A, A + count, 0.0f);
  const float termination = static_cast<float>(p.TerminationTransmittance);
  const double lo = -0.5 - Margin;
  int active = count;
  // The samples kept for a later march, or read from an earlier one (KeptSamples).
  const int box[4] = { i0, i1, j0, j1 };
  KeptSamples::Tile* keep = nullptr;
  const KeptSamples::Tile* kept = nullptr;
  std::size_t cursor = 0;
  if (this->Keep && scratch.Arena)
  {
    keep = &this->Keep->Tiles[this->TileSlot(i0, j0)];
    std::copy(box, box + 4, keep->Box);
    keep->Arena = scratch.ArenaIndex;
    keep->First = scratch.Arena->Slices.size();
    keep->Count = 0;
  }
  else if (this->Kept)
  {
    kept = &this->Kept->Tiles[this->TileSlot(i0, j0)];
    kept = std::equal(box, box + 4, kept->Box) ? kept : nullptr;
  }
  // Front to back: k = n - 1 is the nearest slice.
  for (int k = this->LastSlice; k >= this->FirstSlice && active > 0; --k)
  {
    // The tile's samples on this slice lie in the box of its corners' (the map is affine).
    const Mat4& m = this->Maps[k];
    double low[3], high[3];
    for (int a = 0; a < 3; ++a)
    {
      const double x00 = (m(a, 3) + j0 * m(a, 1)) + i0 * m(a, 0);
      const double x10 = (m(a, 3) + j0 * m(a, 1)) + (i1 - 1) * m(a, 0);
      const double x01 = (m(a, 3) + (j1 - 1) * m(a, 1)) + i0 * m(a, 0);
      const double x11 = (m(a, 3) + (j1 - 1) * m(a, 1)) + (i1 - 1) * m(a, 0);
      low[a] = std::min(std::min(x00, x10), std::min(x01, x11));
      high[a] = std::max(std::max(x00, x10), std::max(x01, x11));
    }
    bool away = false, interior = true;
    for (int a = 0; a < 3; ++a)
    {
      away = away || high[a] < lo || low[a] > g.Dimensions[a] - 0.5 + Margin;
      // Rounding may move a corner's own index by an ulp: a little margin inside.
      interior = interior && low[a] >= 1e-6 && high[a] < g.Dimensions[a] - 1 - 1e-6;
    }
    if (away && !this->FillVisible)
    {
      continue; // the whole tile is outside the volume here, and the fill adds nothing
    }
    if (interior && this->EmptyBricks(low, high))
    {
      continue; // every sample lies in a brick the transfer function leaves empty
    }
    // The samples, or those a march that kept them read.
    const float* sampled = values;
    std::size_t entry = 0;
    const bool read =
      kept && this->Kept->Read(*kept, k, T, count, termination, cursor, sampled, entry);
    if (!read)
    {
      if (interior)
      {
        this->InteriorSamples(i0, i1, j0, j1, k, T, termination, values, samples);
      }
      else
      {
        this->BorderSamples(i0, i1, j0, j1, k, T, termination, values, samples);
      }
      sampled = values;
    }
    float* room =
      keep ? this->Keep->Keep(*keep, *scratch.Arena, k, T, values, count, termination) : nullptr;
    keep = room ? keep : nullptr;
    if (Shaded)
    {
      PlainState tile;
      tile.T = T;
      tile.R = R;
      tile.G = G;
      tile.B = B;
      tile.A = A;
      SliceLight light;
      light.Out = keep ? lights : nullptr;
      if (read && this->KeptLight)
      {
        const KeptSamples::Arena& arena = this->Kept->Arenas[kept->Arena];
        light.Kept = sampled + count;
        light.KeptLit = arena.Live.data() + 4 * entry + 2;
      }
      active -=
        this->ShadeSlice(i0, i1, j0, j1, k, sampled, exponent, scratch, tile, termination, light);
      if (keep)
      {
        // The light of the samples it lit, after them; which those are, after the live rays.
        StoreSamples(room + count, lights, count);
        std::copy(light.Lit, light.Lit + 2, scratch.Arena->Live.end() - 2);
      }
      continue;
    }
    for (int r = 0; r < th; ++r)
    {
      PlainState state;
      state.T = T + r * tw;
      state.R = R + r * tw;
      state.G = G + r * tw;
      state.B = B + r * tw;
      state.A = A + r * tw;
      active -= CompositePlainRow(sampled + r * tw, tw, this->Table, this->ZeroBelow,
                                  this->ZeroFrom, exponent + r * tw, termination, state);
    }
  }
  if (this->Keep && scratch.Arena)
  {
    this->Keep->Done(this->Keep->Tiles[this->TileSlot(i0, j0)], count);
  }
  const int w = pyramid.Width();
  const bool grey = !this->Table.Colour;
  for (int jj = j0; jj < j1; ++jj)
  {
    float* out = image + (static_cast<std::size_t>(jj) * w + i0) * 4;
    for (int ii = 0; ii < tw; ++ii)
    {
      const int at = (jj - j0) * tw + ii;
      out[4 * ii] = grey ? A[at] : R[at];
      out[4 * ii + 1] = grey ? A[at] : G[at];
      out[4 * ii + 2] = grey ? A[at] : B[at];
      out[4 * ii + 3] = A[at];
    }
  }
}

std::size_t RayMarch::Rows(int rowBegin, int rowEnd, float* image) const
{
  const int w = this->Pyramid.Width();
  Scratch scratch;
  // An arena to keep this call's samples in, given back however the call ends.
  struct Taken
  {
    KeptSamples* Keep;
    std::size_t Arena;
    ~Taken()
    {
      if (this->Keep && this->Arena < KeptSamples::MostArenas)
      {
        this->Keep->ReturnArena(this->Arena);
      }
    }
  } taken{ this->Keep, this->Keep ? this->Keep->TakeArena() : KeptSamples::MostArenas };
  if (taken.Arena < KeptSamples::MostArenas)
  {
    scratch.ArenaIndex = taken.Arena;
    scratch.Arena = &this->Keep->Arenas[taken.Arena];
  }
  std::size_t samples = 0;
  if (this->Composite.Mode == CompositeMode::Additive)
  {
    for (int jj = rowBegin; jj < rowEnd; ++jj)
    {
      for (int ii = 0; ii < w; ++ii)
      {
        this->Ray(ii, jj, image + static_cast<std::size_t>(jj) * w + ii, samples);
      }
    }
    return samples;
  }
  if (this->Composite.Mode == CompositeMode::Shaded)
  {
    constexpr std::size_t rays = TileWidth * TileHeight;
    scratch.Direction.resize(rays);
    scratch.Front.resize(3 * rays);
    scratch.Lighting.resize(rays);
    scratch.Lit.resize(6 * this->Composite.Lights.size() * rays);
  }
  // Tiles of neighbouring rays march together: their samples on a slice share cache lines and
  // bricks, and the plain kernel composites a tile row at once.
  for (int j0 = rowBegin; j0 < rowEnd; j0 += TileHeight)
  {
    for (int i0 = 0; i0 < w; i0 += TileWidth)
    {
      if (this->Composite.Mode == CompositeMode::Shaded)
      {
        this->Tile<true>(i0, std::min(w, i0 + TileWidth), j0, std::min(rowEnd, j0 + TileHeight),
                         scratch, image, samples);
      }
      else
      {
        this->Tile<false>(i0, std::min(w, i0 + TileWidth), j0, std::min(rowEnd, j0 + TileHeight),
                          scratch, image, samples);
      }
    }
  }
  return samples;
}

std::size_t RayMarch::BrickIndex(const int f[3]) const
{
  return this->Bricks.BrickOf(f);
}

bool RayMarch::EmptyBricks(const double low[3], const double high[3]) const
{
  int b0[3], b1[3];
  for (int a = 0; a < 3; ++a)
  {
    b0[a] = static_cast<int>(low[a]) / BrickMap::Size;
    b1[a] = std::min(static_cast<int>(high[a]) / BrickMap::Size, this->Bricks.Bricks[a] - 1);
  }
  const std::array<int, 3>& n = this->Bricks.Bricks;
  for (int z = b0[2]; z <= b1[2]; ++z)
  {
    for (int y = b0[1]; y <= b1[1]; ++y)
    {
      for (int x = b0[0]; x <= b1[0]; ++x)
      {
        if (!this->Empty[(static_cast<std::size_t>(z) * n[1] + y) * n[0] + x])
        {
          return false;
        }
      }
    }
  }
  return true;
}
} // namespace af
