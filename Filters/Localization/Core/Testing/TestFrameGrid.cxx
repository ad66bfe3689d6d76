// The grid of a localised volume in frame mm: the scanner grid moved by frameFromScanner, or the
// frame-axes grid that covers the model's localizers.
#include "afFrameGrid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using af::Mat3;
using af::Mat4;
using af::Vec3;

af::GridGeometry ScannerGrid()
{
  af::GridGeometry grid;
  grid.Dimensions = { 7, 5, 3 };
  grid.Origin = Vec3(-40.0, 12.5, 90.0);
  grid.Spacing = Vec3(0.75, 0.5, 3.0);
  // A gantry tilt: the slice axis leans 15 degrees towards y.
  const double tilt = 15.0 * M_PI / 180.0;
  grid.Direction.col(2) = Vec3(0.0, std::sin(tilt), std::cos(tilt));
  return grid;
}

Mat4 Rigid(double degreesAboutZ, const Vec3& translation)
{
  const double a = degreesAboutZ * M_PI / 180.0;
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Vec3 Apply(const Mat4& m, const Vec3& x)
{
  return (m * x.homogeneous()).head<3>();
}

af::FrameModel OneLocalizer(const Vec3& start, const Vec3& end)
{
  af::FrameModel model;
  model.Localizers.resize(1);
  model.Localizers[0].Rods[0].Start = start;
  model.Localizers[0].Rods[0].End = Vec3(start.x(), start.y(), end.z());
  model.Localizers[0].Rods[1].Start = start;
  model.Localizers[0].Rods[1].End = end;
  model.Localizers[0].Rods[2].Start = Vec3(end.x(), end.y(), start.z());
  model.Localizers[0].Rods[2].End = end;
  return model;
}
} // namespace

TEST(LocalizationFrameGrid, EverySampleLiesWhereTheTransformPutsItsScannerPosition)
{
  const af::GridGeometry scanner = ScannerGrid();
  Mat4 similarity = Rigid(-120.0, Vec3(3, 4, 5));
  similarity.topLeftCorner<3, 3>() *= 0.98;
  Mat4 affine = Rigid(7.0, Vec3(-1, 0, 2));
  affine(0, 1) += 0.05; // a shear
  for (const Mat4& frameFromScanner : { Rigid(30.0, Vec3(5, -7, 100)), similarity, affine })
  {
    const af::GridGeometry frame = af::FrameGridOf(scanner, frameFromScanner);
    EXPECT_EQ(frame.Dimensions, scanner.Dimensions);
    for (int k = 0; k < 3; ++k)
    {
      for (int i = 0; i < 7; i += 3)
      {
        const Vec3 index(i, 4 - k, k);
        const Vec3 expected = Apply(frameFromScanner, scanner.PhysicalFromIndex(index));
        EXPECT_LT((frame.PhysicalFromIndex(index) - expected).norm(), 1e-9);
      }
    }
  }
}

TEST(LocalizationFrameGrid, ARigidFitKeepsTheSpacingAndTurnsTheDirection)
{
  const af::GridGeometry scanner = ScannerGrid();
  const Mat4 frameFromScanner = Rigid(90.0, Vec3(1, 2, 3));
  const af::GridGeometry frame = af::FrameGridOf(scanner, frameFromScanner);
  EXPECT_TRUE(frame.Spacing.isApprox(scanner.Spacing, 1e-12));
  EXPECT_TRUE(frame.Direction.isApprox(frameFromScanner.topLeftCorner<3, 3>() * scanner.Direction,
                                       1e-12));
  EXPECT_TRUE(frame.Origin.isApprox(Vec3(-12.5 + 1, -40 + 2, 93), 1e-12));
}

TEST(LocalizationFrameGrid, ASimilarityFitScalesTheSpacingAndKeepsUnitDirections)
{
  const af::GridGeometry scanner = ScannerGrid();
  Mat4 frameFromScanner = Rigid(10.0, Vec3(0, 0, 0));
  frameFromScanner.topLeftCorner<3, 3>() *= 1.02;
  const af::GridGeometry frame = af::FrameGridOf(scanner, frameFromScanner);
  EXPECT_TRUE(frame.Spacing.isApprox(1.02 * scanner.Spacing, 1e-12));
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_NEAR(frame.Direction.col(c).norm(), 1.0, 1e-12);
  }
}

TEST(LocalizationFrameAxesGrid, TheOutputSpacingWinsElseTheSmallestInputSpacing)
{
  EXPECT_EQ(af::FrameAxesVoxel(1.25, Vec3(0.5, 0.4, 3.0)), 1.25);
  EXPECT_EQ(af::FrameAxesVoxel(0.0, Vec3(0.5, 0.4, 3.0)), 0.4);
}

TEST(LocalizationFrameAxesGrid, CoversEveryRodWithATenMillimetreMarginAlongTheFrameAxes)
{
  const af::FrameModel model = OneLocalizer(Vec3(-60, -50, -40), Vec3(-60, 50, 80));
  const af::GridGeometry grid = af::FrameAxesGrid(model, 1.5);
  EXPECT_TRUE(grid.Direction.isIdentity());
  EXPECT_EQ(grid.Spacing, Vec3::Constant(1.5));
  EXPECT_EQ(grid.Origin, Vec3(-70, -60, -50));
  const Vec3 last = grid.PhysicalFromIndex(Vec3(grid.Dimensions[0] - 1, grid.Dimensions[1] - 1,
                                                grid.Dimensions[2] - 1));
  // The far corner reaches 10 mm past the rods' ends, by less than one voxel more.
  for (int a = 0; a < 3; ++a)
  {
    const double far = (a == 0 ? -60.0 : a == 1 ? 50.0 : 80.0) + 10.0;
    EXPECT_GE(last[a], far);
    EXPECT_LT(last[a], far + 1.5 + 1e-9);
  }
}
