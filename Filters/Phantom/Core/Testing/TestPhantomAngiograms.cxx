#include "afPhantomAngiograms.h"

#include "PhantomTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>

namespace af
{
using testing::PhantomFrame;

namespace
{
struct Images
{
  std::vector<float> Unsubtracted, Subtracted, Markers;
};

Images Render(const PhantomScene& scene, const AngiogramView& view, const AngiographyParams& p,
              int chunks)
{
  const std::size_t n = static_cast<std::size_t>(view.Width) * view.Height;
  Images images{ std::vector<float>(n), std::vector<float>(n), std::vector<float>(n) };
  for (int c = 0; c < chunks; ++c)
  {
    RenderAngiogramRows(scene, view, p, 0, c * view.Height / chunks, (c + 1) * view.Height / chunks,
                        images.Unsubtracted.data(), images.Subtracted.data(),
                        images.Markers.data());
  }
  return images;
}
} // namespace

TEST(PhantomAngiograms, ViewsFollowTheProjectionConvention)
{
  const AngiographyParams p;
  const auto views = MakeStereoViews(p);
  ASSERT_EQ(views.size(), 4u);
  for (const AngiogramView& view : views)
  {
    EXPECT_NEAR(view.P.row(2).head<3>().norm(), 1.0, 1e-12);
    EXPECT_GT(view.P.leftCols<3>().determinant(), 0.0);
    CameraDecomposition d;
    ASSERT_TRUE(DecomposeProjection(view.P, d));
    EXPECT_NEAR(d.Fu, p.SourceToDetector / p.PixelSpacing, 1e-9);
    EXPECT_NEAR(d.Fv, p.SourceToDetector / p.PixelSpacing, 1e-9);
    EXPECT_NEAR(d.Skew, 0.0, 1e-9);
    EXPECT_NEAR(d.U0, 0.5 * (p.ImageDimensions[0] - 1), 1e-9);
    EXPECT_NEAR(d.V0, 0.5 * (p.ImageDimensions[1] - 1), 1e-9);
    EXPECT_LT((d.Source - view.Source).norm(), 1e-9);
    // The isocentre is SourceToIsocenter in front of the source and projects to the centre.
    EXPECT_NEAR(ProjectiveDepth(view.P, p.Isocenter), p.SourceToIsocenter, 1e-9);
    EXPECT_LT((Project(view.P, p.Isocenter) - Vec2(d.U0, d.V0)).norm(), 1e-9);
    // Superior projects above (smaller v than) inferior.
    EXPECT_LT(Project(view.P, Vec3(0, 0, 50)).y(), Project(view.P, Vec3(0, 0, -50)).y());
  }
  // Each stereo pair is StereoAngle apart, about the vertical axis.
  for (int pair = 0; pair < 2; ++pair)
  {
    const Vec3 a = (views[2 * pair].Source - p.Isocenter).normalized();
    const Vec3 b = (views[2 * pair + 1].Source - p.Isocenter).normalized();
    EXPECT_NEAR(Degrees(std::acos(a.dot(b))), p.StereoAngle, 1e-9);
    EXPECT_NEAR(a.z(), 0.0, 1e-12);
  }
}

TEST(PhantomAngiograms, PixelValueIsTheLineIntegralAlongItsRay)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  AngiographyParams p;
  p.ImageDimensions = { 64, 48 };
  p.PixelSpacing = 3.2;
  p.DetectorSubsamples = 1;
  const AngiogramView view = MakeStereoViews(p)[1];
  const Images images = Render(scene, view, p, 1);
  for (int v = 0; v < view.Height; v += 7)
  {
    for (int u = 0; u < view.Width; u += 5)
    {
      // Back-project the pixel centre onto the detector plane and integrate independently.
      const Vec3 detectorPoint = view.Source +
        view.R.transpose() * (view.SourceToDetector * view.K.inverse() * Vec3(u, v, 1));
      const Vec3 d = (detectorPoint - view.Source).normalized();
      const LineIntegrals li =
        scene.Integrate(view.Source, d, 0.0, (detectorPoint - view.Source).norm());
      EXPECT_NEAR(images.Unsubtracted[u + view.Width * v], li.Anatomy + li.Markers, 1e-5);
      EXPECT_NEAR(images.Subtracted[u + view.Width * v], li.Contrast, 1e-6);
    }
  }
}

TEST(PhantomAngiograms, PelletCentroidsLieAtTheirProjections)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  const AngiographyParams p;
  const auto views = MakeStereoViews(p);
  for (int which : { 0, 3 })
  {
    const AngiogramView& view = views[which];
    const Images images = Render(scene, view, p, 1);
    int visible = 0;
    for (const FramePellet& pellet : scene.GetFrameModel().Pellets)
    {
      const Vec2 x = Project(view.P, pellet.Position);
      const int r = 12;
      if (x.x() < r || x.y() < r || x.x() > view.Width - 1 - r || x.y() > view.Height - 1 - r)
      {
        continue;
      }
      ++visible;
      double s = 0, su = 0, sv = 0;
      for (int v = static_cast<int>(x.y()) - r; v <= static_cast<int>(x.y()) + r; ++v)
      {
        for (int u = static_cast<int>(x.x()) - r; u <= static_cast<int>(x.x()) + r; ++u)
        {
          const double w = images.Markers[u + view.Width * v];
          s += w;
          su += w * u;
          sv += w * v;
        }
      }
      ASSERT_GT(s, 0);
      EXPECT_LT((Vec2(su / s, sv / s) - x).norm(), 0.05) << view.Name << " " << pellet.Label;
    }
    EXPECT_EQ(visible, 8) << view.Name;
  }
}

TEST(PhantomAngiograms, SubtractedImageShowsOnlyTheVessels)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  AngiographyParams p;
  p.ImageDimensions = { 128, 128 };
  p.PixelSpacing = 1.6;
  const AngiogramView view = MakeStereoViews(p)[0];
  const Images images = Render(scene, view, p, 1);
  int vessel = 0;
  for (std::size_t n = 0; n < images.Subtracted.size(); ++n)
  {
    EXPECT_GE(images.Subtracted[n], 0.0f);
    vessel += images.Subtracted[n] > 0.0f;
    EXPECT_GE(images.Unsubtracted[n] + 1e-6f, images.Subtracted[n]);
  }
  EXPECT_GT(vessel, 200);
  EXPECT_LT(vessel, 128 * 128 / 2);
}

TEST(PhantomAngiograms, RenderingDoesNotDependOnRowSplitsAndNoiseIsSeeded)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  AngiographyParams p;
  p.ImageDimensions = { 96, 80 };
  p.PixelSpacing = 2.0;
  p.NoiseStandardDeviation = 0.01;
  const AngiogramView view = MakeStereoViews(p)[2];
  const Images a = Render(scene, view, p, 1);
  const Images b = Render(scene, view, p, 7);
  EXPECT_EQ(a.Unsubtracted, b.Unsubtracted);
  EXPECT_EQ(a.Subtracted, b.Subtracted);
  p.Seed = 2;
  EXPECT_NE(Render(scene, view, p, 1).Unsubtracted, a.Unsubtracted);
}

TEST(PhantomAngiograms, RejectsGeometryThatPutsTheSourceOrDetectorInsideTheHead)
{
  const PhantomScene scene(PhantomFrame(), Modality::CT);
  const auto message = [&](auto change)
  {
    AngiographyParams p;
    change(p);
    return ValidateAngiography(p, scene);
  };
  EXPECT_EQ(message([](AngiographyParams&) {}), "");
  EXPECT_NE(
    message([](AngiographyParams& p) { p.ImageDimensions[0] = 0; }).find("AngiogramDimensions"),
    std::string::npos);
  EXPECT_NE(message([](AngiographyParams& p) { p.PixelSpacing = 0; }).find("DetectorPixelSpacing"),
            std::string::npos);
  EXPECT_NE(
    message([](AngiographyParams& p) { p.SourceToIsocenter = 100; }).find("SourceToIsocenter"),
    std::string::npos);
  EXPECT_NE(
    message([](AngiographyParams& p) { p.SourceToDetector = 800; }).find("SourceToDetector"),
    std::string::npos);
  EXPECT_NE(message([](AngiographyParams& p) { p.StereoAngle = -1; }).find("StereoAngle"),
            std::string::npos);
  EXPECT_NE(
    message([](AngiographyParams& p) { p.DetectorSubsamples = 9; }).find("DetectorSubsamples"),
    std::string::npos);
}
} // namespace af
