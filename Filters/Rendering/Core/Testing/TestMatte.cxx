// Mattes from plain shape descriptions: a feathered edge is one half on the surface and its
// derivative has the feather as FWHM, a plane keeps the side its normal points away from, a box
// placed by ParaView's transform (position, rotation, length) keeps the frame points whose
// shape coordinates lie in its corners, and shapes the compositing cannot draw are refused.
#include "afMatte.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
af::MatteShape Sphere(const af::Vec3& centre, double radius)
{
  af::MatteShape shape;
  shape.Type = af::MatteShape::Sphere;
  shape.Centre = centre;
  shape.Radius = radius;
  return shape;
}

af::Matte Made(const af::MatteShape& shape, bool inside, double feather)
{
  af::Matte matte;
  EXPECT_EQ(af::MatteFromShape(shape, inside, feather, matte), "");
  return matte;
}

/// ParaView's Box widget: frame point X = Translation(position) Rotation(angles) Scale(length) y
/// for y in the box's own coordinates; the implicit function's transform is the inverse.
af::Mat4 FrameFromBox(const af::Vec3& position, const af::Vec3& anglesDegrees,
                      const af::Vec3& length)
{
  af::Mat4 m = af::Mat4::Identity();
  m.topLeftCorner<3, 3>() = af::RotationFromAnglesXYZ(anglesDegrees) * length.asDiagonal();
  m.topRightCorner<3, 1>() = position;
  return m;
}
} // namespace

TEST(Matte, SphereFeatherIsHalfAtTheSurface)
{
  const af::Vec3 centre(3.0, -2.0, 7.5);
  const af::Matte in = Made(Sphere(centre, 12.0), true, 4.0);
  const af::Matte out = Made(Sphere(centre, 12.0), false, 4.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  for (int q = 0; q < 20; ++q)
  {
    const af::Vec3 X = centre + 12.0 * af::Vec3(n(rng), n(rng), n(rng)).normalized();
    EXPECT_NEAR(af::MatteFactor(in, X), 0.5, 1e-12);
    EXPECT_NEAR(af::MatteFactor(out, X), 0.5, 1e-12);
  }
  EXPECT_GT(af::MatteFactor(in, centre), 1.0 - 1e-12);
  EXPECT_LT(af::MatteFactor(out, centre), 1e-12);
}

TEST(Matte, FeatherIsTheFullWidthAtHalfMaximumOfTheEdge)
{
  // The edge's slope across the surface, by central differences, halves at FWHM / 2 either side.
  af::MatteShape plane;
  plane.Origin = af::Vec3(1.0, 2.0, 3.0);
  plane.Normal = af::Vec3(0.0, 0.0, 2.0);
  const double feather = 3.0, h = 1e-4;
  const af::Matte matte = Made(plane, true, feather);
  const auto slope = [&](double d)
  {
    return (af::MatteFactor(matte, plane.Origin + af::Vec3(0, 0, d + h)) -
            af::MatteFactor(matte, plane.Origin + af::Vec3(0, 0, d - h))) /
      (2 * h);
  };
  EXPECT_NEAR(slope(0.5 * feather) / slope(0.0), 0.5, 1e-6);
  EXPECT_NEAR(slope(-0.5 * feather) / slope(0.0), 0.5, 1e-6);
}

TEST(Matte, APlaneKeepsTheSideItsNormalPointsAwayFrom)
{
  af::MatteShape plane;
  plane.Origin = af::Vec3(0.0, 5.0, 0.0);
  plane.Normal = af::Vec3(0.0, 3.0, 0.0);
  const af::Matte in = Made(plane, true, 0.0), out = Made(plane, false, 0.0);
  EXPECT_DOUBLE_EQ(in.Normal.norm(), 1.0);
  EXPECT_EQ(af::MatteFactor(in, af::Vec3(40.0, 4.9, -3.0)), 1.0);
  EXPECT_EQ(af::MatteFactor(in, af::Vec3(40.0, 5.1, -3.0)), 0.0);
  EXPECT_EQ(af::MatteFactor(out, af::Vec3(40.0, 4.9, -3.0)), 0.0);
  EXPECT_EQ(af::MatteFactor(out, af::Vec3(40.0, 5.1, -3.0)), 1.0);
}

TEST(Matte, ATurnedBoxKeepsTheFramePointsWhoseBoxCoordinatesLieBetweenItsCorners)
{
  // The oracle takes each frame point back through the box's own transform and compares it with
  // the corners there; the matte was made once, in frame coordinates.
  af::MatteShape box;
  box.Type = af::MatteShape::Box;
  box.Minimum = af::Vec3(0.0, 0.0, 0.0);
  box.Maximum = af::Vec3(1.0, 1.0, 1.0);
  box.Transform = af::MatteShape::Linear;
  const af::Mat4 frameFromBox =
    FrameFromBox(af::Vec3(10, -4, 2), af::Vec3(20, -35, 50), af::Vec3(30, 12, 8));
  box.ShapeFromFrame = frameFromBox.inverse();
  const af::Matte matte = Made(box, true, 0.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  int inside = 0;
  for (int q = 0; q < 2000; ++q)
  {
    const af::Vec3 y(u(rng), u(rng), u(rng));
    if ((y.array() - 0.5).abs().maxCoeff() > 0.499 && (y.array() - 0.5).abs().maxCoeff() < 0.501)
    {
      continue; // too near a face for rounding to decide
    }
    const bool expected = (y.array() >= 0.0).all() && (y.array() <= 1.0).all();
    inside += expected;
    EXPECT_EQ(af::MatteFactor(matte, af::TransformPoint(frameFromBox, y)), expected ? 1.0 : 0.0)
      << y.transpose();
  }
  EXPECT_GT(inside, 100);
}

TEST(Matte, ShapesTheCompositingCannotDrawAreRefusedWithWhatToFix)
{
  af::Matte matte;
  af::MatteShape box;
  box.Type = af::MatteShape::Box;
  box.Transform = af::MatteShape::Linear;
  box.ShapeFromFrame = af::Mat4::Identity();
  box.ShapeFromFrame(0, 0) = 0.0;
  EXPECT_NE(af::MatteFromShape(box, true, 0.0, matte).find("singular"), std::string::npos);
  box.ShapeFromFrame = af::Mat4::Identity();
  box.ShapeFromFrame(0, 1) = 0.5;
  EXPECT_NE(af::MatteFromShape(box, true, 0.0, matte).find("sheared"), std::string::npos);
  box.Transform = af::MatteShape::NonLinear;
  EXPECT_NE(af::MatteFromShape(box, true, 0.0, matte).find("non-linear"), std::string::npos);

  af::MatteShape sphere = Sphere(af::Vec3::Zero(), 5.0);
  sphere.Transform = af::MatteShape::Linear;
  EXPECT_EQ(af::MatteFromShape(sphere, true, 0.0, matte), ""); // the identity is no transform
  sphere.ShapeFromFrame(1, 3) = 2.0;
  EXPECT_NE(af::MatteFromShape(sphere, true, 0.0, matte).find("transformed"), std::string::npos);

  af::MatteShape cylinder;
  cylinder.Type = af::MatteShape::Other;
  cylinder.TypeName = "vtkCylinder";
  EXPECT_NE(af::MatteFromShape(cylinder, true, 0.0, matte).find("(got vtkCylinder)"),
            std::string::npos);
}
