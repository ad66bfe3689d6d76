// When a frame localisation is refused: the wrong frame model, a localizer missing from the slices
// that cut it, a frame turned from its nominal orientation, and blobs beside rods that have ended.
#include "SyntheticSections.h"
#include "afFrameAcceptance.h"
#include "afFrameLocalization.h"
#include "afLocalizerAssignment.h"

#include <gtest/gtest.h>

#include <iostream>

namespace
{
using af::Mat3;
using af::Mat4;
using af::Vec3;
using aftest::Acquisition;
using aftest::NominalCt;

af::FrameModel Model(const std::string& name)
{
  af::FrameModel model;
  std::string error;
  EXPECT_TRUE(af::GetEmbeddedFrameModel(name, model, error)) << error;
  return model;
}

af::FrameLocalizationParams ParamsWithStack(const af::FrameModel& model, const Acquisition& a)
{
  af::FrameLocalizationParams p = aftest::Params(model, a.Spacing);
  p.HasStack = true;
  p.Stack = aftest::Stack(a);
  return p;
}

/// The worst distance (mm) between where the found and true transforms put the frame's rods.
double PoseError(const af::FrameModel& truthModel, const Mat4& found, const Mat4& scannerFromFrame)
{
  double worst = 0.0;
  for (const af::FrameLocalizer& l : truthModel.Localizers)
  {
    for (const af::FrameRod& rod : l.Rods)
    {
      for (const Vec3& x : { rod.Start, rod.End })
      {
        worst = std::max(
          worst, (af::TransformPoint(found, af::TransformPoint(scannerFromFrame, x)) - x).norm());
      }
    }
  }
  return worst;
}

TEST(FrameAcceptance, RefusesEveryShippedFrameReadAsAnotherAndNamesTheRightOne)
{
  for (const std::string& imaged : af::EmbeddedFrameModelNames())
  {
    const af::FrameModel truth = Model(imaged);
    const Acquisition a = NominalCt(truth, Vec3(4, -3, 6));
    const std::vector<af::RodPoint> points = aftest::Sections(truth, a);
    for (const std::string& tried : af::EmbeddedFrameModelNames())
    {
      SCOPED_TRACE(imaged + " localised as " + tried);
      const af::FrameModel model = Model(tried);
      const af::FrameLocalizationParams p = ParamsWithStack(model, a);
      af::FrameLocalizationResult r;
      std::string error;
      const bool accepted = af::LocalizeFrame(points, model, p, r, error);
      if (tried == imaged)
      {
        ASSERT_TRUE(accepted) << error;
        EXPECT_LE(PoseError(truth, r.FrameFromScanner, a.ScannerFromFrame), 0.3);
        continue;
      }
      std::cout << imaged << " as " << tried << ": " << error << "\n";
      EXPECT_FALSE(accepted) << "RMS " << r.RmsResidual << " mm, pose off by "
                             << PoseError(truth, r.FrameFromScanner, a.ScannerFromFrame) << " mm";
      EXPECT_EQ(af::SuggestFrameModel(points, "CT", tried, p), imaged);
    }
  }
}

// The reported case: a Leksell G box, pitched 26 degrees and rolled 20 in the scanner, read as BRW.
// Oblique slices make the lateral plates' triples as long as BRW's; three of them fit a BRW reading
// to under 3 mm RMS, hundreds of millimetres from the truth, and only warnings said so.
TEST(FrameAcceptance, RefusesALeksellBoxThatFitsBrwToUnderThreeMillimetres)
{
  const af::FrameModel leksell = Model("LeksellG");
  const af::FrameModel brw = Model("BRW");
  Acquisition a = NominalCt(leksell, Vec3(26, 20, 0), 120);
  a.Noise = 0.2;
  const std::vector<af::RodPoint> points = aftest::Sections(leksell, a);
  const af::FrameLocalizationParams p = ParamsWithStack(brw, a);
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_FALSE(af::LocalizeFrame(points, brw, p, r, error));
  const double off = PoseError(leksell, r.FrameFromScanner, a.ScannerFromFrame);
  const double degrees = af::RotationAngleBetween(
    af::NearestRotation(r.FrameFromScanner), a.ScannerFromFrame.topLeftCorner<3, 3>().transpose());
  std::cout << "Leksell G read as BRW: " << r.RmsResidual << " mm RMS, " << off << " mm and "
            << degrees << " degrees from the truth; " << error << "\n";
  EXPECT_LT(r.RmsResidual, p.AssignmentTolerance)
    << "the case needs a wrong fit that the residual alone passes";
  EXPECT_GT(off, 100.0);
  EXPECT_NE(error.find("refused the fit of frame model \"BRW\""), std::string::npos) << error;
  EXPECT_NE(error.find("slices that cut it under this fit"), std::string::npos) << error;
  EXPECT_EQ(af::SuggestFrameModel(points, "CT", "BRW", p), "LeksellG");
  // The right model, on the same sections, is accepted.
  EXPECT_TRUE(af::LocalizeFrame(points, leksell, ParamsWithStack(leksell, a), r, error)) << error;
  EXPECT_LE(PoseError(leksell, r.FrameFromScanner, a.ScannerFromFrame), 0.5);
}

TEST(FrameAcceptance, RefusesAFitThatLeavesMoreThanARodDiameterSayingWhy)
{
  const af::FrameModel phantom = aftest::Phantom();
  Acquisition a;
  a.Noise = 0.1;
  const af::FrameLocalizationParams p = aftest::Params(phantom);
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(aftest::Sections(phantom, a), phantom, p, r, error)) << error;
  const std::vector<int> localizers = aftest::CtLocalizers(phantom);
  EXPECT_TRUE(af::CheckLocalization(phantom, localizers, p, r, error)) << error;
  // The same fit, had it left the diagonal sections a little more than a rod diameter off.
  af::FrameLocalizationResult loose = r;
  loose.RmsResidual = 3.1;
  EXPECT_FALSE(af::CheckLocalization(phantom, localizers, p, loose, error));
  EXPECT_NE(error.find("refused the fit of frame model \"AngioFusionPhantom\" (3.10 mm RMS"),
            std::string::npos)
    << error;
  EXPECT_NE(error.find("more than a rod diameter (3.0 mm)"), std::string::npos) << error;
  EXPECT_NE(error.find("Check that the frame model is the frame that was imaged"),
            std::string::npos)
    << error;
  // Or had it used fewer than half the sections it was given.
  af::FrameLocalizationResult sparse = r;
  sparse.SectionsUsed = static_cast<int>(r.Sections.size()) / 2 - 1;
  EXPECT_FALSE(af::CheckLocalization(phantom, localizers, p, sparse, error));
  EXPECT_NE(error.find("the fit explains only"), std::string::npos) << error;
  EXPECT_EQ(af::FrameModelPhrase("LeksellG"), "a Leksell G indicator box");
}

TEST(FrameAcceptance, RefusesALocalizerMissingFromTheSlicesThatCutIt)
{
  const af::FrameModel phantom = aftest::Phantom();
  Acquisition a;
  a.ScannerFromFrame = af::MakeRigid(af::RotationFromAnglesXYZ(Vec3(3, 2, -4)), Vec3(2, 1, -3));
  a.Noise = 0.05;
  a.Skip = { "Anterior" };
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_FALSE(af::LocalizeFrame(aftest::Sections(phantom, a), phantom, ParamsWithStack(phantom, a),
                                 r, error));
  EXPECT_NE(error.find("localizer \"Anterior\" is not found, although"), std::string::npos)
    << error;

  // Found in only a few of the slices that cut it.
  std::vector<af::RodPoint> points;
  a.Skip.clear();
  for (const af::RodPoint& q : aftest::Sections(phantom, a))
  {
    const Vec3 frame = af::TransformPoint(af::InvertRigid(a.ScannerFromFrame), q.Scanner);
    // The anterior plate's sections (frame y < -80) in slices 10-19 only.
    if (frame.y() > -80.0 || (q.Slice >= 10 && q.Slice < 20))
    {
      points.push_back(q);
    }
  }
  ASSERT_FALSE(af::LocalizeFrame(points, phantom, ParamsWithStack(phantom, a), r, error));
  EXPECT_NE(error.find("localizer \"Anterior\" is found in only 10 of the"), std::string::npos)
    << error;
  // Picked sections skip slices by design: their coverage is not a rule.
  af::FrameLocalizationParams picked = ParamsWithStack(phantom, a);
  picked.RequireEverySlice = false;
  EXPECT_TRUE(af::LocalizeFrame(points, phantom, picked, r, error)) << error;

  // A few slices missed are allowed.
  points.clear();
  for (const af::RodPoint& q : aftest::Sections(phantom, a))
  {
    if (q.Slice != 30 && q.Slice != 31)
    {
      points.push_back(q);
    }
  }
  EXPECT_TRUE(af::LocalizeFrame(points, phantom, ParamsWithStack(phantom, a), r, error)) << error;
}

TEST(FrameAcceptance, RefusesAFrameTurnedFarFromItsNominalOrientation)
{
  const af::FrameModel leksell = Model("LeksellG");
  // Turned 30 degrees about the table: accepted; 90 degrees: not what the model's axis words say.
  for (double turn : { 30.0, 90.0 })
  {
    SCOPED_TRACE(turn);
    const Acquisition a = NominalCt(leksell, Vec3(0, 0, turn));
    af::FrameLocalizationResult r;
    std::string error;
    const bool accepted = af::LocalizeFrame(aftest::Sections(leksell, a), leksell,
                                            ParamsWithStack(leksell, a), r, error);
    EXPECT_EQ(accepted, turn < af::NominalToleranceDegrees) << error;
    if (!accepted)
    {
      EXPECT_NE(error.find("degrees from the model's nominal orientation"), std::string::npos)
        << error;
    }
  }
}

TEST(FrameAcceptance, NeverUsesABlobBesideARodThatHasEnded)
{
  const af::FrameModel phantom = aftest::Phantom();
  for (double offset : { 7.6, 9.0, 11.0 })
  {
    SCOPED_TRACE(offset);
    // The frame tilted 12 degrees: the first rods end while the diagonals and second rods are
    // still cut, and a head rest lies beside each of them, on the line of the other two.
    Acquisition a;
    a.ScannerFromFrame = af::MakeRigid(af::RotationFromAnglesXYZ(Vec3(12, 0, 2)), Vec3(1, -2, 3));
    a.Origin = Vec3(0, 0, -90);
    a.Slices = 90;
    a.Noise = 0.1;
    a.BlobOffset = offset;
    const std::vector<af::RodPoint> points = aftest::Sections(phantom, a);
    af::FrameLocalizationResult r;
    std::string error;
    ASSERT_TRUE(af::LocalizeFrame(points, phantom, aftest::Params(phantom), r, error)) << error;
    int offRod = 0;
    double allRods = 0.0;
    int count = 0;
    for (const af::NSection& s : r.Sections)
    {
      const double gate = 0.5 * phantom.Localizers[s.Localizer].RodDiameter + 1.0;
      EXPECT_FALSE(s.Used && s.RodDistance > gate)
        << "slice " << s.Slice << ": " << s.RodDistance << " mm";
      offRod += s.OffRod ? 1 : 0;
      EXPECT_EQ(s.OffRod, !s.Used && s.RodDistance > gate);
      allRods += s.RodDistance * s.RodDistance;
      ++count;
    }
    std::cout << "blob " << offset << " mm from the rod: " << offRod
              << " sections off their rods; rod RMS " << r.RodRms << " mm ("
              << std::sqrt(allRods / count) << " mm if every assigned section were used)\n";
    EXPECT_GT(offRod, 0) << "the blobs were not taken as sections: the test shows nothing";
    EXPECT_EQ(r.OffRod, offRod);
    EXPECT_LE(r.RodRms, 0.2);
  }
}
} // namespace
