// Over compositing of a perspective pyramid: the over operator against a double-precision
// back-to-front reference, opacity independent of the slice spacing, gradients in frame mm,
// shading, mattes, thread independence, pre-integrated classification (exact on a constant ray,
// catching a narrow peak) and bad parameters (the plain kernel has its own file,
// TestPlainCompositing.cxx).
#include "PyramidScenes.h"
#include "afOverCompositing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

using namespace aftest;

TEST(OverCompositing, MatchesADoublePrecisionBackToFrontReference)
{
  af::GridGeometry g;
  const std::vector<float> voxels = RandomCube(3, g);
  // A tiny image: 24 x 24 pixels looking at the cube.
  const af::Mat34 P =
    Camera(af::Vec3::Zero(), af::Vec3(0.2, 1, 0.3), af::Vec3(0, 0, -1), 700.0, 11.5, 12.5);
  af::PyramidParams params = Params();
  params.ImageSize[0] = params.ImageSize[1] = 24;
  Scene s = Pyramid(voxels, g, P, params);
  af::CompositeParams p;
  p.Mode = af::CompositeMode::ColourOpacity;
  p.Table = RandomTable(64, -20.0, 120.0, 5, 0.3);
  p.Table.UnitDistance = 0.7;
  p.TerminationTransmittance = 0.0; // the reference does not stop early
  const std::vector<float> image = Render(s.Samples, s.Pyramid, p);

  // Reference: back to front (far slice first), double precision.
  const af::PyramidGeometry& q = s.Pyramid;
  const af::Mat3 Minv = q.P.leftCols<3>().inverse();
  double worst = 0.0;
  for (int jj = 0; jj < q.Height(); ++jj)
  {
    for (int ii = 0; ii < q.Width(); ++ii)
    {
      const double ds = q.DepthStep() * (Minv * af::Vec3(q.I0 + ii, q.J0 + jj, 1.0)).norm();
      double C[3] = { 0, 0, 0 }, A = 0;
      for (int k = 0; k < q.Slices; ++k)
      {
        const double value =
          s.Samples[(static_cast<std::size_t>(k) * q.Height() + jj) * q.Width() + ii];
        const double t = std::clamp(
          (value - p.Table.Minimum) / (p.Table.Maximum - p.Table.Minimum) * 63.0, 0.0, 63.0);
        const int e = std::min(static_cast<int>(t), 62);
        const double f = t - e;
        // Extinction interpolated between the entries, as documented.
        const double tau = -(1 - f) * std::log(1.0 - p.Table.Opacity[e]) -
          f * std::log(1.0 - p.Table.Opacity[e + 1]);
        const double a = 1.0 - std::exp(-tau * ds / p.Table.UnitDistance);
        for (int c = 0; c < 3; ++c)
        {
          const double colour =
            (1 - f) * p.Table.Colour[3 * e + c] + f * p.Table.Colour[3 * e + 3 + c];
          C[c] = colour * a + (1.0 - a) * C[c];
        }
        A = a + (1.0 - a) * A;
      }
      const float* px = &image[(static_cast<std::size_t>(jj) * q.Width() + ii) * 4];
      for (int c = 0; c < 3; ++c)
      {
        worst = std::max(worst, std::abs(px[c] - C[c]));
      }
      worst = std::max(worst, std::abs(px[3] - A));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(OverCompositing, OpacityDoesNotDependOnTheSliceSpacing)
{
  // A homogeneous cube: the opacity through it is 1 - (1 - a)^(L / d0) for any slice spacing.
  const af::GridGeometry g = Grid(af::Vec3(-10, -10, -10), af::Vec3(1, 1, 1), 21);
  std::vector<float> voxels(af::VoxelCount(g), 50.0f);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1));
  af::CompositeParams p;
  p.Mode = af::CompositeMode::OpacityOnly;
  p.Table = WhiteTable({ 0.05f, 0.05f });
  std::vector<float> centre;
  for (double step : { 0.25, 0.5, 1.0 })
  {
    af::PyramidParams params = Params();
    params.Fill = -1.0f; // outside: below the table, which clamps to 0.05: use a zero start
    params.SliceSpacing = step;
    // Depths inside the cube only, so every sample is 50.
    params.DepthRange[0] = 745.0;
    params.DepthRange[1] = 755.0;
    Scene s = Pyramid(voxels, g, P, params);
    const std::vector<float> image = Render(s.Samples, s.Pyramid, p);
    const int ii = 256 - s.Pyramid.I0, jj = 256 - s.Pyramid.J0;
    centre.push_back(image[(static_cast<std::size_t>(jj) * s.Pyramid.Width() + ii) * 4 + 3]);
    // n samples of ds each: 1 - 0.95^(n ds).
    const double ds =
      s.Pyramid.DepthStep() * (s.Pyramid.P.leftCols<3>().inverse() * af::Vec3(256, 256, 1)).norm();
    EXPECT_NEAR(centre.back(), 1.0 - std::pow(0.95, s.Pyramid.Slices * ds), 1e-6);
  }
  // 41, 21, 11 samples stand for 10.25, 10.5 and 11 mm: the same per mm.
}

TEST(OverCompositing, GradientsAreInFrameMillimetres)
{
  // A linear volume f = a . X: every interior gradient is a, whatever the pyramid's warp.
  const af::GridGeometry g = Grid(af::Vec3(-20, -20, -20), af::Vec3(1, 1, 1), 41,
                                  af::RotationFromAnglesXYZ(af::Vec3(20, 10, -30)));
  const af::Vec3 a(3.0, -4.0, 12.0); // |a| = 13
  const std::vector<float> voxels = LinearVolume(g, a, af::Vec3::Zero());
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0.4, 1, -0.3), af::Vec3(0, 0, -1), 600.0);
  af::PyramidParams params = Params();
  params.DepthRange[0] = 590.0;
  params.DepthRange[1] = 610.0;
  Scene s = Pyramid(voxels, g, P, params);
  const af::PyramidGeometry& q = s.Pyramid;
  const af::Mat3 indexFromPhysical = g.Direction.transpose(); // unit spacing, rotation
  double worst = 0.0;
  int checked = 0;
  for (int k = 1; k + 1 < q.Slices; k += 3)
    for (int jj = 1; jj + 1 < q.Height(); jj += 7)
      for (int ii = 1; ii + 1 < q.Width(); ii += 7)
      {
        // Only where the sample and its neighbours lie well inside the volume.
        const af::Vec3 index = indexFromPhysical * (q.Point(q.I0 + ii, q.J0 + jj, k) - g.Origin);
        if ((index.array() < 2.0).any() || (index.array() > 38.0).any())
        {
          continue;
        }
        worst = std::max(worst, (af::PyramidGradient(s.Samples.data(), q, ii, jj, k) - a).norm());
        ++checked;
      }
  EXPECT_GT(checked, 500);
  EXPECT_LT(worst, 1e-3 * a.norm()); // float samples, central differences of a linear function
}

TEST(OverCompositing, ShadingWithTheLightAtTheViewerBrightensFacingSurfaces)
{
  // A ball (f = 100 inside, smooth edge): its centre faces the viewer, its rim does not.
  const af::GridGeometry g = Grid(af::Vec3(-20, -20, -20), af::Vec3(1, 1, 1), 41);
  std::vector<float> voxels(af::VoxelCount(g));
  for (std::size_t n = 0; n < voxels.size(); ++n)
  {
    const af::Vec3 X = PointOf(g, af::Vec3(n % 41, n / 41 % 41, n / 1681));
    voxels[n] = static_cast<float>(100.0 / (1.0 + std::exp((X.norm() - 15.0) / 1.5)));
  }
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1));
  Scene s = Pyramid(voxels, g, P);
  af::CompositeParams p;
  p.Mode = af::CompositeMode::Shaded;
  p.Table = WhiteTable({ 0.0f, 0.0f, 1.0f }); // an opaque surface where the ball passes 50
  const std::vector<float> image = Render(s.Samples, s.Pyramid, p);
  const auto pixel = [&](double u, double v)
  {
    const int ii = static_cast<int>(u) - s.Pyramid.I0, jj = static_cast<int>(v) - s.Pyramid.J0;
    return image[(static_cast<std::size_t>(jj) * s.Pyramid.Width() + ii) * 4];
  };
  // 15 mm at 735 mm depth is about 51 px: the centre, and a point at 85 % of the radius.
  const float centre = pixel(256, 256), rim = pixel(256 + 0.85 * 51, 256);
  EXPECT_GT(centre, 0.95f);
  EXPECT_LT(rim, 0.85f * centre);
  // The same in the Gradient mode: the ball's inside is flat, so only its boundary shows.
  p.Mode = af::CompositeMode::Gradient;
  p.Table.Opacity = { 0.0f, 0.1f, 0.2f };
  const std::vector<float> edges = Render(s.Samples, s.Pyramid, p);
  const auto alpha = [&](double u)
  {
    const int ii = static_cast<int>(u) - s.Pyramid.I0, jj = 256 - s.Pyramid.J0;
    return edges[(static_cast<std::size_t>(jj) * s.Pyramid.Width() + ii) * 4 + 3];
  };
  EXPECT_GT(alpha(256 + 0.95 * 51), alpha(256));
}

TEST(OverCompositing, MattesCutAndFeather)
{
  const af::GridGeometry g = Grid(af::Vec3(-20, -20, -20), af::Vec3(1, 1, 1), 41);
  std::vector<float> voxels(af::VoxelCount(g), 50.0f);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1));
  Scene s = Pyramid(voxels, g, P);
  af::CompositeParams p;
  p.Mode = af::CompositeMode::OpacityOnly;
  p.Table = WhiteTable({ 0.1f, 0.1f });
  // "in" a plane x <= 0: the image's u runs along -x here (source at +y, rows down -z), so the
  // pixels right of the centre keep their opacity and those left of it lose it.
  af::Matte plane;
  plane.Kind = af::Matte::Plane;
  plane.Normal = af::Vec3(1, 0, 0);
  p.Mattes = { plane };
  std::vector<float> image = Render(s.Samples, s.Pyramid, p);
  const auto A = [&](const std::vector<float>& im, double u)
  {
    const int ii = static_cast<int>(u) - s.Pyramid.I0, jj = 256 - s.Pyramid.J0;
    return im[(static_cast<std::size_t>(jj) * s.Pyramid.Width() + ii) * 4 + 3];
  };
  EXPECT_GT(A(image, 300), 0.9f);
  EXPECT_EQ(A(image, 210), 0.0f);
  // "out" the same plane: the other side; a feathered sphere matte halves at its radius.
  p.Mattes[0].Inside = false;
  image = Render(s.Samples, s.Pyramid, p);
  EXPECT_EQ(A(image, 300), 0.0f);
  EXPECT_GT(A(image, 210), 0.9f);
  af::Matte sphere;
  sphere.Kind = af::Matte::Sphere;
  sphere.Radius = 10.0;
  sphere.Feather = 2.0;
  p.Mattes = { sphere };
  image = Render(s.Samples, s.Pyramid, p);
  EXPECT_GT(A(image, 256), 0.8f);
  EXPECT_LT(A(image, 256 + 12.0 * 2500.0 / 740.0), 0.05f);
}

TEST(OverCompositing, ThreadSplitsGiveTheSameImage)
{
  af::GridGeometry g;
  const std::vector<float> voxels = RandomCube(9, g);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0.2, 1, 0.3), af::Vec3(0, 0, -1));
  Scene s = Pyramid(voxels, g, P);
  af::CompositeParams p;
  p.Mode = af::CompositeMode::Shaded;
  p.Table = RandomTable(32, 0.0, 100.0, 4, 0.5);
  for (bool preintegrated : { false, true })
  {
    p.Preintegrated = preintegrated;
    const std::vector<float> one = Render(s.Samples, s.Pyramid, p, 1);
    const std::vector<float> three = Render(s.Samples, s.Pyramid, p, 3);
    EXPECT_EQ(one, three);
  }
}

TEST(OverCompositing, BadParametersAreRefused)
{
  af::CompositeParams p;
  p.Mode = af::CompositeMode::ColourOpacity;
  EXPECT_NE(af::CheckComposite(p), ""); // no table
  p.Table.Colour.assign(6, 1.0f);
  p.Table.Opacity = { 0.1f, 0.2f };
  EXPECT_EQ(af::CheckComposite(p), "");
  p.Table.Maximum = p.Table.Minimum;
  EXPECT_NE(af::CheckComposite(p).find("range"), std::string::npos);
  p.Table.Maximum = 1.0;
  p.Table.Opacity[1] = 1.5f;
  EXPECT_NE(af::CheckComposite(p).find("between 0 and 1"), std::string::npos);
  p.Table.Opacity[1] = 0.2f;
  p.Table.UnitDistance = 0.0;
  EXPECT_NE(af::CheckComposite(p).find("unit distance"), std::string::npos);
  p.Table.UnitDistance = 1.0;
  p.Mode = af::CompositeMode::Shaded;
  p.Lights.clear();
  EXPECT_NE(af::CheckComposite(p).find("light"), std::string::npos);
  p.Lights = { af::CompositeLight() };
  af::Matte bad;
  bad.Kind = af::Matte::Sphere;
  bad.Radius = -1.0;
  p.Mattes = { bad };
  EXPECT_NE(af::CheckComposite(p).find("matte"), std::string::npos);
  p.Mattes.clear();
  p.Mode = static_cast<af::CompositeMode>(9);
  EXPECT_NE(af::CheckComposite(p).find("mode"), std::string::npos);
}

TEST(OverCompositing, MaterialFractionsMixNeighbouringMaterials)
{
  // CT: air, fat, soft tissue, bone; a sample halfway between fat and soft tissue is half each.
  std::vector<af::Material> materials(4);
  const double values[4] = { -1000, -100, 40, 1000 };
  const float opacities[4] = { 0.0f, 0.02f, 0.05f, 0.4f };
  for (int m = 0; m < 4; ++m)
  {
    materials[m].Value = values[m];
    materials[m].Opacity = opacities[m];
    std::fill_n(materials[m].Colour, 3, 0.0f);
    materials[m].Colour[m % 3] = 1.0f;
  }
  std::swap(materials[0], materials[2]); // any order
  af::TransferTable table;
  std::string error;
  ASSERT_TRUE(af::MaterialTable(materials, -1100.0, 1100.0, 2201, table, error)) << error;
  const auto entry = [&](double v) { return static_cast<int>(std::lround(v + 1100.0)); };
  EXPECT_FLOAT_EQ(table.Opacity[entry(-1100)], 0.0f);                    // all air
  EXPECT_NEAR(table.Opacity[entry(-30)], 0.5 * 0.02 + 0.5 * 0.05, 1e-6); // fat and soft tissue
  EXPECT_NEAR(table.Opacity[entry(1100)], 0.4f, 1e-6);                   // all bone
  // The colour is the opacity-weighted mixture: soft tissue (index 2, blue) outweighs fat.
  const float* c = &table.Colour[3 * entry(-30)];
  EXPECT_NEAR(c[2], 0.05 / 0.07, 1e-5);
  EXPECT_NEAR(c[1], 0.02 / 0.07, 1e-5);
  materials[1].Value = materials[0].Value;
  EXPECT_FALSE(af::MaterialTable(materials, -1100.0, 1100.0, 100, table, error));
  EXPECT_FALSE(af::MaterialTable({ materials[0] }, -1100.0, 1100.0, 100, table, error));
}

namespace
{
/// One pixel's ray along +z (P = [I | 0]), `n` slices from depth 100 to 160 mm, the scalar a
/// smooth function of depth: 0.5 + 0.45 sin(0.35 z).
struct Ray
{
  af::PyramidGeometry Pyramid;
  std::vector<float> Samples;
  explicit Ray(int n)
  {
    this->Pyramid.P << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0;
    this->Pyramid.I0 = this->Pyramid.I1 = this->Pyramid.J0 = this->Pyramid.J1 = 0;
    this->Pyramid.Slices = n;
    this->Pyramid.NearDepth = 100.0;
    this->Pyramid.FarDepth = 160.0;
    for (int k = 0; k < n; ++k)
    {
      this->Samples.push_back(
        static_cast<float>(0.5 + 0.45 * std::sin(0.35 * this->Pyramid.Depth(k))));
    }
  }
};
} // namespace

TEST(OverCompositing, PreintegrationOfAConstantRayIsItsExactOpacity)
{
  Ray ray(41);
  std::fill(ray.Samples.begin(), ray.Samples.end(), 0.3f);
  af::CompositeParams p;
  p.Table = WhiteTable({ 0.05f, 0.05f });
  p.Table.Maximum = 1.0;
  p.Preintegrated = true;
  const std::vector<float> image = Render(ray.Samples, ray.Pyramid, p);
  // 40 segments of 1.5 mm between the 41 slices.
  const double expected = 1.0 - std::pow(1.0 - 0.05, 40 * 1.5);
  EXPECT_NEAR(image[3], expected, 1e-6);
  EXPECT_NEAR(image[0], expected, 1e-6);
}

TEST(OverCompositing, PreintegrationCatchesANarrowPeakThatSlicesStepOver)
{
  // Opacity only in a narrow band of the scalar (a Gaussian of 0.03 about 0.7), colour a ramp:
  // the scalar crosses the band in well under a slice.
  af::CompositeParams p;
  const int entries = 1024;
  p.Table.Minimum = 0.0;
  p.Table.Maximum = 1.0;
  for (int e = 0; e < entries; ++e)
  {
    const double x = e / (entries - 1.0);
    p.Table.Opacity.push_back(static_cast<float>(0.3 * std::exp(-std::pow((x - 0.7) / 0.03, 2))));
    p.Table.Colour.insert(p.Table.Colour.end(),
                          { static_cast<float>(x), static_cast<float>(1 - x), 0.5f });
  }
  // The truth: 20000 slices, each classified at its sample.
  const Ray fine(20000);
  const std::vector<float> truth = Render(fine.Samples, fine.Pyramid, p);
  const Ray coarse(61); // 1 mm slices
  const std::vector<float> sampled = Render(coarse.Samples, coarse.Pyramid, p);
  p.Preintegrated = true;
  const std::vector<float> integrated = Render(coarse.Samples, coarse.Pyramid, p);
  for (int c = 0; c < 4; ++c)
  {
    EXPECT_NEAR(integrated[c], truth[c], 2e-3) << "component " << c;
  }
  EXPECT_GT(std::abs(sampled[3] - truth[3]), 0.05); // what the slices alone make of it
}

namespace
{
af::Material2 Material2(double first, double second, float red, float green, float blue,
                        float opacity)
{
  af::Material2 m;
  m.Value[0] = first;
  m.Value[1] = second;
  m.Colour[0] = red;
  m.Colour[1] = green;
  m.Colour[2] = blue;
  m.Opacity = opacity;
  return m;
}
} // namespace

TEST(OverCompositing, TwoVariableMaterialsMixByTrianglesAndChords)
{
  // T1 / T2 on 0..200 and 0..100 (unequal units): three materials in a triangle and one outside.
  const std::vector<af::Material2> materials = { Material2(20, 10, 1, 0, 0, 0.1f),
                                                 Material2(180, 10, 0, 1, 0, 0.3f),
                                                 Material2(100, 90, 0, 0, 1, 0.2f) };
  const double lo[2] = { 0.0, 0.0 }, hi[2] = { 200.0, 100.0 };
  af::TransferTable2 table;
  std::string error;
  ASSERT_TRUE(af::MaterialTable2(materials, lo, hi, 201, table, error)) << error;
  // Entry (e0, e1) is the point (e0 * 200 / 200, e1 * 100 / 200).
  const auto at = [&](double first, double second)
  {
    return static_cast<std::size_t>(std::lround(second * 2.0)) * 201 +
      static_cast<std::size_t>(std::lround(first));
  };
  EXPECT_NEAR(table.Opacity[at(20, 10)], 0.1, 1e-6);  // at a centre: that material
  EXPECT_NEAR(table.Opacity[at(100, 10)], 0.2, 1e-6); // the chord's midpoint: half each
  EXPECT_NEAR(table.Colour[3 * at(100, 10) + 1], 0.15 / 0.2, 1e-5); // opacity-weighted colour
  // The centroid: a third of each.
  const double centroid = (0.1 + 0.3 + 0.2) / 3.0;
  EXPECT_NEAR(table.Opacity[at(100, 110.0 / 3.0 - 0.1 / 3.0)], centroid, 2e-3);
  // Outside the triangle, below the first chord: the nearest point of that chord.
  EXPECT_NEAR(table.Opacity[at(60, 0)], 0.75 * 0.1 + 0.25 * 0.3, 1e-6);
  // Beyond a corner: all of that material.
  EXPECT_NEAR(table.Opacity[at(0, 0)], 0.1, 1e-6);
  // Continuous: neighbouring entries never jump.
  double jump = 0.0;
  for (int e1 = 0; e1 < 201; ++e1)
    for (int e0 = 0; e0 + 1 < 201; ++e0)
      jump = std::max(jump,
                      static_cast<double>(
                        std::abs(table.Opacity[e1 * 201 + e0 + 1] - table.Opacity[e1 * 201 + e0])));
  EXPECT_LT(jump, 0.01);

  // Centres on one line: the one-variable mixture along it.
  const std::vector<af::Material2> line = { Material2(0, 0, 1, 1, 1, 0.0f),
                                            Material2(100, 50, 1, 1, 1, 0.4f),
                                            Material2(200, 100, 1, 1, 1, 0.2f) };
  ASSERT_TRUE(af::MaterialTable2(line, lo, hi, 201, table, error)) << error;
  EXPECT_NEAR(table.Opacity[at(50, 25)], 0.2, 1e-6);
  EXPECT_NEAR(table.Opacity[at(150, 75)], 0.3, 1e-6);
  EXPECT_NEAR(table.Opacity[at(100, 0)], 0.2, 1e-3); // off the line: its nearest point, (50, 25)

  EXPECT_FALSE(af::MaterialTable2({ materials[0] }, lo, hi, 10, table, error));
  EXPECT_FALSE(af::MaterialTable2({ materials[0], materials[0] }, lo, hi, 10, table, error));
  EXPECT_NE(error.find("centre"), std::string::npos);
  const double flat[2] = { 0.0, 100.0 };
  EXPECT_FALSE(af::MaterialTable2(materials, lo, flat, 10, table, error));
}

TEST(OverCompositing, TwoVariablesThatOnlyTheFirstSeparatesRenderAsOne)
{
  // Materials that pair up along the second variable (same colour and opacity at its two ends)
  // classify by the first alone: the rendering equals the one-variable material classification.
  af::GridGeometry g;
  const std::vector<float> voxels = RandomCube(12, g);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0.2, 1, 0.3), af::Vec3(0, 0, -1));
  Scene s = Pyramid(voxels, g, P);
  std::vector<float> second(s.Samples.size());
  for (std::size_t i = 0; i < second.size(); ++i)
  {
    second[i] = static_cast<float>(37.0 * std::sin(0.01 * i)); // anything within -50..50
  }
  std::vector<af::Material> one(3);
  std::vector<af::Material2> two;
  const double values[3] = { 0.0, 50.0, 100.0 };
  const float opacity[3] = { 0.0f, 0.1f, 0.4f };
  for (int m = 0; m < 3; ++m)
  {
    one[m].Value = values[m];
    one[m].Opacity = opacity[m];
    one[m].Colour[0] = static_cast<float>(m) / 2.0f;
    for (double v : { -50.0, 50.0 })
    {
      two.push_back(Material2(values[m], v, one[m].Colour[0], 1.0f, 1.0f, opacity[m]));
    }
  }
  af::CompositeParams p;
  std::string error;
  ASSERT_TRUE(af::MaterialTable(one, 0.0, 100.0, 257, p.Table, error)) << error;
  const std::vector<float> expected = Render(s.Samples, s.Pyramid, p);
  const double lo[2] = { 0.0, -50.0 }, hi[2] = { 100.0, 50.0 };
  ASSERT_TRUE(af::MaterialTable2(two, lo, hi, 257, p.Table2, error)) << error;
  p.Second = second.data();
  const std::vector<float> image = Render(s.Samples, s.Pyramid, p);
  double worst = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i)
  {
    worst = std::max(worst, static_cast<double>(std::abs(image[i] - expected[i])));
  }
  EXPECT_LT(worst, 1e-5);
  p.Preintegrated = true;
  EXPECT_NE(af::CheckComposite(p).find("one variable"), std::string::npos);
}

TEST(OverCompositing, VolumeGradientsOfALinearFieldAreExactOnATurnedGrid)
{
  // Anisotropic voxels, a turned grid, far from the origin: central differences (one-sided at
  // the faces) of a linear field, taken back to frame mm, are its gradient everywhere.
  const af::Mat3 D = Eigen::AngleAxisd(0.4, af::Vec3(1, 2, 3).normalized()).toRotationMatrix();
  af::GridGeometry g = Grid(af::Vec3(5000, -3000, 200), af::Vec3(0.8, 0.9, 2.0), 7, D);
  g.Dimensions[2] = 5;
  const af::Vec3 a(0.3, -1.2, 2.5);
  const std::vector<float> voxels = LinearVolume(g, a, af::Vec3(5000, -3000, 200));
  std::vector<float> gradient(3 * voxels.size());
  af::VolumeGradients(voxels.data(), g, 0, 2, gradient.data());
  af::VolumeGradients(voxels.data(), g, 2, 5, gradient.data());
  const af::Mat3 A = g.Spacing.cwiseInverse().asDiagonal() * D.inverse();
  double worst = 0.0;
  for (std::size_t n = 0; n < voxels.size(); ++n)
  {
    const af::Vec3 back =
      A.transpose() * af::Vec3(gradient[3 * n], gradient[3 * n + 1], gradient[3 * n + 2]);
    worst = std::max(worst, (back - a).norm());
  }
  EXPECT_LT(worst, 2e-3); // float samples of values up to ~1e1 around a far origin
}

namespace
{
/// RMS difference over the shell's pixels between Shaded renderings at 1 mm and at 0.2 mm slices
/// of an opaque spherical shell (1.5 mm thick), with the pyramid's or the volume's gradients.
double ShellSliceDependence(bool sourceGradients, bool preintegrated)
{
  const int n = 61;
  const af::GridGeometry g = Grid(af::Vec3(-30, -30, -30), af::Vec3(1, 1, 1), n);
  std::vector<float> voxels(af::VoxelCount(g));
  for (std::size_t q = 0; q < voxels.size(); ++q)
  {
    const double r = PointOf(g, af::Vec3(q % n, q / n % n, q / (n * n))).norm();
    // A voxel's share of the shell: partial-volume edges one voxel wide, as a CT's bone has.
    const auto inside = [](double d) { return std::clamp(0.5 + d, 0.0, 1.0); };
    voxels[q] = static_cast<float>(100.0 * inside(r - 22.0) * inside(23.5 - r));
  }
  std::vector<float> gradient(3 * voxels.size());
  af::VolumeGradients(voxels.data(), g, 0, n, gradient.data());
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0.3, 1, 0.2), af::Vec3(0, 0, -1));
  af::CompositeParams p;
  p.Mode = af::CompositeMode::Shaded;
  p.Table = WhiteTable({ 0.0f, 0.02f, 0.1f, 0.2f, 0.4f });
  p.Table.UnitDistance = 0.1; // opaque: a sample just inside the surface hides the rest
  p.Preintegrated = preintegrated;
  if (sourceGradients)
  {
    p.SourceGradient = gradient.data();
    p.SourceGrid = g;
  }
  std::vector<float> images[2];
  af::PyramidGeometry pyramids[2];
  const double spacings[2] = { 1.0, 0.2 };
  for (int s = 0; s < 2; ++s)
  {
    af::PyramidParams params = Params();
    params.ImageSize[0] = params.ImageSize[1] = 256;
    params.SliceSpacing = spacings[s];
    Scene scene = Pyramid(voxels, g, P, params);
    pyramids[s] = scene.Pyramid;
    images[s] = Render(scene.Samples, scene.Pyramid, p);
  }
  EXPECT_EQ(pyramids[0].I0, pyramids[1].I0);
  EXPECT_EQ(pyramids[0].Width(), pyramids[1].Width());
  double sum = 0.0;
  int count = 0;
  for (std::size_t q = 0; q < images[0].size() / 4; ++q)
  {
    if (images[1][4 * q + 3] > 0.99f) // on the shell, not its silhouette
    {
      sum += std::pow(images[0][4 * q] - images[1][4 * q], 2);
      ++count;
    }
  }
  EXPECT_GT(count, 1000);
  return std::sqrt(sum / std::max(count, 1));
}
} // namespace

TEST(OverCompositing, ShadedOpaqueSurfacesDoNotDependOnWhereTheyCrossTheSlices)
{
  // The shell's normal is taken from the stronger of the sample's gradient and its segment's
  // front end: a sample just inside a thin opaque layer no longer shades with the layer's weak,
  // turning inner gradient (which drew dark contour lines where the surface crosses a slice).
  // With the sample's gradient alone: 0.087 / 0.111 (pyramid, slices / pre-integrated) and
  // 0.019 / 0.031 (volume); now 0.056 / 0.060 and 0.006 / 0.009. The volume's own gradients do
  // not depend on the pyramid's sampling, the pyramid's differences do (a secant along the ray).
  for (bool source : { false, true })
  {
    for (bool preintegrated : { false, true })
    {
      const double d = ShellSliceDependence(source, preintegrated);
      EXPECT_LT(d, source ? 0.012 : 0.07) << (source ? "volume" : "pyramid") << " gradients"
                                          << (preintegrated ? ", pre-integrated" : "");
      std::printf("shell, %s gradients%s: RMS 1 mm vs 0.2 mm slices %.4f\n",
                  source ? "volume" : "pyramid", preintegrated ? ", pre-integrated" : "", d);
    }
  }
}

TEST(OverCompositing, TheVolumeEndsAtItsVoxelFacesOrAtItsOuterSampleCentres)
{
  // A slab of 5 samples 2 mm apart, value 1: 10 mm thick as cells, 8 mm between its outer
  // centres. The additive image along its normal is that thickness, for every kernel.
  af::GridGeometry g = Grid(af::Vec3(-10, -10, -4), af::Vec3(1, 1, 2), 21);
  g.Dimensions[2] = 5;
  const std::vector<float> voxels(af::VoxelCount(g), 1.0f);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0, 0, 1), af::Vec3(0, 1, 0));
  for (af::Kernel kernel : { af::Kernel::Nearest, af::Kernel::Linear, af::Kernel::CubicBSpline })
  {
    for (bool outer : { false, true })
    {
      af::PyramidParams params = Params(kernel);
      params.Fill = 0.0f;
      params.SliceSpacing = 0.01;
      params.Antialiasing = af::Antialias::Off;
      params.EndAtOuterSamples = outer;
      Scene s = Pyramid(voxels, g, P, params);
      EXPECT_NEAR(s.Pyramid.FarDepth - s.Pyramid.NearDepth, outer ? 8.0 : 10.0, 0.02);
      af::CompositeParams p;
      p.Mode = af::CompositeMode::Additive;
      const std::vector<float> image = Render(s.Samples, s.Pyramid, p);
      const int ii = 256 - s.Pyramid.I0, jj = 256 - s.Pyramid.J0;
      const float thickness = image[static_cast<std::size_t>(jj) * s.Pyramid.Width() + ii];
      EXPECT_NEAR(thickness, outer ? 8.0 : 10.0, 0.03)
        << af::KernelName(kernel) << (outer ? ", outer sample centres" : ", voxel faces");
    }
  }
}

TEST(OverCompositing, ARadiographOfTheVolumeAloneIgnoresTheFillAndMeasuresTheChord)
{
  // A box of 41^3 voxels of 1 mm holding 1 everywhere, turned and far from the origin; seen along
  // a turned axis, the central ray's integral is the chord through the box.
  const af::Mat3 turn = Eigen::AngleAxisd(0.4, af::Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const af::GridGeometry g = Grid(af::Vec3(2.0e3, -1.0e3, 500.0), af::Vec3(1.0, 1.0, 1.0), 41, turn);
  const std::vector<float> ones(af::VoxelCount(g), 1.0f);
  const af::Vec3 centre = PointOf(g, af::Vec3(20, 20, 20));
  const af::Vec3 axis = turn.col(2);
  const af::Mat34 P = Camera(centre, axis, turn.col(1), 600.0);
  af::CompositeParams p;
  p.Mode = af::CompositeMode::Additive;
  p.AdditiveVolume = g;
  std::vector<float> images[2];
  for (int f = 0; f < 2; ++f)
  {
    af::PyramidParams params = Params();
    params.Antialiasing = af::Antialias::Off;
    params.Fill = f == 0 ? -1000.0f : 0.0f;
    params.SliceSpacing = 0.25;
    const Scene scene = Pyramid(ones, g, P, params);
    images[f] = Render(scene.Samples, scene.Pyramid, p);
    // The central pixel: the chord along the box's axis, 41 mm (voxel faces), to a slice step.
    const af::Vec3 h = scene.Pyramid.P * centre.homogeneous();
    const int i = static_cast<int>(std::lround(h(0) / h(2))) - scene.Pyramid.I0;
    const int j = static_cast<int>(std::lround(h(1) / h(2))) - scene.Pyramid.J0;
    EXPECT_NEAR(images[f][static_cast<std::size_t>(j) * scene.Pyramid.Width() + i], 41.0, 0.3);
    if (f == 0)
    {
      // Without the grid the fill (-1000 a mm) swamps the rays that pass beside the box's edges;
      // with it no ray integrates anything but the box's ones.
      af::CompositeParams everything = p;
      everything.AdditiveVolume = af::GridGeometry();
      const std::vector<float> old = Render(scene.Samples, scene.Pyramid, everything);
      EXPECT_LT(*std::min_element(old.begin(), old.end()), -1000.0f);
      EXPECT_GE(*std::min_element(images[f].begin(), images[f].end()), 0.0f);
    }
  }
  ASSERT_EQ(images[0].size(), images[1].size());
  for (std::size_t q = 0; q < images[0].size(); ++q)
  {
    ASSERT_EQ(images[0][q], images[1][q]) << "pixel " << q;
  }
}
