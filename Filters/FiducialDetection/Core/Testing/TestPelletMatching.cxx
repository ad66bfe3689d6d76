// Pellet matching and the whole detection: labels of exact and noisy projections, extra blobs, a
// missing pellet, mirrored and rotated images (the DLT residual decides for an asymmetric frame,
// the prior among the symmetric phantom's equal labellings), rendered angiograms, bad input
// (non-finite blobs and pellets included).
#include "SyntheticAngiogram.h"
#include "afFiducialDetection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

namespace
{
af::FrameModel Phantom()
{
  af::FrameModel model;
  std::string error;
  EXPECT_TRUE(af::GetEmbeddedFrameModel("AngioFusionPhantom", model, error)) << error;
  return model;
}

af::Mat3 FromPatient(const af::FrameModel& model)
{
  af::Mat3 m;
  EXPECT_TRUE(af::NominalFrameFromPatient(model, m));
  return m;
}

/// The phantom's PA pellets with PA-A1 moved 15 mm and PA-P3 8 mm: no symmetry left.
std::vector<af::FramePellet> AsymmetricPA(const af::FrameModel& model)
{
  std::vector<af::FramePellet> pellets = af::PelletsOfView(model, "PA");
  for (af::FramePellet& p : pellets)
  {
    if (p.Label == "PA-A1")
    {
      p.Position += af::Vec3(0, 0, 15);
    }
    if (p.Label == "PA-P3")
    {
      p.Position += af::Vec3(-8, 0, 0);
    }
  }
  return pellets;
}

std::vector<af::Vec2> Projections(const af::Mat34& P, const std::vector<af::FramePellet>& pellets)
{
  std::vector<af::Vec2> x;
  for (const af::FramePellet& p : pellets)
  {
    x.push_back(af::Project(P, p.Position));
  }
  return x;
}

/// Every matched blob carries its own pellet's label (blob i was made from pellet truth[i]).
void ExpectLabels(const af::PelletMatchingResult& r, const std::vector<int>& truth,
                  const char* what)
{
  for (std::size_t b = 0; b < truth.size(); ++b)
  {
    EXPECT_EQ(r.PelletOfBlob[b], truth[b]) << what << ": blob " << b;
  }
}

/// A 3x3 pixel map x' = A x (homogeneous) applied to P and to points.
af::Vec2 Apply(const af::Mat3& A, const af::Vec2& x)
{
  const af::Vec3 y = A * af::Vec3(x.x(), x.y(), 1.0);
  return y.head<2>() / y.z();
}
} // namespace

TEST(FiducialMatching, LabelsThePhantomsPAAndLATProjectionsWithTheViewConvention)
{
  const af::FrameModel model = Phantom();
  for (const char* view : { "PA", "LAT" })
  {
    for (double eye : { -3.5, 3.5 })
    {
      const std::vector<af::FramePellet> pellets = af::PelletsOfView(model, view);
      const af::Mat34 P =
        std::string(view) == "PA" ? aftest::PACamera(eye) : aftest::LATCamera(eye);
      af::PelletMatchingParams p;
      p.Prior = af::ViewConventionPrior(view, FromPatient(model));
      af::PelletMatchingResult r;
      std::string error;
      ASSERT_TRUE(af::MatchPellets(Projections(P, pellets), pellets, p, r, error)) << error;
      std::vector<int> truth(pellets.size());
      std::iota(truth.begin(), truth.end(), 0);
      ExpectLabels(r, truth, view);
      EXPECT_EQ(r.Matched, 8);
      EXPECT_LT(r.RmsResidual, 1e-6);
      EXPECT_FALSE(r.Mirrored);
      // Two aligned squares: the 16 rigid symmetries of the pellets fit alike.
      EXPECT_EQ(r.EquallyGood, 16);
      EXPECT_TRUE(r.PriorDecided);
    }
  }
}

TEST(FiducialMatching, IgnoresExtraBlobsAndToleratesAnyOneMissingPellet)
{
  const af::FrameModel model = Phantom();
  const std::vector<af::FramePellet> pellets = af::PelletsOfView(model, "PA");
  const af::Mat34 P = aftest::PACamera(-3.5);
  const std::vector<af::Vec2> exact = Projections(P, pellets);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> anywhere(20.0, 490.0);
  for (int missing = -1; missing < 8; ++missing)
  {
    std::vector<af::Vec2> blobs;
    std::vector<int> truth;
    for (int i = 0; i < 8; ++i)
    {
      if (i != missing)
      {
        blobs.push_back(exact[i] + af::Vec2(noise(rng), noise(rng)));
        truth.push_back(i);
      }
    }
    // Extra blobs (vessel crossings, other metal), some inside the quadrilaterals.
    for (int k = 0; k < 6; ++k)
    {
      blobs.push_back(af::Vec2(anywhere(rng), anywhere(rng)));
      truth.push_back(-1);
    }
    std::shuffle(blobs.begin(), blobs.end(), std::mt19937(missing + 10));
    std::shuffle(truth.begin(), truth.end(), std::mt19937(missing + 10));
    af::PelletMatchingParams p;
    p.Prior = af::ViewConventionPrior("PA", FromPatient(model));
    af::PelletMatchingResult r;
    std::string error;
    ASSERT_TRUE(af::MatchPellets(blobs, pellets, p, r, error))
      << "missing " << missing << ": " << error;
    ExpectLabels(r, truth, "extra blobs and one missing pellet");
    EXPECT_EQ(r.Matched, missing < 0 ? 8 : 7);
    EXPECT_LT(r.RmsResidual, 0.3);
    if (missing >= 0)
    {
      EXPECT_EQ(r.BlobOfPellet[missing], -1);
      // The missing pellet's predicted position is where it should have been.
      EXPECT_LT((r.Reprojected[missing] - exact[missing]).norm(), 1.0);
    }
  }
}

TEST(FiducialMatching, MirroredAndRotatedImagesOfAnAsymmetricFrameAreLabelledByTheResidual)
{
  const af::FrameModel model = Phantom();
  const std::vector<af::FramePellet> pellets = AsymmetricPA(model);
  const af::Mat34 P = aftest::PACamera(3.5);
  af::Mat3 mirror, quarter, half;
  mirror << -1, 0, 511, 0, 1, 0, 0, 0, 1;
  quarter << 0, -1, 511, 1, 0, 0, 0, 0, 1;
  half << -1, 0, 511, 0, -1, 511, 0, 0, 1;
  const std::pair<const char*, af::Mat3> cases[] = { { "mirrored", mirror },
                                                     { "turned 90 degrees", quarter },
                                                     { "turned 180 degrees", half },
                                                     { "mirrored and turned", quarter * mirror } };
  for (const auto& c : cases)
  {
    std::vector<af::Vec2> blobs;
    for (const af::Vec2& x : Projections(P, pellets))
    {
      blobs.push_back(Apply(c.second, x));
    }
    af::PelletMatchingParams p;
    // The prior expects an upright, unmirrored image: it is wrong here, and must not matter.
    p.Prior = af::ViewConventionPrior("PA", FromPatient(model));
    af::PelletMatchingResult r;
    std::string error;
    ASSERT_TRUE(af::MatchPellets(blobs, pellets, p, r, error)) << c.first << ": " << error;
    std::vector<int> truth(8);
    std::iota(truth.begin(), truth.end(), 0);
    ExpectLabels(r, truth, c.first);
    EXPECT_EQ(r.EquallyGood, 1) << c.first;
    EXPECT_LT(r.RmsResidual, 1e-6) << c.first;
    EXPECT_EQ(r.Mirrored, c.second.determinant() < 0) << c.first;
  }
}

TEST(FiducialMatching, AnInputCameraAsPriorLabelsAMirroredImageOfTheSymmetricPhantom)
{
  const af::FrameModel model = Phantom();
  const std::vector<af::FramePellet> pellets = af::PelletsOfView(model, "PA");
  af::Mat3 mirror;
  mirror << -1, 0, 511, 0, 1, 0, 0, 0, 1;
  const af::Mat34 P = mirror * aftest::PACamera(-3.5);
  af::Vec3 centre = af::Vec3::Zero();
  for (const af::FramePellet& pellet : pellets)
  {
    centre += pellet.Position / 8.0;
  }
  af::PelletMatchingParams p;
  p.Prior = af::OrientationOf(P, centre);
  ASSERT_TRUE(p.Prior.Valid);
  af::PelletMatchingResult r;
  std::string error;
  ASSERT_TRUE(af::MatchPellets(Projections(P, pellets), pellets, p, r, error)) << error;
  std::vector<int> truth(8);
  std::iota(truth.begin(), truth.end(), 0);
  ExpectLabels(r, truth, "mirrored phantom with its mirrored camera as prior");
  EXPECT_TRUE(r.Mirrored);
  EXPECT_EQ(r.EquallyGood, 16);

  // With the view convention the mirror image of the labelling fits as well and is upright.
  p.Prior = af::ViewConventionPrior("PA", FromPatient(model));
  ASSERT_TRUE(af::MatchPellets(Projections(P, pellets), pellets, p, r, error)) << error;
  EXPECT_FALSE(r.Mirrored);
  EXPECT_EQ(pellets[r.PelletOfBlob[0]].Label, "PA-A2") << "PA-A1 mirrored across x is PA-A2";
}

TEST(FiducialMatching, FailsWithAMessageWhenThePelletsCannotFixACamera)
{
  const af::FrameModel model = Phantom();
  std::vector<af::FramePellet> pellets = af::PelletsOfView(model, "PA");
  const af::Mat34 P = aftest::PACamera(0.0);
  af::PelletMatchingParams p;
  af::PelletMatchingResult r;
  std::string error;
  std::vector<af::Vec2> blobs = Projections(P, pellets);
  EXPECT_FALSE(af::MatchPellets({ blobs.begin(), blobs.begin() + 5 }, pellets, p, r, error));
  EXPECT_NE(error.find("only 5 blobs"), std::string::npos) << error;
  // Two pellets missing from one plate and one from the other: no plate has its 4 corners.
  std::vector<af::Vec2> three = { blobs[0], blobs[1], blobs[4], blobs[5], blobs[6], blobs[7] };
  three.erase(three.begin() + 5);
  three.push_back(af::Vec2(100, 100));
  three.push_back(af::Vec2(300, 200));
  EXPECT_FALSE(af::MatchPellets(three, pellets, p, r, error));
  EXPECT_NE(error.find("no labelling"), std::string::npos) << error;
  // One plate only: its pellets lie in one plane.
  std::vector<af::FramePellet> anterior(pellets.begin(), pellets.begin() + 4);
  anterior.insert(anterior.end(), anterior.begin(), anterior.end());
  for (std::size_t i = 4; i < anterior.size(); ++i)
  {
    anterior[i].Position += af::Vec3(20, 0, 10);
    anterior[i].Label += "b";
  }
  EXPECT_FALSE(af::MatchPellets(Projections(P, anterior), anterior, p, r, error));
  EXPECT_FALSE(error.empty());
  p.MinimumMatches = 5;
  EXPECT_FALSE(af::MatchPellets(blobs, pellets, p, r, error));
  EXPECT_NE(error.find("at least 6"), std::string::npos) << error;
}

TEST(FiducialMatching, NonFiniteBlobsAreRefusedWithWhatToFix)
{
  const af::FrameModel model = Phantom();
  const std::vector<af::FramePellet> pellets = af::PelletsOfView(model, "PA");
  std::vector<af::Vec2> clean = Projections(aftest::PACamera(-3.5), pellets);
  for (int k = 0; k < 8; ++k)
  {
    clean.push_back(af::Vec2(40.0 + 50.0 * k, 450.0 - 30.0 * k));
  }
  af::PelletMatchingParams p;
  p.Prior = af::ViewConventionPrior("PA", FromPatient(model));
  af::PelletMatchingResult r;
  std::string error;
  ASSERT_TRUE(af::MatchPellets(clean, pellets, p, r, error)) << error;
  ASSERT_EQ(r.Matched, 8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // A bad blob among the candidates that the hypotheses are made of, and one after them (only
  // the verification of a labelling looks at it).
  for (const std::size_t bad : { std::size_t(2), clean.size() - 1 })
  {
    for (const af::Vec2& value : { af::Vec2(nan, 200.0), af::Vec2(inf, -inf) })
    {
      std::vector<af::Vec2> blobs = clean;
      blobs[bad] = value;
      error.clear();
      EXPECT_FALSE(af::MatchPellets(blobs, pellets, p, r, error)) << "blob " << bad;
      EXPECT_NE(error.find("blob " + std::to_string(bad) + " "), std::string::npos) << error;
      EXPECT_NE(error.find("blob positions must be finite"), std::string::npos) << error;
      EXPECT_EQ(r.Matched, 0) << "blob " << bad;
    }
  }
}

TEST(FiducialMatching, NonFinitePelletPositionsAreRefusedWithWhatToFix)
{
  const af::FrameModel model = Phantom();
  const std::vector<af::FramePellet> clean = af::PelletsOfView(model, "PA");
  const std::vector<af::Vec2> blobs = Projections(aftest::PACamera(-3.5), clean);
  af::PelletMatchingParams p;
  p.Prior = af::ViewConventionPrior("PA", FromPatient(model));
  for (const double value :
       { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    std::vector<af::FramePellet> pellets = clean;
    pellets[5].Position.z() = value;
    af::PelletMatchingResult r;
    std::string error;
    EXPECT_FALSE(af::MatchPellets(blobs, pellets, p, r, error)) << value;
    EXPECT_NE(error.find(pellets[5].Label), std::string::npos) << error;
    EXPECT_NE(error.find("pellet positions must be finite"), std::string::npos) << error;
    EXPECT_EQ(r.Matched, 0) << value;
  }
}

TEST(FiducialDetection, FindsAndLabelsEveryPelletOfARenderedAngiogramWithinATenthOfAPixel)
{
  const af::FrameModel model = Phantom();
  const std::vector<af::FramePellet> pellets = af::PelletsOfView(model, "PA");
  const af::Mat34 P = aftest::PACamera(-3.5);
  const double focal = 1000.0 / 0.4;
  struct Case
  {
    const char* Name;
    double Noise;
    int Missing;
    bool Extra, Mirror;
  };
  const Case cases[] = { { "noise-free", 0.0, -1, false, false },
                         { "noisy with a fake pellet", 0.03, -1, true, false },
                         { "noisy, PA-P2 missing", 0.03, 5, true, false },
                         { "mirrored", 0.02, -1, true, true } };
  for (const Case& c : cases)
  {
    std::vector<aftest::Sphere> spheres;
    for (int i = 0; i < 8; ++i)
    {
      if (i != c.Missing)
      {
        spheres.push_back(aftest::PelletImage(P, pellets[i], focal));
      }
    }
    if (c.Extra)
    {
      // Another piece of steel of the same size, inside both quadrilaterals.
      spheres.push_back({ af::Vec2(250.3, 300.7), 3.3, 1.6 });
    }
    aftest::Background background;
    background.CreasePoint = spheres[1].Centre + af::Vec2(2.0, 0.0);
    background.CreaseNormal = af::Vec2(1.0, 0.4);
    std::vector<float> image = aftest::Render(512, 512, spheres, background, c.Noise, 17, 3);
    af::Mat3 pixelMap = af::Mat3::Identity();
    if (c.Mirror)
    {
      image = aftest::MirrorColumns(image, 512, 512);
      pixelMap << -1, 0, 511, 0, 1, 0, 0, 0, 1;
    }
    af::FiducialDetectionParams params;
    af::SetExpectedScale(2.0, 0.4, 1.0, 2.0, params);
    af::Vec3 centre = af::Vec3::Zero();
    for (const af::FramePellet& pellet : pellets)
    {
      centre += pellet.Position / 8.0;
    }
    // The mirrored image needs a prior that knows it (the nominal camera, mirrored as well).
    params.Matching.Prior = c.Mirror ? af::OrientationOf(pixelMap * P, centre)
                                     : af::ViewConventionPrior("PA", FromPatient(model));
    af::FiducialDetectionResult r;
    std::string error;
    ASSERT_TRUE(af::DetectFiducials({ image.data(), 512, 512 }, pellets, params, r, error))
      << c.Name << ": " << error;
    EXPECT_EQ(r.Matching.Matched, c.Missing < 0 ? 8 : 7) << c.Name;
    EXPECT_EQ(r.Matching.Mirrored, c.Mirror) << c.Name;
    for (int i = 0; i < 8; ++i)
    {
      const int b = r.Matching.BlobOfPellet[i];
      if (i == c.Missing)
      {
        EXPECT_EQ(b, -1) << c.Name;
        continue;
      }
      ASSERT_GE(b, 0) << c.Name << ": " << pellets[i].Label << " not found";
      const af::Vec2 truth = Apply(pixelMap, af::Project(P, pellets[i].Position));
      EXPECT_LT((r.Detection.Blobs[b].Position - truth).norm(), 0.1)
        << c.Name << ": " << pellets[i].Label;
    }
    const int extras = static_cast<int>(r.Detection.Blobs.size()) - r.Matching.Matched;
    EXPECT_GE(extras, c.Extra ? 1 : 0)
      << c.Name << ": the fake pellet is found, and left unlabelled";
  }
}
