#include "afPhantomVolume.h"

#include "PhantomTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace af
{
using testing::PhantomFrame;

namespace
{
AcquisitionParams SmallAcquisition()
{
  AcquisitionParams p;
  p.SliceDimensions = { 64, 64 };
  p.PixelSpacing = { 4.0, 4.0 };
  p.NumberOfSlices = 12;
  p.SliceSpacing = 8.0;
  p.SliceThickness = 8.0;
  return p;
}

struct Volume
{
  std::vector<float> Intensity;
  std::vector<std::uint8_t> Labels;
};

Volume Sample(const PhantomScene& scene, const AcquisitionParams& p, int chunks)
{
  const VolumeGeometry g = MakeVolumeGeometry(p);
  const std::size_t n =
    static_cast<std::size_t>(g.Dimensions[0]) * g.Dimensions[1] * g.Dimensions[2];
  Volume v{ std::vector<float>(n), std::vector<std::uint8_t>(n) };
  const int nz = g.Dimensions[2];
  for (int c = 0; c < chunks; ++c)
  {
    SampleVolumeSlices(scene, g, p, c * nz / chunks, (c + 1) * nz / chunks, v.Intensity.data(),
                       v.Labels.data());
  }
  return v;
}
} // namespace

TEST(PhantomVolume, UntiltedAxialGridIsCentredAndOrthonormal)
{
  AcquisitionParams p;
  const VolumeGeometry g = MakeVolumeGeometry(p);
  EXPECT_TRUE(g.Direction.isApprox(Mat3::Identity()));
  const Vec3 centre =
    g.ScannerFromIndex(0.5 * (p.SliceDimensions[0] - 1), 0.5 * (p.SliceDimensions[1] - 1),
                       0.5 * (p.NumberOfSlices - 1));
  EXPECT_LT(centre.norm(), 1e-12);
  EXPECT_NEAR(g.SliceNormal.dot(g.SliceStep()), p.SliceSpacing, 1e-12);
}

TEST(PhantomVolume, GantryTiltShearsTheGridButKeepsTheTableStep)
{
  for (double tilt : { -25.0, -10.0, 10.0, 25.0, 45.0 })
  {
    AcquisitionParams p;
    p.GantryTilt = tilt;
    const VolumeGeometry g = MakeVolumeGeometry(p);
    EXPECT_TRUE(g.SliceStep().isApprox(Vec3(0, 0, p.SliceSpacing)));
    EXPECT_NEAR(g.Direction.col(1).dot(Vec3::UnitZ()), std::sin(Radians(tilt)), 1e-12);
    EXPECT_NEAR(g.SliceNormal.dot(g.SliceStep()), p.SliceSpacing * std::cos(Radians(tilt)), 1e-12);
    EXPECT_NEAR(g.SliceNormal.dot(g.Direction.col(1)), 0.0, 1e-12);
  }
}

TEST(PhantomVolume, CoronalAndSagittalSlicesAreRightHanded)
{
  for (SliceOrientation o : { SliceOrientation::Coronal, SliceOrientation::Sagittal })
  {
    AcquisitionParams p;
    p.Orientation = o;
    const VolumeGeometry g = MakeVolumeGeometry(p);
    EXPECT_NEAR(g.Direction.determinant(), 1.0, 1e-12);
  }
}

TEST(PhantomVolume, RejectsNonsensicalAcquisitionsWithAMessage)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto message = [](auto change)
  {
    AcquisitionParams p;
    change(p);
    return ValidateAcquisition(p);
  };
  EXPECT_EQ(message([](AcquisitionParams&) {}), "");
  EXPECT_NE(message([](AcquisitionParams& p) { p.PixelSpacing[0] = 0; }).find("PixelSpacing"),
            std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.PixelSpacing[1] = -1; }).find("PixelSpacing"),
            std::string::npos);
  EXPECT_NE(message([&](AcquisitionParams& p) { p.PixelSpacing[1] = nan; }).find("PixelSpacing"),
            std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.SliceSpacing = 0; }).find("SliceSpacing"),
            std::string::npos);
  EXPECT_NE(message([&](AcquisitionParams& p) { p.SliceThickness = nan; }).find("SliceThickness"),
            std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.GantryTilt = 46; }).find("GantryTilt"),
            std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.GantryTilt = -50; }).find("GantryTilt"),
            std::string::npos);
  EXPECT_NE(message(
              [](AcquisitionParams& p)
              {
                p.GantryTilt = 10;
                p.Orientation = SliceOrientation::Sagittal;
              })
              .find("axial"),
            std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.SliceDimensions[0] = 0; }).find("SliceDimensions"),
            std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.NumberOfSlices = 0; }).find("NumberOfSlices"),
            std::string::npos);
  EXPECT_NE(
    message([](AcquisitionParams& p) { p.PartialVolumeSamples = 0; }).find("PartialVolumeSamples"),
    std::string::npos);
  EXPECT_NE(message([](AcquisitionParams& p) { p.NoiseStandardDeviation = -1; }).find("Noise"),
            std::string::npos);
}

TEST(PhantomVolume, VoxelsAwayFromSurfacesHoldTheTissueValueExactly)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  const AcquisitionParams p = SmallAcquisition();
  const VolumeGeometry g = MakeVolumeGeometry(p);
  const Volume v = Sample(scene, p, 1);
  int homogeneous = 0, mixed = 0;
  for (std::size_t n = 0; n < v.Intensity.size(); ++n)
  {
    const int i = n % g.Dimensions[0];
    const int j = (n / g.Dimensions[0]) % g.Dimensions[1];
    const int k = n / (g.Dimensions[0] * g.Dimensions[1]);
    const Vec3 centre = TransformPoint(g.FrameFromScanner, g.ScannerFromIndex(i, j, k));
    if (!scene.NearSurface(centre, 0.5 * Vec3(4, 4, 8).norm()))
    {
      ++homogeneous;
      ASSERT_EQ(v.Intensity[n],
                static_cast<float>(TissueValue(static_cast<Tissue>(v.Labels[n]), Modality::CT)));
    }
    else
    {
      ++mixed;
    }
  }
  EXPECT_GT(homogeneous, 10000);
  EXPECT_GT(mixed, 1000);
}

TEST(PhantomVolume, PartialVolumeAveragesAcrossTheSkullBoundary)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  AcquisitionParams p = SmallAcquisition();
  const Volume v = Sample(scene, p, 1);
  // Some voxels lie between scalp and bone values: the boundary is averaged, not aliased.
  int between = 0;
  for (float x : v.Intensity)
  {
    between += x > 100.0f && x < 1100.0f;
  }
  EXPECT_GT(between, 100);
}

TEST(PhantomVolume, ResultDoesNotDependOnHowSlicesAreSplit)
{
  const PhantomScene scene(PhantomFrame(), Modality::MR);
  AcquisitionParams p = SmallAcquisition();
  p.NoiseStandardDeviation = 20.0;
  p.Seed = 42;
  p.GantryTilt = 12.0;
  p.FrameRotation = Vec3(3, -2, 5);
  const Volume a = Sample(scene, p, 1);
  const Volume b = Sample(scene, p, 5);
  EXPECT_EQ(a.Intensity, b.Intensity);
  EXPECT_EQ(a.Labels, b.Labels);
  p.Seed = 43;
  EXPECT_NE(Sample(scene, p, 1).Intensity, a.Intensity);
}

TEST(PhantomVolume, NoiseHasTheRequestedStandardDeviation)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  AcquisitionParams p = SmallAcquisition();
  const Volume clean = Sample(scene, p, 1);
  p.NoiseStandardDeviation = 15.0;
  const Volume noisy = Sample(scene, p, 1);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < clean.Intensity.size(); ++i)
  {
    const double x = static_cast<double>(noisy.Intensity[i]) - clean.Intensity[i];
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(clean.Intensity.size());
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // 49152 samples: the standard errors are 0.07 (mean) and 0.05 (sd).
  EXPECT_NEAR(mean, 0.0, 0.35);
  EXPECT_NEAR(sd, 15.0, 0.25);
}

TEST(PhantomVolume, RodCentresInsideTheSlabAreRodValued)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  AcquisitionParams p;
  p.SliceDimensions = { 256, 256 };
  p.NumberOfSlices = 1; // the slice through the scanner origin
  const VolumeGeometry g = MakeVolumeGeometry(p);
  Volume v{ std::vector<float>(256 * 256), std::vector<std::uint8_t>(256 * 256) };
  SampleVolumeSlices(scene, g, p, 0, 1, v.Intensity.data(), v.Labels.data());
  // The axial slice at z = 0 cuts each of the nine CT rods: the voxel nearest each crossing is rod.
  int found = 0;
  for (const auto& rod : scene.GetRods())
  {
    const Vec3 a = rod.Shape.Start, b = rod.Shape.End;
    const double s = -a.z() / (b.z() - a.z());
    const Vec3 x = a + s * (b - a);
    const int i = static_cast<int>(std::lround((x.x() - g.Origin.x()) / g.Spacing[0]));
    const int j = static_cast<int>(std::lround((x.y() - g.Origin.y()) / g.Spacing[1]));
    found += v.Labels[i + 256 * j] == Rod;
  }
  EXPECT_EQ(found, 9);
}
} // namespace af
