// What a localisation says of each rod section and in sum, checked on a hand-made result whose
// sections sit at known distances from a frame model's rods.
#include "afLocalizationReport.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using af::Mat4;
using af::Vec3;

/// One N-localizer in the plane x = 0: parallel rods along z at y = 0 and y = 100, 4 mm thick.
af::FrameModel Model()
{
  af::FrameModel model;
  model.Name = "Test";
  model.Localizers.resize(1);
  af::FrameLocalizer& l = model.Localizers[0];
  l.Name = "Right";
  l.RodDiameter = 4.0;
  l.Rods[0].Start = Vec3(0, 0, 0);
  l.Rods[0].End = Vec3(0, 0, 100);
  l.Rods[2].Start = Vec3(0, 100, 0);
  l.Rods[2].End = Vec3(0, 100, 100);
  l.Rods[1].Start = l.Rods[0].Start;
  l.Rods[1].End = l.Rods[2].End;
  return model;
}

/// frameFromScanner is a shift by (0, 0, -10): scanner z = 10 + frame z.
struct Scene
{
  af::FrameModel Model = ::Model();
  std::vector<af::RodPoint> Points;
  af::FrameLocalizationResult Result;

  Scene()
  {
    Result.FrameFromScanner = Mat4::Identity();
    Result.FrameFromScanner(2, 3) = -10.0;
    // Slice 0: a used section, its first rod's section 0.3 mm off the rod (in x, 0.4 in y).
    AddSection(0, { Vec3(0.3, 0.4, 40), Vec3(0, 30, 40), Vec3(0, 100, 40) }, true, false, false);
    // Slice 1: a section off its rod: its second rod's section 5 mm from the rod.
    AddSection(1, { Vec3(0, 0, 60), Vec3(0, 50, 60), Vec3(0, 95, 60) }, false, true, false);
    // Slice 2: an outlier, and a blob assigned to nothing.
    AddSection(2, { Vec3(0, 0, 70), Vec3(0, 61, 70), Vec3(0, 100, 70) }, false, false, true);
    Points.push_back({ 2, Vec3(20, 20, 70) });
    Result.PointLocalizer.push_back(-1);
    Result.PointRod.push_back(-1);
    af::SliceLocalization s;
    for (int k : { 0, 1, 2 })
    {
      s.Slice = k;
      Result.Slices.push_back(s);
    }
  }

  void AddSection(int slice, const std::array<Vec3, 3>& scanner, bool used, bool offRod,
                  bool outlier)
  {
    af::NSection s;
    s.Slice = slice;
    s.Localizer = 0;
    for (int r = 0; r < 3; ++r)
    {
      s.Points[r] = static_cast<int>(Points.size());
      Points.push_back({ slice, scanner[r] });
      Result.PointLocalizer.push_back(0);
      Result.PointRod.push_back(r);
    }
    s.Scanner = scanner[1];
    s.Frame = Vec3(0, scanner[1].y() + 0.25, scanner[1].z() - 10.0);
    s.Residual = 0.25;
    s.RodDistance = offRod ? 5.0 : 0.5;
    s.Used = used;
    s.OffRod = offRod;
    s.Outlier = outlier;
    Result.Sections.push_back(s);
  }
};
} // namespace

TEST(LocalizationSectionReport, ADiagonalSectionIsReportedAgainstItsNLocalizerPoint)
{
  const Scene scene;
  const auto reports = af::ReportSections(scene.Points, scene.Model, scene.Result, 1.0);
  ASSERT_EQ(reports.size(), scene.Points.size());
  const af::SectionReport& diagonal = reports[1];
  EXPECT_EQ(diagonal.Localizer, 0);
  EXPECT_EQ(diagonal.Rod, 1);
  EXPECT_TRUE(diagonal.Used);
  EXPECT_EQ(diagonal.Excluded, "");
  EXPECT_TRUE(diagonal.Frame.isApprox(Vec3(0, 30, 30)));
  EXPECT_TRUE(diagonal.Model.isApprox(Vec3(0, 30.25, 30)));
  EXPECT_DOUBLE_EQ(diagonal.Residual, 0.25);
}

TEST(LocalizationSectionReport, AParallelRodSectionIsReportedAgainstTheNearestPointOfItsRod)
{
  const Scene scene;
  const auto reports = af::ReportSections(scene.Points, scene.Model, scene.Result, 1.0);
  // (0.3, 0.4) from the rod along z through the origin: 0.5 mm, nearest point (0, 0, 30).
  EXPECT_NEAR(reports[0].Residual, 0.5, 1e-12);
  EXPECT_TRUE(reports[0].Model.isApprox(Vec3(0, 0, 30)));
  EXPECT_TRUE(reports[0].Frame.isApprox(Vec3(0.3, 0.4, 30)));
  EXPECT_NEAR(reports[5].Residual, 5.0, 1e-12);
  EXPECT_TRUE(reports[5].Model.isApprox(Vec3(0, 100, 50)));
}

TEST(LocalizationSectionReport, EachLeftOutSectionSaysWhy)
{
  const Scene scene;
  const auto reports = af::ReportSections(scene.Points, scene.Model, scene.Result, 1.0);
  for (int p : { 3, 4, 5 })
  {
    EXPECT_FALSE(reports[p].Used);
    // The gate: the 2 mm radius plus the 1 mm tolerance.
    EXPECT_EQ(reports[p].Excluded, "off its rod: a parallel-rod section 5.00 mm from its rod, more "
                                   "than 3.00 mm (radius + collinearity tolerance)");
  }
  EXPECT_EQ(reports[7].Excluded, "outlier: diagonal residual 0.25 mm");
  const af::SectionReport& blob = reports[9];
  EXPECT_EQ(blob.Localizer, -1);
  EXPECT_EQ(blob.Rod, -1);
  EXPECT_FALSE(blob.Used);
  EXPECT_EQ(blob.Excluded, "not assigned to a localizer");
  EXPECT_TRUE(std::isnan(blob.Residual));
  EXPECT_TRUE(std::isnan(blob.Model.x()));
  EXPECT_TRUE(blob.Frame.isApprox(Vec3(20, 20, 60)));
}

TEST(LocalizationSliceReport, CountsTheSectionsLeftOffTheirRodsInEachSliceRow)
{
  const Scene scene;
  EXPECT_EQ(af::OffRodPerSlice(scene.Result), (std::vector<int>{ 0, 1, 0 }));
}

TEST(LocalizationSummary, NamesTheFrameTheSourceTheCountsAndTheScaleOnlyWhenNotRigid)
{
  Scene scene;
  scene.Result.SectionsUsed = 1;
  scene.Result.SlicesUsed = 1;
  scene.Result.Outliers = 1;
  scene.Result.OffRod = 1;
  scene.Result.SectionsPerLocalizer = { 3 };
  scene.Result.ExpectedPerLocalizer = { 4 };
  scene.Result.RmsResidual = 0.25;
  scene.Result.MaxResidual = 0.25;
  scene.Result.Scale = 1.01;
  scene.Result.Warnings = { "something to check" };
  const std::string found = af::LocalizationSummary(scene.Model, "CT", { false, 250.0, "Otsu" },
                                                    { 0 }, scene.Result, true);
  EXPECT_NE(found.find("Frame \"Test\", CT, threshold 250.000000 (Otsu)\n"), std::string::npos)
    << found;
  EXPECT_NE(found.find("1 N sections used in 1 slices (1 outliers, 1 off their rods): Right 3/4"),
            std::string::npos)
    << found;
  EXPECT_NE(found.find("residual RMS 0.250 mm (max 0.250)"), std::string::npos) << found;
  EXPECT_EQ(found.find("scale"), std::string::npos) << found;
  EXPECT_NE(found.find("\nwarning: something to check"), std::string::npos) << found;
  const std::string picked = af::LocalizationSummary(scene.Model, "MR", { true, 0.0, "" }, { 0 },
                                                     scene.Result, false);
  EXPECT_NE(picked.find("MR, picked sections\n"), std::string::npos) << picked;
  EXPECT_NE(picked.find(", scale 1.010"), std::string::npos) << picked;
}
