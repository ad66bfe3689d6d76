#include "afAnalyticShapes.h"

#include "NumericLineIntegral.h"

#include <gtest/gtest.h>

#include <random>

namespace af
{
namespace
{
Vec3 RandomUnit(std::mt19937& rng)
{
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// A ray aimed at a random point near `target`, from 200 mm away.
void RandomRay(std::mt19937& rng, const Vec3& target, double spread, Vec3& origin, Vec3& direction)
{
  std::uniform_real_distribution<double> u(-spread, spread);
  const Vec3 aim = target + Vec3(u(rng), u(rng), u(rng));
  direction = RandomUnit(rng);
  origin = aim - 200.0 * direction;
}

template <class Shape>
double ExactLength(const Shape& shape, const Vec3& o, const Vec3& d, double tMax)
{
  Interval hit;
  return shape.Intersect(o, d, hit) ? ClippedLength(hit, 0.0, tMax) : 0.0;
}

template <class Shape>
double NumericLength(const Shape& shape, const Vec3& o, const Vec3& d, double tMax)
{
  return testing::IntegratePiecewiseConstant(
    [&](double t) { return shape.Contains(o + t * d) ? 1.0 : 0.0; }, 0.0, tMax, 0.01);
}
} // namespace

TEST(AnalyticShapes, EllipsoidChordMatchesNumericIntegration)
{
  std::mt19937 rng(7);
  Ellipsoid e;
  e.Centre = Vec3(3, -2, 5);
  e.SemiAxes = Vec3(40, 25, 10);
  e.Axes = RotationFromAnglesXYZ(Vec3(10, -25, 40));
  int hits = 0;
  for (int trial = 0; trial < 200; ++trial)
  {
    Vec3 o, d;
    RandomRay(rng, e.Centre, 30.0, o, d);
    const double exact = ExactLength(e, o, d, 400.0);
    hits += exact > 0;
    EXPECT_NEAR(exact, NumericLength(e, o, d, 400.0), 1e-6) << "trial " << trial;
  }
  EXPECT_GT(hits, 100);
}

TEST(AnalyticShapes, SphereChordMatchesNumericIntegrationAndClipsToTheSegment)
{
  std::mt19937 rng(11);
  const Sphere s{ Vec3(1, 2, 3), 1.0 };
  for (int trial = 0; trial < 200; ++trial)
  {
    Vec3 o, d;
    RandomRay(rng, s.Centre, 1.2, o, d);
    EXPECT_NEAR(ExactLength(s, o, d, 400.0), NumericLength(s, o, d, 400.0), 1e-6);
    // A segment ending inside the sphere counts only its own part.
    EXPECT_NEAR(ExactLength(s, o, d, 200.0), NumericLength(s, o, d, 200.0), 1e-6);
  }
}

TEST(AnalyticShapes, FrustumChordMatchesNumericIntegrationFromAllDirections)
{
  std::mt19937 rng(13);
  Frustum f;
  f.Start = Vec3(-5, 2, -20);
  f.End = Vec3(8, -4, 25);
  f.StartRadius = 3.0;
  f.EndRadius = 1.0;
  int hits = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    Vec3 o, d;
    RandomRay(rng, 0.5 * (f.Start + f.End), 15.0, o, d);
    const double exact = ExactLength(f, o, d, 400.0);
    hits += exact > 0;
    EXPECT_NEAR(exact, NumericLength(f, o, d, 400.0), 1e-6) << "trial " << trial;
  }
  EXPECT_GT(hits, 50);
}

TEST(AnalyticShapes, FrustumHandlesRaysAlongAndAcrossItsAxis)
{
  Frustum cylinder;
  cylinder.Start = Vec3(0, 0, 0);
  cylinder.End = Vec3(0, 0, 10);
  cylinder.StartRadius = cylinder.EndRadius = 2.0;
  Interval hit;
  // Along the axis: the full length.
  ASSERT_TRUE(cylinder.Intersect(Vec3(0.5, 0, -5), Vec3::UnitZ(), hit));
  EXPECT_NEAR(hit.T1 - hit.T0, 10.0, 1e-12);
  // Across the axis (parallel to the caps): the chord of the circle.
  ASSERT_TRUE(cylinder.Intersect(Vec3(-10, 1.0, 5), Vec3::UnitX(), hit));
  EXPECT_NEAR(hit.T1 - hit.T0, 2.0 * std::sqrt(3.0), 1e-12);
  // Parallel to the caps but beyond them: no hit.
  EXPECT_FALSE(cylinder.Intersect(Vec3(-10, 0, 11), Vec3::UnitX(), hit));
  // A cone along its axis through the narrow end.
  Frustum cone = cylinder;
  cone.EndRadius = 0.5;
  ASSERT_TRUE(cone.Intersect(Vec3(0, 0, 20), -Vec3::UnitZ(), hit));
  EXPECT_NEAR(hit.T1 - hit.T0, 10.0, 1e-12);
}

TEST(AnalyticShapes, UnionLengthCountsOverlapsOnce)
{
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  for (int trial = 0; trial < 50; ++trial)
  {
    std::vector<Interval> intervals;
    for (int i = 0; i < 8; ++i)
    {
      const double a = u(rng), b = u(rng);
      intervals.push_back({ std::min(a, b), std::min(a, b) + 0.2 * std::abs(a - b) });
    }
    const std::vector<Interval> copy = intervals;
    const double numeric = testing::IntegratePiecewiseConstant(
      [&](double t)
      {
        for (const Interval& i : copy)
        {
          if (t >= i.T0 && t <= i.T1)
          {
            return 1.0;
          }
        }
        return 0.0;
      },
      10.0, 90.0, 0.01);
    EXPECT_NEAR(UnionLength(intervals, 10.0, 90.0), numeric, 1e-6);
  }
}

TEST(AnalyticShapes, EllipsoidDistanceBoundNeverExceedsTheTrueDistance)
{
  std::mt19937 rng(19);
  Ellipsoid e;
  e.SemiAxes = Vec3(30, 10, 5);
  e.Axes = RotationFromAnglesXYZ(Vec3(0, 30, 60));
  std::uniform_real_distribution<double> u(-40, 40);
  for (int trial = 0; trial < 200; ++trial)
  {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double bound = e.SurfaceDistanceLowerBound(p);
    // Any point within the bound lies on the same side of the surface as p.
    for (int k = 0; k < 20; ++k)
    {
      const Vec3 q = p + 0.999 * bound * RandomUnit(rng);
      EXPECT_EQ(e.Contains(q), e.Contains(p));
    }
  }
}
} // namespace af
