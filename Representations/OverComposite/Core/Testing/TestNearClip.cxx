// The pyramid of what a view camera sees in front of its near clipping plane: a volume wholly in
// front keeps af::PlanPyramid's plan; a camera inside or beside the volume gets the part in front
// of the plane, whose pixel rectangle is checked against the projections of many points sampled
// in that part (an oracle that does not cut polytopes), and whose samples lie on the pixel rays;
// a volume behind the camera or outside the image is nothing to draw, and bad input says what to
// fix.
#include "afNearClip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <random>

namespace
{
constexpr int Width = 320, Height = 240;

/// A 41^3 volume of 2 mm voxels centred on the origin, turned so that no axis is the camera's.
af::GridGeometry Volume()
{
  af::GridGeometry g;
  g.Dimensions = { 41, 41, 41 };
  g.Spacing = af::Vec3(2.0, 2.0, 2.0);
  g.Direction = af::RotationFromAnglesXYZ(af::Vec3(10.0, -20.0, 30.0));
  g.Origin = -g.Direction * af::Vec3(40.0, 40.0, 40.0);
  return g;
}

/// ParaView's view camera at `position` looking at `focal` (up +z), as the representation makes P.
af::Mat34 View(const af::Vec3& position, const af::Vec3& focal, double angle = 30.0)
{
  af::ViewCamera view;
  view.Position = position;
  view.FocalPoint = focal;
  view.ViewUp = af::Vec3(0.0, 0.0, 1.0);
  view.ViewAngle = angle;
  af::Mat3 rotation;
  af::Vec3 translation;
  af::EyeFromWorld(view, rotation, translation);
  return af::DetectorOfView(rotation, translation, angle, false, af::Vec2::Zero(), Width, Height);
}

af::PyramidParams Params(int pixelStep = 1)
{
  af::PyramidParams p;
  p.ImageSize[0] = Width;
  p.ImageSize[1] = Height;
  p.Antialiasing = af::Antialias::Off;
  p.PixelStep = pixelStep;
  return p;
}

/// The pixel bounds (u0, u1, v0, v1) of points sampled in the volume's cells at depth >= near,
/// clamped to the image; NaN when none projects into it.
std::array<double, 4> SampledBounds(const af::GridGeometry& g, const af::Mat34& P, double near)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> index(-0.5, 40.5);
  std::array<double, 4> b = { std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(),
                              std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity() };
  for (int n = 0; n < 400000; ++n)
  {
    const af::Vec3 x = g.PhysicalFromIndex(af::Vec3(index(random), index(random), index(random)));
    const af::Vec3 h = P * x.homogeneous();
    const double depth = h(2) / P.row(2).leftCols<3>().norm();
    if (depth < near)
    {
      continue;
    }
    const double u = std::clamp(h(0) / h(2), 0.0, Width - 1.0);
    const double v = std::clamp(h(1) / h(2), 0.0, Height - 1.0);
    b = { std::min(b[0], u), std::max(b[1], u), std::min(b[2], v), std::max(b[3], v) };
  }
  return b;
}

double FarthestCornerDepth(const af::GridGeometry& g, const af::Mat34& P)
{
  double far = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c)
  {
    const af::Vec3 index((c & 1) ? 40.5 : -0.5, (c & 2) ? 40.5 : -0.5, (c & 4) ? 40.5 : -0.5);
    const af::Vec3 h = P * g.PhysicalFromIndex(index).homogeneous();
    far = std::max(far, h(2) / P.row(2).leftCols<3>().norm());
  }
  return far;
}
} // namespace

TEST(NearClip, AVolumeWhollyInFrontKeepsThePerspectivePyramidsPlan)
{
  const af::GridGeometry g = Volume();
  const af::Mat34 P = View(af::Vec3(60.0, -300.0, 40.0), af::Vec3::Zero());
  af::PyramidGeometry planned, expected;
  af::NearClipPart part;
  ASSERT_EQ(af::PlanNearClippedPyramid(g, P, Params(), 1.0, planned, part), "");
  ASSERT_EQ(af::PlanPyramid(g, P, Params(), expected), "");
  EXPECT_EQ(part, af::NearClipPart::Whole);
  EXPECT_EQ(planned.NearDepth, expected.NearDepth);
  EXPECT_EQ(planned.FarDepth, expected.FarDepth);
  EXPECT_EQ(planned.Slices, expected.Slices);
  EXPECT_EQ(planned.I0, expected.I0);
  EXPECT_EQ(planned.I1, expected.I1);
  EXPECT_EQ(planned.J0, expected.J0);
  EXPECT_EQ(planned.J1, expected.J1);
  EXPECT_TRUE(planned.P.isApprox(expected.P, 1e-12));
}

TEST(NearClip, ACameraInsideTheVolumeSeesItFromTheNearPlaneToItsFarthestCorner)
{
  const af::GridGeometry g = Volume();
  const af::Mat34 P = View(af::Vec3(5.0, -10.0, 3.0), af::Vec3(5.0, 100.0, 3.0));
  af::PyramidGeometry pyramid;
  af::NearClipPart part;
  ASSERT_EQ(af::PlanNearClippedPyramid(g, P, Params(), 0.25, pyramid, part), "");
  EXPECT_EQ(part, af::NearClipPart::Cut);
  EXPECT_DOUBLE_EQ(pyramid.NearDepth, 0.25);
  EXPECT_NEAR(pyramid.FarDepth, FarthestCornerDepth(g, P), 1e-9);
  // The volume fills the view: every pixel's ray.
  EXPECT_EQ(pyramid.I0, 0);
  EXPECT_EQ(pyramid.I1, Width - 1);
  EXPECT_EQ(pyramid.J0, 0);
  EXPECT_EQ(pyramid.J1, Height - 1);
  EXPECT_EQ(pyramid.BlurSigma(), 0.0);
  // Slices one voxel (2 mm) apart or closer, their samples on the pixel rays at their depths.
  EXPECT_LE(pyramid.DepthStep(), 2.0 + 1e-9);
  EXPECT_GT(pyramid.DepthStep(), 1.9);
  for (int k : { 0, pyramid.Slices / 2, pyramid.Slices - 1 })
  {
    const af::Vec3 h = P * pyramid.Point(17.0, 201.0, k).homogeneous();
    EXPECT_NEAR(h(2) / P.row(2).leftCols<3>().norm(), pyramid.Depth(k), 1e-9);
    EXPECT_NEAR(h(0) / h(2), 17.0, 1e-8);
    EXPECT_NEAR(h(1) / h(2), 201.0, 1e-8);
  }
}

TEST(NearClip, ACameraBesideTheVolumeCoversThePixelsOfThePartInFront)
{
  const af::GridGeometry g = Volume();
  // Just outside a face, looking along it: most of the volume is in front, a sliver behind.
  for (const af::Vec3& position : { af::Vec3(30.0, -45.0, 10.0), af::Vec3(-20.0, -20.0, 50.0) })
  {
    const af::Mat34 P = View(position, af::Vec3(10.0, 40.0, 0.0), 40.0);
    const double near = 3.0;
    af::PyramidGeometry pyramid;
    af::NearClipPart part;
    ASSERT_EQ(af::PlanNearClippedPyramid(g, P, Params(), near, pyramid, part), "");
    ASSERT_EQ(part, af::NearClipPart::Cut);
    const std::array<double, 4> b = SampledBounds(g, P, near);
    // Every sampled point's pixel is inside the rectangle, which is no more than its pixel rounding
    // and the sampling's shortfall (a few pixels) larger.
    EXPECT_LE(pyramid.I0, b[0]);
    EXPECT_GE(pyramid.I1, b[1]);
    EXPECT_LE(pyramid.J0, b[2]);
    EXPECT_GE(pyramid.J1, b[3]);
    EXPECT_GT(pyramid.I0, b[0] - 4.0);
    EXPECT_LT(pyramid.I1, b[1] + 4.0);
    EXPECT_GT(pyramid.J0, b[2] - 4.0);
    EXPECT_LT(pyramid.J1, b[3] + 4.0);
    EXPECT_DOUBLE_EQ(pyramid.NearDepth, near);
    EXPECT_NEAR(pyramid.FarDepth, FarthestCornerDepth(g, P), 1e-9);
  }
}

TEST(NearClip, APixelStepSamplesEveryStepthPixelOfTheCutPyramid)
{
  const af::GridGeometry g = Volume();
  const af::Mat34 P = View(af::Vec3(5.0, -10.0, 3.0), af::Vec3(5.0, 100.0, 3.0));
  af::PyramidGeometry fine, coarse;
  af::NearClipPart part;
  ASSERT_EQ(af::PlanNearClippedPyramid(g, P, Params(1), 0.25, fine, part), "");
  ASSERT_EQ(af::PlanNearClippedPyramid(g, P, Params(3), 0.25, coarse, part), "");
  EXPECT_EQ(part, af::NearClipPart::Cut);
  EXPECT_EQ(coarse.PixelStep, 3);
  EXPECT_EQ(coarse.I1, static_cast<int>(std::ceil((Width - 1) / 3.0)));
  EXPECT_EQ(coarse.J1, static_cast<int>(std::ceil((Height - 1) / 3.0)));
  // Pyramid pixel (i, j) is detector pixel (3 i, 3 j).
  const af::Vec3 h = P * coarse.Point(20.0, 30.0, coarse.Slices / 2).homogeneous();
  EXPECT_NEAR(h(0) / h(2), 60.0, 1e-8);
  EXPECT_NEAR(h(1) / h(2), 90.0, 1e-8);
  EXPECT_EQ(coarse.Slices, fine.Slices);
}

TEST(NearClip, AVolumeBehindTheCameraOrOutsideTheImageIsNothingToDraw)
{
  const af::GridGeometry g = Volume();
  af::PyramidGeometry pyramid;
  af::NearClipPart part = af::NearClipPart::Whole;
  // Looking away from it.
  EXPECT_EQ(af::PlanNearClippedPyramid(g, View(af::Vec3(0.0, -100.0, 0.0), af::Vec3(0.0, -200.0, 0.0)),
                                       Params(), 0.5, pyramid, part), "");
  EXPECT_EQ(part, af::NearClipPart::Nothing);
  EXPECT_EQ(pyramid.Slices, 0);
  // In front of the camera but far to its side.
  part = af::NearClipPart::Whole;
  EXPECT_EQ(af::PlanNearClippedPyramid(g, View(af::Vec3(500.0, -300.0, 0.0), af::Vec3(500.0, 0.0, 0.0)),
                                       Params(), 0.5, pyramid, part), "");
  EXPECT_EQ(part, af::NearClipPart::Nothing);
  // Beyond the far corners: the near plane past the whole volume.
  part = af::NearClipPart::Whole;
  EXPECT_EQ(af::PlanNearClippedPyramid(g, View(af::Vec3(0.0, -100.0, 0.0), af::Vec3::Zero()),
                                       Params(), 500.0, pyramid, part), "");
  EXPECT_EQ(part, af::NearClipPart::Nothing);
}

TEST(NearClip, BadInputSaysWhatToFix)
{
  const af::GridGeometry g = Volume();
  const af::Mat34 P = View(af::Vec3(5.0, -10.0, 3.0), af::Vec3(5.0, 100.0, 3.0));
  af::PyramidGeometry pyramid;
  af::NearClipPart part;
  EXPECT_NE(af::PlanNearClippedPyramid(g, P, Params(), 0.0, pyramid, part).find("near clipping"),
            std::string::npos);
  EXPECT_NE(af::PlanNearClippedPyramid(g, P, Params(), std::nan(""), pyramid, part)
              .find("near clipping"),
            std::string::npos);
  af::GridGeometry flat = g;
  flat.Spacing(1) = 0.0;
  EXPECT_NE(af::PlanNearClippedPyramid(flat, P, Params(), 0.25, pyramid, part).find("spacing"),
            std::string::npos);
  EXPECT_NE(af::PlanNearClippedPyramid(g, af::Mat34::Zero(), Params(), 0.25, pyramid, part)
              .find("camera"),
            std::string::npos);
  af::PyramidParams tooFine = Params();
  tooFine.SliceSpacing = 1e-4;
  EXPECT_NE(af::PlanNearClippedPyramid(g, P, tooFine, 0.25, pyramid, part).find("slices"),
            std::string::npos);
  EXPECT_EQ(part, af::NearClipPart::Nothing);
}
