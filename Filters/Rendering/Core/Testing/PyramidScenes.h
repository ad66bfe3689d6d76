// Scenes for the rendering tests: C-arm cameras, volume grids, pyramids built serially, random
// transfer tables, and the core's compositing of a pyramid.
#pragma once

#include "afMaterialClassification.h"
#include "afOverCompositing.h"
#include "afPerspectivePyramid.h"
#include "afProjection.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>
#include <vector>

namespace aftest
{
/// A C-arm camera: source `distance` mm from `target` along `towardsSource`, detector 1000 mm from
/// the source, 0.4 mm pixels, piercing point (u0, v0), image rows along `down`.
inline af::Mat34 Camera(const af::Vec3& target, const af::Vec3& towardsSource, const af::Vec3& down,
                        double distance = 750.0, double u0 = 255.5, double v0 = 255.5)
{
  const af::Mat3 R = af::RotationLookingAlong(-towardsSource, down);
  af::Mat3 K;
  K << 2500.0, 0.0, u0, 0.0, 2500.0, v0, 0.0, 0.0, 1.0;
  const af::Vec3 C = target + distance * towardsSource.normalized();
  return af::ComposeProjection(K, R, -R * C);
}

/// A camera looking along +z from `distance` mm before the origin, `pixelsPerMm` at the origin,
/// piercing point (256, 256): the PSF experiments' geometry.
inline af::Mat34 AlongZ(double distance, double pixelsPerMm)
{
  af::Mat3 K;
  const double f = pixelsPerMm * distance;
  K << f, 0, 256, 0, f, 256, 0, 0, 1;
  return af::ComposeProjection(K, af::Mat3::Identity(), af::Vec3(0, 0, distance));
}

inline af::GridGeometry Grid(const af::Vec3& origin, const af::Vec3& spacing, int n,
                             const af::Mat3& direction = af::Mat3::Identity())
{
  af::GridGeometry g;
  g.Dimensions = { n, n, n };
  g.Origin = origin;
  g.Spacing = spacing;
  g.Direction = direction;
  return g;
}

inline af::Vec3 PointOf(const af::GridGeometry& g, const af::Vec3& index)
{
  return g.Origin + g.Direction * g.Spacing.cwiseProduct(index);
}

/// f(X) = a . (X - centre), sampled on the grid.
inline std::vector<float> LinearVolume(const af::GridGeometry& g, const af::Vec3& a,
                                       const af::Vec3& centre)
{
  std::vector<float> v(af::VoxelCount(g));
  std::size_t n = 0;
  for (int k = 0; k < g.Dimensions[2]; ++k)
    for (int j = 0; j < g.Dimensions[1]; ++j)
      for (int i = 0; i < g.Dimensions[0]; ++i)
        v[n++] = static_cast<float>(a.dot(PointOf(g, af::Vec3(i, j, k)) - centre));
  return v;
}

inline void Serial(std::size_t count, const std::function<void(std::size_t, std::size_t)>& work)
{
  work(0, count);
}

inline std::vector<float> Build(const std::vector<float>& voxels, const af::GridGeometry& g,
                                const af::PyramidGeometry& pyramid, const af::PyramidParams& params)
{
  const std::vector<float> prepared =
    af::PreparePyramidInput(voxels.data(), g, pyramid, params, Serial);
  const float* samples = prepared.empty() ? voxels.data() : prepared.data();
  std::vector<float> out(static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() *
                         pyramid.Slices);
  af::ResamplePyramidSlices(samples, g, pyramid, params, 0, pyramid.Slices, out.data());
  return out;
}

inline af::PyramidParams Params(af::Kernel kernel = af::Kernel::Linear)
{
  af::PyramidParams p;
  p.ImageSize[0] = p.ImageSize[1] = 512;
  p.Interpolation = kernel;
  p.Fill = -1000.0f;
  return p;
}

/// A table with random colours and opacities over [lo, hi].
inline af::TransferTable RandomTable(int entries, double lo, double hi, unsigned seed,
                                     double maxOpacity)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  af::TransferTable t;
  t.Minimum = lo;
  t.Maximum = hi;
  for (int e = 0; e < entries; ++e)
  {
    for (int c = 0; c < 3; ++c)
    {
      t.Colour.push_back(u(rng));
    }
    t.Opacity.push_back(static_cast<float>(maxOpacity) * u(rng));
  }
  return t;
}

/// The pyramid's samples composited by the core in `splits` row bands (threads' splits).
inline std::vector<float> Render(const std::vector<float>& samples,
                                 const af::PyramidGeometry& pyramid, const af::CompositeParams& p,
                                 int splits = 1)
{
  std::string error = af::CheckComposite(p);
  EXPECT_EQ(error, "");
  std::vector<float> image(static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() *
                           af::CompositeComponents(p.Mode));
  const double g =
    p.GradientScale > 0 ? p.GradientScale : 0.5 * af::LargestGradient(samples.data(), pyramid);
  const int h = pyramid.Height();
  for (int s = 0; s < splits; ++s)
  {
    af::CompositeRows(samples.data(), pyramid, p, g, s * h / splits, (s + 1) * h / splits,
                      image.data());
  }
  return image;
}

/// A volume's grid, its camera, the pyramid planned for them and its samples.
struct Scene
{
  af::GridGeometry Grid;
  af::Mat34 P;
  af::PyramidGeometry Pyramid;
  std::vector<float> Samples;
};

/// Plan and fill the pyramid of `voxels` under P (serially).
inline Scene Pyramid(const std::vector<float>& voxels, const af::GridGeometry& g,
                     const af::Mat34& P, af::PyramidParams params = Params())
{
  Scene s;
  s.Grid = g;
  s.P = P;
  EXPECT_EQ(af::PlanPyramid(g, P, params, s.Pyramid), "");
  s.Samples = Build(voxels, g, s.Pyramid, params);
  return s;
}

/// A cube of 21^3 uniform random samples in 0..100, 1 mm voxels, centred on the origin.
inline std::vector<float> RandomCube(unsigned seed, af::GridGeometry& g)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 100.0f);
  g = Grid(af::Vec3(-10, -10, -10), af::Vec3(1, 1, 1), 21);
  std::vector<float> voxels(af::VoxelCount(g));
  for (float& v : voxels)
  {
    v = u(rng);
  }
  return voxels;
}

/// White everywhere, the given opacities evenly over 0..100.
inline af::TransferTable WhiteTable(const std::vector<float>& opacities)
{
  af::TransferTable t;
  t.Minimum = 0;
  t.Maximum = 100;
  t.Colour.assign(3 * opacities.size(), 1.0f);
  t.Opacity = opacities;
  return t;
}
} // namespace aftest
