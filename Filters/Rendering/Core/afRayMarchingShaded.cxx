// The fused path's Shaded compositing (afRayMarching.h): each sample's light from the volume's own
// gradients, eight neighbouring rays at a time (afShadedLanes.h), in double where a sample lies at
// the volume's edge or its two gradients are too close to call; the plain kernel composites the
// lit samples (CompositeLitRow).
#include "afRayMarching.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace af
{
namespace
{
/// Bits at .. at + 7 of a tile's two-word ray mask (a group of eight rays may straddle the words
/// where the tile is narrower than its width).
unsigned LaneBits(const std::uint64_t mask[2], int at)
{
  const int word = at / 64, bit = at % 64;
  std::uint64_t bits = mask[word] >> bit;
  if (bit > 56 && word == 0)
  {
    bits |= mask[1] << (64 - bit);
  }
  return static_cast<unsigned>(bits & 0xFFu);
}

void AddLaneBits(std::uint64_t mask[2], int at, unsigned lanes)
{
  const int word = at / 64, bit = at % 64;
  mask[word] |= static_cast<std::uint64_t>(lanes) << bit;
  if (bit > 56 && word == 0)
  {
    mask[1] |= static_cast<std::uint64_t>(lanes) >> (64 - bit);
  }
}
} // namespace

Vec3 RayMarch::GradientAt(const double x[3], double z, const Vec3& direction) const
{
  const GridGeometry& g = this->Volume;
  const bool bricked = !this->Bricks.Gradients.empty() && x[0] >= 0.0 && x[1] >= 0.0 &&
    x[2] >= 0.0 && x[0] < g.Dimensions[0] - 1 && x[1] < g.Dimensions[1] - 1 &&
    x[2] < g.Dimensions[2] - 1;
  if (!bricked)
  {
    return this->Gradients->At(this->Source + z * direction);
  }
  // Trilinear in double, as the field interpolates (the choice between the sample's and the
  // front's gradient must not flip on rounding).
  const int f[3] = { static_cast<int>(x[0]), static_cast<int>(x[1]), static_cast<int>(x[2]) };
  double index[3];
  InterpolateBrickedGradient(this->Bricks, f, x, index);
  return this->GradientFromIndex * Vec3(index[0], index[1], index[2]);
}

int RayMarch::ShadeSlice(int i0, int i1, int j0, int j1, int k, const float* values,
                         const float* exponent, const Scratch& rays, const PlainState& tile,
                         float termination, SliceLight& lit) const
{
  // The plain kernel's classification and compositing, each sample's colour weighed by its
  // light: the light of eight neighbouring rays at a time in single precision from the bricked
  // gradients (ShadeLanes), in double from the gradient field where a sample lies at the volume's
  // edge or its two gradients are too close to call in single precision.
  const PyramidGeometry& pyramid = this->Pyramid;
  const CompositeParams& p = this->Composite;
  const double z = pyramid.Depth(k), step = pyramid.DepthStep();
  const Mat4& m = this->Maps[k];
  constexpr int Width = ShadedLanes::Width;
  ShadedLanes lanes;
  lanes.Stride = rays.Direction.size();
  lanes.Step[0] = m(0, 0);
  lanes.Step[1] = m(1, 0);
  lanes.Step[2] = m(2, 0);
  const int tw = i1 - i0;
  float light[TileWidth];
  int terminated = 0;
  for (int jj = j0; jj < j1; ++jj)
  {
    for (int a = 0; a < 3; ++a)
    {
      lanes.Row[a] = m(a, 3) + jj * m(a, 1);
    }
    const int row = (jj - j0) * tw;
    bool any = false;
    std::fill(light, light + tw, 0.0f); // read (and weighed by zero) where no lane is visible
    for (int g0 = i0; g0 < i1; g0 += Width)
    {
      const int first = row + g0 - i0;
      lanes.Lanes = std::min(Width, i1 - g0);
      const unsigned visible =
        VisibleLanes(values + first, lanes.Lanes, this->Table, this->ZeroBelow, this->ZeroFrom,
                     tile.T + first, termination, this->Vector);
      if (visible == 0)
      {
        continue;
      }
      any = true;
      // The lanes a kept march lit already take its light (the same gradients and lighting).
      unsigned need = visible;
      if (lit.Kept)
      {
        const unsigned have = LaneBits(lit.KeptLit, first) & visible;
        for (unsigned rest = have; rest != 0; rest &= rest - 1)
        {
          const int q = __builtin_ctz(rest);
          light[g0 - i0 + q] = lit.Kept[first + q];
        }
        need = visible & ~have;
      }
      AddLaneBits(lit.Lit, first, visible);
      if (need == 0)
      {
        continue;
      }
      lanes.Pixel = g0;
      lanes.Front = rays.Front.data() + first;
      lanes.Lit = rays.Lit.data() + first;
      for (int q = 0; q < Width; ++q)
      {
        lanes.Shade[q] = q < lanes.Lanes && (need >> q & 1u) != 0;
      }
      // The light of each lane from the bricked gradients at its sample and its segment's front
      // end, half a slice nearer (the index is affine along the ray, so the front's index is
      // half a slice's index step nearer); without bricked gradients only the points.
      ShadeLanes(this->Bricks, this->LanesLighting, lanes, this->LanesVector);
      for (unsigned rest = need; rest != 0; rest &= rest - 1)
      {
        const int q = __builtin_ctz(rest);
        light[g0 - i0 + q] = lanes.Light[q];
      }
      for (unsigned rest = lanes.Double; rest != 0; rest &= rest - 1)
      {
        const int q = __builtin_ctz(rest);
        const Vec3& direction = rays.Direction[first + q];
        Vec3 gradient = this->GradientAt(lanes.Point[q][0], z, direction);
        const Vec3 atFront = this->GradientAt(lanes.Point[q][1], z - 0.5 * step, direction);
        gradient = atFront.squaredNorm() > gradient.squaredNorm() ? atFront : gradient;
        light[g0 - i0 + q] = static_cast<float>(Lighting(p, gradient, rays.Lighting[first + q]));
      }
    }
    if (!any)
    {
      continue;
    }
    if (lit.Out)
    {
      std::copy(light, light + tw, lit.Out + row);
    }
    PlainState state;
    state.T = tile.T + row;
    state.R = tile.R + row;
    state.G = tile.G + row;
    state.B = tile.B + row;
    state.A = tile.A + row;
    terminated += CompositeLitRow(values + row, tw, this->Table, this->ZeroBelow, this->ZeroFrom,
                                  exponent + row, light, termination, state, this->Vector);
  }
  return terminated;
}
} // namespace af
