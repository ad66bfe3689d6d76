// The fused path's Shaded compositing (afRayMarching.h): each sample's light from the volume's own
// gradients, eight neighbouring rays at a time (afShadedLanes.h), in double where a sample lies at
// the volume's edge or its two gradients are too close to call.
#include "afRayMarching.h"

#include <algorithm>
#include <cmath>

namespace af
{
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
                         const Scratch& rays, float* live, double* T, double* C, double* A) const
{
  // The general compositing's Shaded arithmetic (afCompositeRows.cxx), eight neighbouring rays at
  // a time: their light in single precision from the bricked gradients (ShadeLanes), in double
  // from the gradient field where a sample lies at the volume's edge or the two gradients of a
  // sample are too close to call in single precision.
  const PyramidGeometry& pyramid = this->Pyramid;
  const CompositeParams& p = this->Composite;
  const TransferTable& table = p.Table;
  const std::vector<double>& extinction = this->Tables.Extinction;
  const int entries = table.Entries(), tw = i1 - i0;
  const double scale = (entries - 1) / (table.Maximum - table.Minimum);
  const double z = pyramid.Depth(k), step = pyramid.DepthStep();
  const Mat4& m = this->Maps[k];
  constexpr int Width = ShadedLanes::Width;
  ShadedLanes lanes;
  lanes.Stride = rays.Direction.size();
  lanes.Step[0] = m(0, 0);
  lanes.Step[1] = m(1, 0);
  lanes.Step[2] = m(2, 0);
  int terminated = 0;
  for (int jj = j0; jj < j1; ++jj)
  {
    for (int a = 0; a < 3; ++a)
    {
      lanes.Row[a] = m(a, 3) + jj * m(a, 1);
    }
    for (int g0 = i0; g0 < i1; g0 += Width)
    {
      const int first = (jj - j0) * tw + g0 - i0;
      lanes.Lanes = std::min(Width, i1 - g0);
      lanes.Pixel = g0;
      lanes.Front = rays.Front.data() + first;
      lanes.Lit = rays.Lit.data() + first;
      // Which lanes add to their pixel, and their table entries.
      int e[Width];
      double f[Width], tau[Width];
      bool* shade = lanes.Shade;
      bool any = false;
      for (int q = 0; q < lanes.Lanes; ++q)
      {
        const int at = first + q;
        shade[q] = lanes.Fast[q] = false;
        if (!(live[at] > 0.0f))
        {
          continue;
        }
        const double t = TableCoordinate(values[at], table.Minimum, scale, entries);
        e[q] = std::min(static_cast<int>(t), entries - 2);
        f[q] = t - e[q];
        tau[q] = (1.0 - f[q]) * extinction[e[q]] + f[q] * extinction[e[q] + 1];
        shade[q] = tau[q] > 0.0;
        any = any || shade[q];
      }
      if (!any)
      {
        continue;
      }
      // The light of each lane from the bricked gradients at its sample and its segment's front
      // end, half a slice nearer (the index is affine along the ray, so the front's index is
      // half a slice's index step nearer); without bricked gradients only the points.
      ShadeLanes(this->Bricks, this->LanesLighting, lanes, this->LanesVector);
      for (int q = 0; q < lanes.Lanes; ++q)
      {
        if (!shade[q])
        {
          continue;
        }
        const int at = first + q;
        double light = lanes.Light[q];
        if (!lanes.Fast[q] || lanes.Tie[q])
        {
          const Vec3& direction = rays.Direction[at];
          Vec3 gradient = this->GradientAt(lanes.Point[q][0], z, direction);
          const Vec3 atFront = this->GradientAt(lanes.Point[q][1], z - 0.5 * step, direction);
          gradient = atFront.squaredNorm() > gradient.squaredNorm() ? atFront : gradient;
          light = Lighting(p, gradient, rays.Lighting[at]);
        }
        const double a = 1.0 - std::exp(static_cast<float>(-tau[q] * rays.Segment[at]));
        const double weight = T[at] * a;
        for (int c = 0; c < 3; ++c)
        {
          const double colour =
            (1.0 - f[q]) * table.Colour[3 * e[q] + c] + f[q] * table.Colour[3 * e[q] + 3 + c];
          C[3 * at + c] += weight * light * colour;
        }
        A[at] += weight;
        T[at] *= 1.0 - a;
        if (T[at] < p.TerminationTransmittance)
        {
          live[at] = 0.0f;
          ++terminated;
        }
      }
    }
  }
  return terminated;
}
} // namespace af
