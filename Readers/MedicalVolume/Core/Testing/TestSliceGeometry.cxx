#include "afSliceGeometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace af
{
namespace
{
// An axial stack of n slices, tilted by `tilt` degrees about the row axis, stepping along the
// table.
std::vector<SliceHeader> Stack(int n, double tilt, double step,
                               const Vec3& start = Vec3(-120, -130, 40))
{
  std::vector<SliceHeader> slices;
  const Vec3 row = Vec3::UnitX();
  const Vec3 column = RotationAboutAxis(row, tilt) * Vec3::UnitY();
  for (int k = 0; k < n; ++k)
  {
    SliceHeader s;
    s.File = "slice" + std::to_string(k) + ".dcm";
    s.Position = start + Vec3(0, 0, k * step);
    s.RowDirection = row;
    s.ColumnDirection = column;
    s.ColumnSpacing = 0.7;
    s.RowSpacing = 0.8;
    s.Columns = 512;
    s.Rows = 480;
    slices.push_back(s);
  }
  return slices;
}
} // namespace

TEST(SliceGeometry, UntiltedStackIsOrthogonal)
{
  StackGeometry g;
  std::string error;
  ASSERT_TRUE(ComputeStackGeometry(Stack(20, 0.0, 2.5), g, error)) << error;
  EXPECT_TRUE(g.Direction.isApprox(Mat3::Identity()));
  EXPECT_TRUE(g.Spacing.isApprox(Vec3(0.7, 0.8, 2.5)));
  EXPECT_NEAR(g.TiltDegrees, 0.0, 1e-12);
  EXPECT_EQ(g.Dimensions[2], 20);
  EXPECT_TRUE(g.Warnings.empty());
}

TEST(SliceGeometry, TiltIsTheAngleBetweenStepAndNormal)
{
  for (double tilt : { -25.0, -10.0, 10.0, 25.0 })
  {
    std::vector<SliceHeader> slices = Stack(30, tilt, 1.25);
    std::shuffle(slices.begin(), slices.end(), std::mt19937(4));
    StackGeometry g;
    std::string error;
    ASSERT_TRUE(ComputeStackGeometry(slices, g, error)) << error;
    EXPECT_NEAR(g.TiltDegrees, std::abs(tilt), 1e-9);
    EXPECT_TRUE(g.Step.isApprox(Vec3(0, 0, 1.25)));
    EXPECT_TRUE(g.Direction.col(2).isApprox(Vec3::UnitZ()));
    // Sorted along the normal: the first file is the lowest slice.
    EXPECT_EQ(g.Files.front(), "slice0.dcm");
    EXPECT_EQ(g.Files.back(), "slice29.dcm");
  }
}

TEST(SliceGeometry, MissingSlicesAreNamed)
{
  std::vector<SliceHeader> slices = Stack(10, 0.0, 2.0);
  slices.erase(slices.begin() + 4);
  StackGeometry g;
  std::string error;
  EXPECT_FALSE(ComputeStackGeometry(slices, g, error));
  EXPECT_NE(error.find("missing between 'slice3.dcm'"), std::string::npos) << error;
  EXPECT_NE(error.find("'slice5.dcm'"), std::string::npos) << error;
}

TEST(SliceGeometry, DuplicatesAndMixedSeriesAreRejected)
{
  StackGeometry g;
  std::string error;
  std::vector<SliceHeader> duplicate = Stack(5, 0.0, 2.0);
  duplicate.push_back(duplicate[2]);
  duplicate.back().File = "copy.dcm";
  EXPECT_FALSE(ComputeStackGeometry(duplicate, g, error));
  EXPECT_NE(error.find("same position"), std::string::npos) << error;

  std::vector<SliceHeader> mixed = Stack(5, 0.0, 2.0);
  mixed[3].RowDirection = Vec3::UnitY();
  mixed[3].ColumnDirection = Vec3::UnitZ();
  EXPECT_FALSE(ComputeStackGeometry(mixed, g, error));
  EXPECT_NE(error.find("mixes series"), std::string::npos) << error;

  std::vector<SliceHeader> sizes = Stack(5, 0.0, 2.0);
  sizes[1].Rows = 256;
  EXPECT_FALSE(ComputeStackGeometry(sizes, g, error));
  EXPECT_NE(error.find("mixes series"), std::string::npos) << error;

  std::vector<SliceHeader> spacing = Stack(5, 0.0, 2.0);
  for (auto& s : spacing)
  {
    s.RowSpacing = 0.0;
  }
  EXPECT_FALSE(ComputeStackGeometry(spacing, g, error));
  EXPECT_NE(error.find("PixelSpacing"), std::string::npos) << error;

  EXPECT_FALSE(ComputeStackGeometry({}, g, error));
}

TEST(SliceGeometry, UnevenStepsWarnAndLargeOffsetsStayExact)
{
  std::vector<SliceHeader> slices = Stack(6, 10.0, 3.0, Vec3(1e5, -2e5, 3e5));
  slices[3].Position.z() += 0.2; // 3.2 and 2.8 mm steps
  StackGeometry g;
  std::string error;
  ASSERT_TRUE(ComputeStackGeometry(slices, g, error)) << error;
  EXPECT_EQ(g.Warnings.size(), 2u);
  EXPECT_NEAR(g.TiltDegrees, 10.0, 1e-6);
  EXPECT_TRUE(g.Origin.isApprox(Vec3(1e5, -2e5, 3e5)));
}

TEST(SliceGeometry, SingleSliceUsesItsThicknessAlongTheNormal)
{
  std::vector<SliceHeader> slices = Stack(1, 0.0, 1.0);
  slices[0].SliceThickness = 5.0;
  StackGeometry g;
  std::string error;
  ASSERT_TRUE(ComputeStackGeometry(slices, g, error)) << error;
  EXPECT_DOUBLE_EQ(g.Spacing[2], 5.0);
}
TEST(SliceGeometry, ASliceOutOfLineWithTheSeriesIsRefusedNotStackedInLine)
{
  for (const double x : { 1e308, 5.0, -1e308 })
  {
    for (const double tilt : { 0.0, 15.0 })
    {
      std::vector<SliceHeader> slices = Stack(8, tilt, 2.0);
      slices[5].Position.x() = x;
      StackGeometry g;
      std::string error;
      EXPECT_FALSE(ComputeStackGeometry(slices, g, error)) << x << " " << tilt;
      EXPECT_NE(error.find("'slice5.dcm'"), std::string::npos) << error;
      EXPECT_NE(error.find(std::abs(x) > 1e7 ? "more than 1e+07 mm from the origin"
                                             : "within the image plane"),
                std::string::npos)
        << error;
    }
  }
  // The first slice out of line is named too, not its neighbour; less than a pixel is read.
  std::vector<SliceHeader> first = Stack(8, 15.0, 2.0);
  first[0].Position.x() += 40.0;
  StackGeometry g;
  std::string error;
  EXPECT_FALSE(ComputeStackGeometry(first, g, error));
  EXPECT_NE(error.find("'slice0.dcm'"), std::string::npos) << error;
  std::vector<SliceHeader> jitter = Stack(8, 15.0, 2.0);
  jitter[3].Position.x() += 0.3;
  EXPECT_TRUE(ComputeStackGeometry(jitter, g, error)) << error;
}

TEST(SliceGeometry, ASliceAtANonFinitePositionIsNamedAsCorrupt)
{
  // NaN or infinity in any coordinate of a later slice: said as such, not as another orientation.
  for (int axis = 0; axis < 3; ++axis)
  {
    for (double bad :
         { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
    {
      std::vector<SliceHeader> slices = Stack(6, 0.0, 2.0);
      slices[3].Position[axis] = bad;
      StackGeometry g;
      std::string error;
      EXPECT_FALSE(ComputeStackGeometry(slices, g, error));
      EXPECT_NE(error.find("'slice3.dcm'"), std::string::npos) << error;
      EXPECT_NE(error.find("has an ImagePositionPatient that is not a number"), std::string::npos)
        << error;
    }
  }
}

TEST(SliceGeometry, ParallelDirectionsEmptySlicesAndUnusableThicknessesAreCaught)
{
  StackGeometry g;
  std::string error;
  std::vector<SliceHeader> parallel = Stack(3, 0.0, 2.0);
  for (SliceHeader& s : parallel)
  {
    s.ColumnDirection = Vec3(1, 1e-5, 0);
  }
  EXPECT_FALSE(ComputeStackGeometry(parallel, g, error));
  EXPECT_NE(error.find("not perpendicular"), std::string::npos) << error;

  // Directions whose squared length overflows are still directions, not zero vectors.
  std::vector<SliceHeader> huge = Stack(1, 0.0, 1.0);
  huge[0].RowDirection = Vec3(-9.5e307, 311.0, 173.0);
  huge[0].ColumnDirection = Vec3(452.0, 1.7e308, 1e-300);
  ASSERT_TRUE(ComputeStackGeometry(huge, g, error)) << error;
  EXPECT_TRUE(g.Direction.isApprox(Mat3(Vec3(-1, 1, -1).asDiagonal()), 1e-9)) << g.Direction;
  EXPECT_DOUBLE_EQ(g.Spacing[2], 1.0);

  std::vector<SliceHeader> empty = Stack(3, 0.0, 2.0);
  for (SliceHeader& s : empty)
  {
    s.Columns = 0;
  }
  EXPECT_FALSE(ComputeStackGeometry(empty, g, error));
  EXPECT_NE(error.find("0 x 480 pixels"), std::string::npos) << error;

  for (const double thickness : { 1e-320, std::numeric_limits<double>::infinity(), 1e300 })
  {
    std::vector<SliceHeader> one = Stack(1, 0.0, 1.0);
    one[0].SliceThickness = thickness;
    ASSERT_TRUE(ComputeStackGeometry(one, g, error)) << error;
    EXPECT_DOUBLE_EQ(g.Spacing[2], 1.0) << thickness;
    ASSERT_EQ(g.Warnings.size(), 1u) << thickness;
    EXPECT_NE(g.Warnings[0].find("given 1 mm"), std::string::npos) << g.Warnings[0];
  }
}

} // namespace af
