#include "afPhantomScene.h"

#include "NumericLineIntegral.h"

#include "PhantomTestSupport.h"

#include <gtest/gtest.h>

#include <random>

namespace af
{
using testing::PhantomFrame;

namespace
{
Vec3 RandomUnit(std::mt19937& rng)
{
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// Points on the surface of a frustum (and its axis), to check where a vessel lies.
std::vector<Vec3> FrustumSamples(const Frustum& f)
{
  std::vector<Vec3> points;
  const Vec3 axis = (f.End - f.Start).normalized();
  const Vec3 a = axis.unitOrthogonal();
  const Vec3 b = axis.cross(a);
  for (int i = 0; i <= 20; ++i)
  {
    const double s = i / 20.0;
    const Vec3 c = f.Start + s * (f.End - f.Start);
    const double r = f.StartRadius + s * (f.EndRadius - f.StartRadius);
    points.push_back(c);
    for (int k = 0; k < 16; ++k)
    {
      const double phi = 2 * Pi * k / 16;
      points.push_back(c + r * (std::cos(phi) * a + std::sin(phi) * b));
    }
  }
  return points;
}
} // namespace

TEST(PhantomScene, CtUsesThreeLocalizersAndMrFive)
{
  const FrameModel frame = PhantomFrame();
  EXPECT_EQ(PhantomScene(frame, Modality::CT).GetRods().size(), 9u);
  EXPECT_EQ(PhantomScene(frame, Modality::MR).GetRods().size(), 15u);
  EXPECT_EQ(PhantomScene(frame, Modality::CT).GetPellets().size(), 16u);
}

TEST(PhantomScene, RegionsAreNestedInTheirParents)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  const auto& regions = scene.GetRegions();
  std::mt19937 rng(3);
  for (std::size_t r = 1; r < regions.size(); ++r)
  {
    // The parent is the nearest earlier region whose tissue is this region's outside.
    const Ellipsoid* parent = nullptr;
    for (std::size_t q = r; q-- > 0;)
    {
      if (regions[q].Inside == regions[r].Outside)
      {
        parent = &regions[q].Shape;
        break;
      }
    }
    ASSERT_NE(parent, nullptr);
    const Ellipsoid& e = regions[r].Shape;
    for (int k = 0; k < 2000; ++k)
    {
      const Vec3 q = RandomUnit(rng);
      const Vec3 p = e.Centre + e.Axes * q.cwiseProduct(e.SemiAxes);
      EXPECT_TRUE(parent->Contains(p)) << TissueName(regions[r].Inside);
    }
  }
}

TEST(PhantomScene, VesselsLieInTheBrainAwayFromVentriclesAndLesion)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  EXPECT_GE(scene.GetVesselSegments().size(), 20u);
  for (const Frustum& f : scene.GetVesselSegments())
  {
    for (const Vec3& p : FrustumSamples(f))
    {
      for (const auto& region : scene.GetRegions())
      {
        if (region.Inside == Brain)
        {
          EXPECT_LT(region.Shape.ScaledRadiusMinusOne(p), -0.01) << "vessel leaves the brain";
        }
        if (region.Inside == Ventricle || region.Inside == Lesion)
        {
          EXPECT_GT(region.Shape.ScaledRadiusMinusOne(p), 0.01)
            << "vessel enters the " << TissueName(region.Inside);
        }
      }
    }
  }
}

TEST(PhantomScene, LineIntegralsMatchNumericIntegrationOfTheClassification)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Rays through the brain, biased towards the vessel tree, and through the pellet plates.
  std::vector<Vec3> targets;
  for (const Frustum& f : scene.GetVesselSegments())
  {
    targets.push_back(0.5 * (f.Start + f.End));
  }
  for (const Sphere& s : scene.GetPellets())
  {
    targets.push_back(s.Centre);
  }
  for (std::size_t n = 0; n < targets.size(); ++n)
  {
    const Vec3 target = targets[n] + 0.8 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 d = RandomUnit(rng);
    const Vec3 o = target - 400.0 * d;
    const double tMax = 800.0;
    const LineIntegrals exact = scene.Integrate(o, d, 0.0, tMax);

    const auto mu = [&](double t)
    {
      const Tissue tissue = scene.Classify(o + t * d, false);
      return TissueAttenuation(tissue);
    };
    const auto contrast = [&](double t)
    { return scene.Classify(o + t * d, false) == Vessel ? ContrastAttenuation() : 0.0; };
    const auto pellet = [&](double t)
    {
      for (const Sphere& s : scene.GetPellets())
      {
        if (s.Contains(o + t * d))
        {
          return TissueAttenuation(Pellet);
        }
      }
      return 0.0;
    };
    const double h = 0.02;
    EXPECT_NEAR(exact.Anatomy, testing::IntegratePiecewiseConstant(mu, 0, tMax, h), 1e-6) << n;
    EXPECT_NEAR(exact.Contrast, testing::IntegratePiecewiseConstant(contrast, 0, tMax, h), 1e-6)
      << n;
    EXPECT_NEAR(exact.Markers, testing::IntegratePiecewiseConstant(pellet, 0, tMax, h), 1e-6) << n;
  }
}

TEST(PhantomScene, NearSurfaceIsConservative)
{
  const PhantomScene scene(PhantomFrame(), Modality::MR);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-120.0, 120.0);
  int far = 0;
  for (int trial = 0; trial < 4000; ++trial)
  {
    const Vec3 p(u(rng), u(rng), 0.5 * u(rng));
    const double radius = 1.5;
    if (scene.NearSurface(p, radius))
    {
      continue;
    }
    ++far;
    const Tissue t = scene.Classify(p);
    for (int k = 0; k < 10; ++k)
    {
      EXPECT_EQ(scene.Classify(p + 0.999 * radius * RandomUnit(rng)), t);
    }
  }
  EXPECT_GT(far, 1000);
}
} // namespace af
