// Frame localisation of simulated CT volumes (the phantom's core): rods found by the detector, then
// located with the right and with the wrong frame model.
#include "afFrameAcceptance.h"
#include "afFrameLocalization.h"
#include "afLocalizerAssignment.h"
#include "afPhantomVolume.h"
#include "afRodDetection.h"

#include <gtest/gtest.h>

#include <iostream>

namespace
{
using af::Mat3;
using af::Mat4;
using af::Vec3;

/// The shipped Leksell G box with its centre (100, 100, 100) moved to the frame origin, where the
/// phantom's head sits: the same rods, in coordinates 100 mm off in each axis.
af::FrameModel CentredLeksell()
{
  af::FrameModel model;
  std::string error;
  EXPECT_TRUE(af::GetEmbeddedFrameModel("LeksellG", model, error)) << error;
  for (af::FrameLocalizer& l : model.Localizers)
  {
    for (af::FrameRod& rod : l.Rods)
    {
      rod.Start -= Vec3::Constant(100.0);
      rod.End -= Vec3::Constant(100.0);
    }
  }
  return model;
}

struct Scan
{
  af::VolumeGeometry Geometry;
  std::vector<af::RodPoint> Points;
  af::SliceStack Stack;
};

/// A CT of the phantom's head in `frame`, turned `angles` (degrees) from scannerFromFrame =
/// `nominal`, with the rods found slice by slice as the filter finds them.
Scan ScanAndDetect(const af::FrameModel& frame, const Vec3& angles, double noiseHu,
                   double tilt = 0.0)
{
  af::AcquisitionParams params;
  params.SliceDimensions = { 240, 240 };
  params.PixelSpacing = { 1.0, 1.0 };
  params.NumberOfSlices = 80;
  params.SliceSpacing = 2.0;
  params.SliceThickness = 2.0;
  params.FrameRotation = angles;
  params.NoiseStandardDeviation = noiseHu;
  params.GantryTilt = tilt;
  EXPECT_EQ(af::ValidateAcquisition(params), "");
  const af::PhantomScene scene(frame, af::Modality::CT);
  Scan scan;
  scan.Geometry = af::MakeVolumeGeometry(params);
  const auto& d = scan.Geometry.Dimensions;
  const std::size_t slice = static_cast<std::size_t>(d[0]) * d[1];
  std::vector<float> intensity(slice * d[2]);
  std::vector<std::uint8_t> labels(intensity.size());
  af::SampleVolumeSlices(scene, scan.Geometry, params, 0, d[2], intensity.data(), labels.data());
  double threshold = 0.0;
  std::string rule;
  EXPECT_TRUE(af::AutomaticRodThreshold(intensity.data(), intensity.size(), "CT", threshold, rule));
  af::RodDetectionParams detection;
  detection.Threshold = threshold;
  detection.RodDiameter = 2.0;
  detection.MaxLength = 20.0;
  for (int k = 0; k < d[2]; ++k)
  {
    const af::SliceImage image{ intensity.data() + k * slice, d[0], d[1], 1.0, 1.0 };
    for (const af::RodSection& s : af::DetectRodSections(image, detection))
    {
      scan.Points.push_back({ k, scan.Geometry.ScannerFromIndex(s.I, s.J, k) });
    }
  }
  scan.Stack.Origin = scan.Geometry.Origin;
  scan.Stack.ScannerFromIndex = scan.Geometry.Direction * scan.Geometry.Spacing.asDiagonal();
  scan.Stack.Dimensions = d;
  return scan;
}

af::FrameLocalizationParams ParamsFor(const af::FrameModel& model, const Scan& scan)
{
  af::FrameLocalizationParams p;
  for (std::size_t i = 0; i < model.Localizers.size(); ++i)
  {
    if (model.Localizers[i].UsedBy("CT"))
    {
      p.Localizers.push_back(static_cast<int>(i));
    }
  }
  p.SliceSpacing = 2.0;
  p.HasNominal = af::NominalFrameFromPatient(model, p.NominalFrameFromScanner);
  p.HasStack = true;
  p.Stack = scan.Stack;
  return p;
}

TEST(FrameLocalizationVolume, LocalizesALeksellBoxCtAndRefusesTheOtherModelsNamingLeksell)
{
  const af::FrameModel leksell = CentredLeksell();
  // Leksell's axes in LPS: x left, y anterior, z inferior, so scannerFromFrame turns 180 degrees
  // about x; the head pitched 20 degrees in the box.
  const Scan scan = ScanAndDetect(leksell, Vec3(200.0, 2.0, 3.0), 20.0);
  const Mat4& truth = scan.Geometry.FrameFromScanner;
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(scan.Points, leksell, ParamsFor(leksell, scan), r, error)) << error;
  double worst = 0.0;
  for (const af::FrameLocalizer& l : leksell.Localizers)
  {
    for (const af::FrameRod& rod : l.Rods)
    {
      const Vec3 scanner = af::TransformPoint(truth.inverse(), rod.End);
      worst = std::max(worst, (af::TransformPoint(r.FrameFromScanner, scanner) - rod.End).norm());
    }
  }
  EXPECT_LE(worst, 0.3);
  EXPECT_LE(r.RmsResidual, 0.2);
  EXPECT_LE(r.RodRms, 0.2);

  for (const char* name : { "BRW", "AngioFusionPhantom" })
  {
    SCOPED_TRACE(name);
    af::FrameModel other;
    ASSERT_TRUE(af::GetEmbeddedFrameModel(name, other, error)) << error;
    const af::FrameLocalizationParams p = ParamsFor(other, scan);
    EXPECT_FALSE(af::LocalizeFrame(scan.Points, other, p, r, error));
    EXPECT_NE(error.find("check the frame model"), std::string::npos) << error;
    EXPECT_EQ(af::SuggestFrameModel(scan.Points, "CT", name, p), "LeksellG");
  }
}
} // namespace
