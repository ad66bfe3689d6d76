// Frame localisation from rod sections: exact recovery, noise, tilt, rotation, offsets, missing
// and spurious sections, motion between slices, and what fails with which message.
#include "SyntheticSections.h"
#include "afFrameLocalization.h"

#include <gtest/gtest.h>

#include <random>

namespace
{
using af::Mat3;
using af::Mat4;
using af::Vec3;

using aftest::Acquisition;
using aftest::CtLocalizers;
using aftest::NominalCt;
using aftest::Params;
using aftest::Phantom;
using aftest::Sections;

void ExpectPose(const Mat4& found, const Mat4& truth, double mm, double degrees)
{
  // Compare where the frame's corners of a 200 mm box land, and the rotation.
  double worst = 0.0;
  for (int c = 0; c < 8; ++c)
  {
    const Vec3 x((c & 1) ? 100 : -100, (c & 2) ? 100 : -100, (c & 4) ? 100 : -100);
    const Vec3 scanner = af::TransformPoint(af::InvertRigid(truth), x);
    worst = std::max(worst, (af::TransformPoint(found, scanner) - x).norm());
  }
  EXPECT_LE(worst, mm);
  EXPECT_LE(af::RotationAngleBetween(found.topLeftCorner<3, 3>(), truth.topLeftCorner<3, 3>()),
            degrees);
}

TEST(FrameLocalization, RecoversExactPoseFromNoiseFreeSections)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  a.ScannerFromFrame = af::MakeRigid(af::RotationFromAnglesXYZ(Vec3(2, -1.5, 3)), Vec3(1.5, -4, 6));
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, Params(model), r, error)) << error;
  ExpectPose(r.FrameFromScanner, af::InvertRigid(a.ScannerFromFrame), 1e-6, 1e-6);
  EXPECT_LE(r.RmsResidual, 1e-6);
  EXPECT_LE(r.RodRms, 1e-6);
  EXPECT_EQ(r.Outliers, 0);
  // The phantom's CT localizers are symmetric under a half turn about the frame's y axis; the
  // model's nominal orientation picks the right reading without a warning.
  EXPECT_TRUE(r.Ambiguous);
  EXPECT_TRUE(r.Warnings.empty()) << (r.Warnings.empty() ? "" : r.Warnings[0]);
  for (int l : CtLocalizers(model))
  {
    EXPECT_GT(r.SectionsPerLocalizer[l], 50) << model.Localizers[l].Name;
  }
  // Each slice cutting all three localizers has its own transform, equal to the global one.
  int withTransform = 0;
  for (const af::SliceLocalization& s : r.Slices)
  {
    if (s.HasTransform)
    {
      ++withTransform;
      EXPECT_LE(s.DeviationMm, 1e-6);
      EXPECT_LE(s.DeviationDegrees, 1e-6);
    }
  }
  EXPECT_GT(withTransform, 50);
}

TEST(FrameLocalization, StaysWithinBoundsForTiltRotationOffsetAndNoise)
{
  const af::FrameModel model = Phantom();
  struct Case
  {
    const char* Name;
    Vec3 Angles;
    Vec3 Offset;
    double TiltDegrees;
    double Spacing;
  };
  const Case cases[] = {
    { "untilted", Vec3(0, 0, 0), Vec3(0, 0, 0), 0.0, 2.0 },
    { "gantry tilt 20", Vec3(1, 2, -3), Vec3(3, -2, 1), 20.0, 2.0 },
    { "frame rotated 20 about z", Vec3(0, 0, 20), Vec3(0, 0, 0), 0.0, 2.0 },
    { "frame rotated 20 about x", Vec3(20, 0, 0), Vec3(0, 0, 0), 0.0, 2.0 },
    { "3 mm slices", Vec3(2, -1.5, 3), Vec3(0, 0, 0), 0.0, 3.0 },
    { "large offset", Vec3(2, -1.5, 3), Vec3(1.0e5, -2.0e5, 3.0e5), 0.0, 2.0 },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    Acquisition a;
    a.ScannerFromFrame = af::MakeRigid(af::RotationFromAnglesXYZ(c.Angles), c.Offset);
    a.Normal = af::RotationAboutAxis(Vec3(1, 0, 0), c.TiltDegrees) * Vec3(0, 0, 1);
    a.Origin = c.Offset - 70.0 * a.Normal;
    a.Spacing = c.Spacing;
    a.Slices = static_cast<int>(140 / c.Spacing);
    a.Noise = 0.1;
    af::FrameLocalizationResult r;
    std::string error;
    ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, Params(model, c.Spacing), r, error))
      << error;
    // 0.1 mm section noise: each diagonal point carries about 0.3 mm, averaged over the slices.
    ExpectPose(r.FrameFromScanner, af::InvertRigid(a.ScannerFromFrame), 0.2, 0.1);
    EXPECT_LE(r.RmsResidual, 0.45);
    EXPECT_TRUE(r.Warnings.empty()) << (r.Warnings.empty() ? "" : r.Warnings[0]);
  }
}

TEST(FrameLocalization, LocalizesTheShippedLeksellAndBrwFrames)
{
  for (const char* name : { "LeksellG", "BRW" })
  {
    SCOPED_TRACE(name);
    af::FrameModel model;
    std::string error;
    ASSERT_TRUE(af::GetEmbeddedFrameModel(name, model, error)) << error;
    // The frame centre near the scanner origin, turned a few degrees from its nominal pose.
    const Acquisition a = NominalCt(model, Vec3(4, -3, 6));
    af::FrameLocalizationResult result;
    ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, Params(model), result, error))
      << error;
    ExpectPose(result.FrameFromScanner, af::InvertRigid(a.ScannerFromFrame), 0.2, 0.1);
    EXPECT_TRUE(result.Warnings.empty()) << (result.Warnings.empty() ? "" : result.Warnings[0]);
    for (std::size_t l = 0; l < model.Localizers.size(); ++l)
    {
      EXPECT_GT(result.SectionsPerLocalizer[l], 40) << model.Localizers[l].Name;
    }
  }
}

TEST(FrameLocalization, RejectsADisplacedSectionAsOutlier)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  a.Noise = 0.05;
  std::vector<af::RodPoint> points = Sections(model, a);
  // Move one diagonal section (the middle point of the 31st triple) by 3 mm along its line.
  const std::size_t middle = 3 * 30 + 1;
  const Vec3 along = (points[middle + 1].Scanner - points[middle - 1].Scanner).normalized();
  points[middle].Scanner += 3.0 * along;
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(points, model, Params(model), r, error)) << error;
  EXPECT_GE(r.Outliers, 1);
  bool flagged = false;
  for (const af::NSection& s : r.Sections)
  {
    if (s.Points[1] == static_cast<int>(middle))
    {
      flagged = !s.Used && s.Residual > 2.0;
    }
  }
  EXPECT_TRUE(flagged);
  ExpectPose(r.FrameFromScanner, af::InvertRigid(a.ScannerFromFrame), 0.1, 0.05);
}

TEST(FrameLocalization, IgnoresSpuriousSections)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  a.Noise = 0.05;
  std::vector<af::RodPoint> points = Sections(model, a);
  // Vessel-like blobs inside the head, four per slice.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(-70.0, 70.0);
  for (int k = 0; k < a.Slices; ++k)
  {
    for (int i = 0; i < 4; ++i)
    {
      points.push_back({ k, Vec3(inside(rng), inside(rng), a.Origin.z() + k * a.Spacing) });
    }
  }
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(points, model, Params(model), r, error)) << error;
  ExpectPose(r.FrameFromScanner, af::InvertRigid(a.ScannerFromFrame), 0.1, 0.05);
}

TEST(FrameLocalization, LocalizesFromTwoLocalizersAndNamesTheMissingOne)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  a.ScannerFromFrame = af::MakeRigid(af::RotationFromAnglesXYZ(Vec3(3, 2, -4)), Vec3(2, 1, -3));
  a.Noise = 0.05;
  a.Skip = { "Anterior" };
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, Params(model), r, error)) << error;
  // Left and right alone fit the frame turned half a turn about y or z as well; the nominal
  // orientation decides.
  EXPECT_TRUE(r.Ambiguous);
  EXPECT_EQ(r.Warnings.size(), 1u);
  ExpectPose(r.FrameFromScanner, af::InvertRigid(a.ScannerFromFrame), 0.1, 0.05);
  bool named = false;
  for (const std::string& w : r.Warnings)
  {
    named = named || w.find("\"Anterior\" was not found") != std::string::npos;
  }
  EXPECT_TRUE(named);
  for (const af::SliceLocalization& s : r.Slices)
  {
    EXPECT_FALSE(s.HasTransform) << "slice " << s.Slice << " has only two sections";
  }
}

TEST(FrameLocalization, ShowsMotionBetweenSlicesInThePerSliceTransforms)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  std::vector<af::RodPoint> points = Sections(model, a);
  // The head (and frame) moves 1.5 mm to the left after slice 40.
  for (af::RodPoint& p : points)
  {
    if (p.Slice > 40)
    {
      p.Scanner.x() += 1.5;
    }
  }
  af::FrameLocalizationParams params = Params(model);
  params.RejectOutliers = false;
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(points, model, params, r, error)) << error;
  double before = 0.0, after = 0.0;
  for (const af::SliceLocalization& s : r.Slices)
  {
    if (s.HasTransform && s.Slice <= 40)
    {
      before = std::max(before, s.DeviationMm);
    }
    if (s.HasTransform && s.Slice > 40)
    {
      after = std::max(after, s.DeviationMm);
    }
  }
  EXPECT_GT(before, 0.4);
  EXPECT_GT(after, 0.4);
  EXPECT_GT(r.RmsResidual, 0.5);
}

TEST(FrameLocalization, FailsWithAMessageNamingWhatIsMissing)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  af::FrameLocalizationResult r;
  std::string error;

  EXPECT_FALSE(af::LocalizeFrame({}, model, Params(model), r, error));
  EXPECT_NE(error.find("no rod sections"), std::string::npos) << error;

  a.Skip = { "Anterior", "Left" };
  EXPECT_FALSE(af::LocalizeFrame(Sections(model, a), model, Params(model), r, error));
  EXPECT_NE(error.find("only one N-localizer"), std::string::npos) << error;

  // A frame 30% larger than the one imaged: no collinear triple is spaced like its localizers.
  af::FrameModel large = model;
  for (af::FrameLocalizer& l : large.Localizers)
  {
    for (af::FrameRod& rod : l.Rods)
    {
      rod.Start *= 1.3;
      rod.End *= 1.3;
    }
  }
  a.Skip.clear();
  EXPECT_FALSE(af::LocalizeFrame(Sections(model, a), large, Params(large), r, error));
  EXPECT_NE(error.find("check the frame model"), std::string::npos) << error;

  // The right spacing but the wrong heights: the triples are found, the model does not fit them.
  af::FrameModel tall = model;
  for (af::FrameLocalizer& l : tall.Localizers)
  {
    for (af::FrameRod& rod : l.Rods)
    {
      rod.Start.z() *= 1.5;
      rod.End.z() *= 1.5;
    }
  }
  EXPECT_FALSE(af::LocalizeFrame(Sections(model, a), tall, Params(tall), r, error));
  EXPECT_NE(error.find("do not fit frame model"), std::string::npos) << error;

  std::vector<af::RodPoint> bad = Sections(model, a);
  bad[5].Scanner.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(af::LocalizeFrame(bad, model, Params(model), r, error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
}

TEST(FrameLocalization, FitsSimilarityAndAffineWhenAsked)
{
  const af::FrameModel model = Phantom();
  Acquisition a;
  // A scanner whose pixel size is 2% off: the similarity model takes it up as scale.
  a.ScannerFromFrame = af::MakeRigid(af::RotationFromAnglesXYZ(Vec3(0, 0, 5)), Vec3(2, 3, 4));
  a.ScannerFromFrame.topLeftCorner<3, 3>() *= 1.02;
  af::FrameLocalizationParams p = Params(model);
  p.Model = af::TransformModel::Similarity;
  af::FrameLocalizationResult r;
  std::string error;
  ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, p, r, error)) << error;
  EXPECT_NEAR(r.Scale, 1.0 / 1.02, 1e-6);
  EXPECT_LE(r.RmsResidual, 1e-6);
  p.Model = af::TransformModel::Affine;
  ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, p, r, error)) << error;
  EXPECT_LE((r.FrameFromScanner * a.ScannerFromFrame - Mat4::Identity()).norm(), 1e-6);
  p.Model = af::TransformModel::Rigid;
  ASSERT_TRUE(af::LocalizeFrame(Sections(model, a), model, p, r, error)) << error;
  EXPECT_GT(r.RmsResidual, 0.5);
}

TEST(FrameLocalization, ReadsTheNominalOrientationFromTheAxisWords)
{
  af::FrameModel model = Phantom();
  Mat3 nominal;
  ASSERT_TRUE(af::NominalFrameFromPatient(model, nominal));
  EXPECT_LE((nominal - Mat3::Identity()).norm(), 1e-12);
  model.AxisX = "from the patient's right to left";
  model.AxisY = "anterior";
  model.AxisZ = "inferior";
  ASSERT_TRUE(af::NominalFrameFromPatient(model, nominal));
  EXPECT_LE((nominal - Vec3(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-12);
  model.AxisZ = "up";
  EXPECT_FALSE(af::NominalFrameFromPatient(model, nominal));
}
} // namespace
