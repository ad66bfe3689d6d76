// What a localisation looks for before any rod is found: the modality, the localizers it images,
// how long a rod section can be in a slice, and picked sections snapped to their slices.
#include "afLocalizationInputs.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using af::Mat3;
using af::Vec3;

/// An N-localizer in the plane x = `x`: parallel rods `width` apart along y, `height` tall along z.
af::FrameLocalizer Localizer(const std::string& name, double x, double width, double height,
                             double diameter, std::vector<std::string> modalities)
{
  af::FrameLocalizer l;
  l.Name = name;
  l.RodDiameter = diameter;
  l.Modalities = std::move(modalities);
  l.Rods[0].Start = Vec3(x, 0, 0);
  l.Rods[0].End = Vec3(x, 0, height);
  l.Rods[2].Start = Vec3(x, width, 0);
  l.Rods[2].End = Vec3(x, width, height);
  l.Rods[1].Start = l.Rods[0].Start;
  l.Rods[1].End = l.Rods[2].End;
  return l;
}

af::SliceStack AxialStack(const Vec3& origin, const Vec3& spacing, int slices)
{
  af::SliceStack stack;
  stack.Origin = origin;
  stack.ScannerFromIndex = spacing.asDiagonal();
  stack.Dimensions = { 64, 64, slices };
  return stack;
}
} // namespace

TEST(LocalizationModality, TheUsersChoiceWinsOverTheVolumesRecord)
{
  std::string error;
  EXPECT_EQ(af::ResolveModality("MR", "CT", -1000.0, error), "MR");
  EXPECT_EQ(af::ResolveModality("CT", "", 0.0, error), "CT");
  EXPECT_TRUE(error.empty());
}

TEST(LocalizationModality, TheVolumesRecordIsUsedWhenTheUserChoseNone)
{
  std::string error;
  EXPECT_EQ(af::ResolveModality("", "MR", -1024.0, error), "MR");
  EXPECT_EQ(af::ResolveModality("", "CT", 0.0, error), "CT");
}

TEST(LocalizationModality, AVolumeReachingDownToAirIsACtAndOneThatDoesNotAnMr)
{
  std::string error;
  EXPECT_EQ(af::ResolveModality("", "", -1024.0, error), "CT");
  EXPECT_EQ(af::ResolveModality("", "", -500.5, error), "CT");
  EXPECT_EQ(af::ResolveModality("", "", -500.0, error), "MR");
  EXPECT_EQ(af::ResolveModality("", "", 0.0, error), "MR");
}

TEST(LocalizationModality, ARecordedModalityThatIsNeitherCtNorMrIsRefusedByName)
{
  std::string error;
  EXPECT_EQ(af::ResolveModality("", "PT", -1000.0, error), "");
  EXPECT_NE(error.find("\"PT\""), std::string::npos) << error;
  EXPECT_NE(error.find("set Modality"), std::string::npos) << error;
}

TEST(LocalizationLocalizers, PicksTheLocalizersOfTheModalityWithTheirWidestRodAndSteepestDiagonal)
{
  af::FrameModel model;
  // A 45 degree diagonal (width = height) with 3 mm rods for both, a steeper one for CT only
  // (atan(120 / 60) from the rods), and a 9 mm MR-only one.
  model.Localizers = { Localizer("both", 0, 100, 100, 3, { "CT", "MR" }),
                       Localizer("ct", 200, 120, 60, 4, { "CT" }),
                       Localizer("mr", 400, 10, 100, 9, { "MR" }) };
  const af::ModalityLocalizers ct = af::LocalizersFor(model, "CT");
  EXPECT_EQ(ct.Localizers, (std::vector<int>{ 0, 1 }));
  EXPECT_DOUBLE_EQ(ct.RodDiameter, 4.0);
  EXPECT_NEAR(ct.RodAngleDegrees, std::atan2(120.0, 60.0) * 180.0 / M_PI, 1e-9);
  const af::ModalityLocalizers mr = af::LocalizersFor(model, "MR");
  EXPECT_EQ(mr.Localizers, (std::vector<int>{ 0, 2 }));
  EXPECT_DOUBLE_EQ(mr.RodDiameter, 9.0);
  EXPECT_NEAR(mr.RodAngleDegrees, 45.0, 1e-9);
}

TEST(LocalizationLocalizers, AModelWithNoLocalizerForTheModalityGivesNone)
{
  af::FrameModel model;
  model.Localizers = { Localizer("ct", 0, 100, 100, 3, { "CT" }) };
  EXPECT_TRUE(af::LocalizersFor(model, "MR").Localizers.empty());
}

TEST(LocalizationRodSectionLength, ARodAlongTheSliceNormalLeavesItsDiameter)
{
  const Mat3 scannerFromIndex = Vec3(0.5, 0.5, 2.0).asDiagonal();
  EXPECT_NEAR(af::MaxRodSectionLength(3.0, 0.0, 1e-12, scannerFromIndex), 3.0, 1e-9);
}

TEST(LocalizationRodSectionLength, ARodAt45DegreesAddsOneSliceStepToItsStretchedDiameter)
{
  // A rod 45 degrees from the normal: its cut is d / cos 45 wide, and it moves one slice step
  // (2 mm) sideways through the slab.
  const Mat3 scannerFromIndex = Vec3(0.5, 0.5, 2.0).asDiagonal();
  EXPECT_NEAR(af::MaxRodSectionLength(3.0, 30.0, 15.0, scannerFromIndex),
              3.0 * std::sqrt(2.0) + 2.0, 1e-9);
}

TEST(LocalizationRodSectionLength, TheObliquityIsCappedAt80Degrees)
{
  const Mat3 scannerFromIndex = Vec3(1.0, 1.0, 1.0).asDiagonal();
  const double at80 = 2.0 / std::cos(80.0 * M_PI / 180.0) + std::tan(80.0 * M_PI / 180.0);
  EXPECT_NEAR(af::MaxRodSectionLength(2.0, 60.0, 45.0, scannerFromIndex), at80, 1e-9);
}

TEST(LocalizationRodSectionLength, AGantryTiltCountsTheSliceStepAlongTheSliceNormal)
{
  // Slices 3 mm apart along z, sheared by a 20 degree tilt: the slab is 3 cos 20 mm thick.
  const double tilt = 20.0 * M_PI / 180.0;
  Mat3 scannerFromIndex = Mat3::Identity();
  scannerFromIndex.col(2) = 3.0 / std::cos(tilt) * Vec3(0, std::sin(tilt), std::cos(tilt));
  EXPECT_NEAR(af::MaxRodSectionLength(0.0, 45.0, 1e-12, scannerFromIndex), 3.0, 1e-9);
}

TEST(LocalizationPickedSections, PointsOnTheSlicesKeepTheirPositionAndGetTheirSlice)
{
  const af::SliceStack stack = AxialStack(Vec3(-10, -20, 5), Vec3(0.5, 0.5, 2.0), 10);
  std::vector<af::RodPoint> points;
  // Slice 3 is at z = 5 + 6 = 11; a fifth of a slice off still counts.
  EXPECT_EQ(af::SnapPickedSections({ Vec3(1, 2, 11), Vec3(0, 0, 5.4), Vec3(3, 3, 23) }, stack,
                                   points),
            "");
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].Slice, 3);
  EXPECT_EQ(points[1].Slice, 0);
  EXPECT_EQ(points[2].Slice, 9);
  EXPECT_EQ(points[0].Scanner, Vec3(1, 2, 11));
  EXPECT_EQ(points[1].Scanner, Vec3(0, 0, 5.4));
}

TEST(LocalizationPickedSections, APointBetweenSlicesIsRefusedNamingItsSliceIndex)
{
  const af::SliceStack stack = AxialStack(Vec3(0, 0, 0), Vec3(1, 1, 2.0), 10);
  std::vector<af::RodPoint> points;
  const std::string problem =
    af::SnapPickedSections({ Vec3(0, 0, 2), Vec3(0, 0, 7) }, stack, points);
  EXPECT_NE(problem.find("picked point 1 lies at slice index 3.5"), std::string::npos) << problem;
}

TEST(LocalizationPickedSections, APointBeyondTheLastSliceOrNotFiniteIsRefused)
{
  const af::SliceStack stack = AxialStack(Vec3(0, 0, 0), Vec3(1, 1, 1), 4);
  std::vector<af::RodPoint> points;
  EXPECT_NE(af::SnapPickedSections({ Vec3(0, 0, 4) }, stack, points), "");
  EXPECT_NE(af::SnapPickedSections({ Vec3(0, 0, -1) }, stack, points), "");
  EXPECT_NE(af::SnapPickedSections({ Vec3(0, std::nan(""), 1) }, stack, points), "");
}

TEST(LocalizationPickedSections, ARotatedStackSnapsAlongItsOwnSliceAxis)
{
  // Coronal slices: index axes x, z and -y (1 mm), so the slice of a point is minus its y.
  af::SliceStack stack = AxialStack(Vec3(0, 0, 0), Vec3(1, 1, 1), 10);
  stack.ScannerFromIndex.col(1) = Vec3(0, 0, 1);
  stack.ScannerFromIndex.col(2) = Vec3(0, -1, 0);
  std::vector<af::RodPoint> points;
  EXPECT_EQ(af::SnapPickedSections({ Vec3(0, -6, 3), Vec3(2, 0, 6) }, stack, points), "");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].Slice, 6);
  EXPECT_EQ(points[1].Slice, 0);
  EXPECT_NE(af::SnapPickedSections({ Vec3(0, -6.5, 0) }, stack, points), "");
}

TEST(LocalizationFoundSections, EachSectionLiesAtItsPixelOfItsSlice)
{
  const af::SliceStack stack = AxialStack(Vec3(-10, -20, 5), Vec3(0.5, 0.25, 2.0), 3);
  std::vector<std::vector<af::RodSection>> found(3);
  found[0].push_back({ 2.0, 4.0 });
  found[2].push_back({ 1.5, 0.0 });
  found[2].push_back({ 0.0, 8.0 });
  const std::vector<af::RodPoint> points = af::RodPointsOfSlices(found, stack);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].Slice, 0);
  EXPECT_TRUE(points[0].Scanner.isApprox(Vec3(-9, -19, 5)));
  EXPECT_EQ(points[1].Slice, 2);
  EXPECT_TRUE(points[1].Scanner.isApprox(Vec3(-9.25, -20, 9)));
  EXPECT_TRUE(points[2].Scanner.isApprox(Vec3(-10, -18, 9)));
}
