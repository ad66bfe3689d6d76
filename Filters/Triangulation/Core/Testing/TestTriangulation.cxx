#include "afTriangulation.h"

#include "afProjection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace af
{
namespace
{
// A pinhole camera like the phantom's: f = 1000 mm / 0.4 mm px, 512 x 512, looking at `target`
// from `source`, image rows along `down` (projected).
Mat34 LookAt(const Vec3& source, const Vec3& target, const Vec3& down = -Vec3::UnitZ(),
             double focal = 2500.0)
{
  const Mat3 R = RotationLookingAlong(target - source, down);
  Mat3 K;
  K << focal, 0, 255.5, 0, focal, 255.5, 0, 0, 1;
  return ComposeProjection(K, R, -R * source);
}

// A stereo pair about the z axis through `isocentre`, `angle` degrees apart, sources 750 mm away
// on `towardSource`.
std::vector<Mat34> StereoPair(double angle, const Vec3& towardSource,
                              const Vec3& isocentre = Vec3::Zero())
{
  std::vector<Mat34> pair;
  for (double side : { -0.5, 0.5 })
  {
    const Vec3 direction = RotationAboutAxis(Vec3::UnitZ(), side * angle) * towardSource;
    pair.push_back(LookAt(isocentre + 750.0 * direction, isocentre));
  }
  return pair;
}

// PA_Left, PA_Right, LAT_Left, LAT_Right as the phantom builds them.
std::vector<Mat34> FourViews(double angle, const Vec3& isocentre = Vec3::Zero())
{
  std::vector<Mat34> views = StereoPair(angle, Vec3::UnitY(), isocentre);
  for (const Mat34& P : StereoPair(angle, -Vec3::UnitX(), isocentre))
  {
    views.push_back(P);
  }
  return views;
}

std::vector<std::optional<Vec2>> ProjectAll(const std::vector<Mat34>& cameras, const Vec3& X)
{
  std::vector<std::optional<Vec2>> pixels;
  for (const Mat34& P : cameras)
  {
    pixels.emplace_back(Project(P, X));
  }
  return pixels;
}

Triangulation Solve(const std::vector<Mat34>& cameras,
                    const std::vector<std::optional<Vec2>>& pixels,
                    const TriangulationParams& params = TriangulationParams())
{
  Triangulation result;
  std::string error;
  EXPECT_TRUE(TriangulatePoint(cameras, pixels, params, result, error)) << error;
  return result;
}

std::string FailureOf(const std::vector<Mat34>& cameras,
                      const std::vector<std::optional<Vec2>>& pixels,
                      const TriangulationParams& params = TriangulationParams())
{
  Triangulation result;
  std::string error;
  EXPECT_FALSE(TriangulatePoint(cameras, pixels, params, result, error));
  EXPECT_FALSE(error.empty());
  return error;
}

struct Scatter
{
  Mat3 Covariance = Mat3::Zero(); // sample covariance of the estimates about the truth
  Mat3 Predicted = Mat3::Zero();  // mean predicted covariance
  double DepthSd = 0, PredictedDepthSd = 0, LateralSd = 0, PredictedLateralSd = 0;
  double MeanMahalanobis2 = 0; // expected 3
};

Scatter MonteCarlo(const std::vector<Mat34>& cameras, const Vec3& truth, double sigma, int trials,
                   unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  TriangulationParams params;
  params.PixelNoise = sigma;
  Scatter s;
  Vec3 direction = Vec3::Zero();
  for (int t = 0; t < trials; ++t)
  {
    std::vector<std::optional<Vec2>> pixels = ProjectAll(cameras, truth);
    for (auto& pixel : pixels)
    {
      *pixel += Vec2(noise(rng), noise(rng));
    }
    const Triangulation result = Solve(cameras, pixels, params);
    const Vec3 e = result.Position - truth;
    s.Covariance += e * e.transpose();
    s.Predicted += result.Covariance;
    s.MeanMahalanobis2 += e.dot(result.Covariance.inverse() * e);
    s.PredictedDepthSd += result.DepthUncertainty;
    s.PredictedLateralSd += result.LateralUncertainty;
    direction += result.ViewingDirection;
  }
  s.Covariance /= trials;
  s.Predicted /= trials;
  s.MeanMahalanobis2 /= trials;
  s.PredictedDepthSd /= trials;
  s.PredictedLateralSd /= trials;
  direction.normalize();
  const double along = direction.dot(s.Covariance * direction);
  s.DepthSd = std::sqrt(along);
  s.LateralSd = std::sqrt((s.Covariance.trace() - along) / 2.0);
  return s;
}
} // namespace

TEST(Triangulation, RecoversNoiseFreePointsExactlyFromTwoToFourViews)
{
  const std::vector<Mat34> all = FourViews(7.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-80.0, 80.0);
  for (std::size_t n = 2; n <= all.size(); ++n)
  {
    const std::vector<Mat34> cameras(all.begin(), all.begin() + n);
    for (int trial = 0; trial < 50; ++trial)
    {
      const Vec3 X(u(rng), u(rng), u(rng));
      const Triangulation result = Solve(cameras, ProjectAll(cameras, X));
      EXPECT_LT((result.Position - X).norm(), 1e-9) << n << " views";
      EXPECT_LT(result.ReprojectionRms, 1e-8);
      EXPECT_EQ(result.ViewCount, static_cast<int>(n));
      ASSERT_EQ(result.Residuals.size(), n);
      // The pair's 7 degrees; with a lateral view, about 90 (+- the rays' spread off the axis).
      if (n == 2)
      {
        EXPECT_NEAR(result.StereoAngle, 7.0, 1.0);
      }
      else
      {
        EXPECT_NEAR(result.StereoAngle, 95.0, 20.0);
      }
    }
  }
}

TEST(Triangulation, RecoversPointsTenMetresFromTheOriginAtThreeAndSevenDegrees)
{
  const Vec3 offset(1e4, -1e4, 1e4);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-80.0, 80.0);
  for (double angle : { 3.0, 7.0 })
  {
    const std::vector<Mat34> cameras = StereoPair(angle, Vec3::UnitY(), offset);
    for (int trial = 0; trial < 50; ++trial)
    {
      const Vec3 X = offset + Vec3(u(rng), u(rng), u(rng));
      const Triangulation result = Solve(cameras, ProjectAll(cameras, X));
      EXPECT_LT((result.Position - X).norm(), 1e-7) << angle << " degrees";
      EXPECT_LT((result.LinearPosition - X).norm(), 1e-6);
      EXPECT_LT(result.ReprojectionRms, 1e-7);
    }
  }
}

TEST(Triangulation, RecoversAPointTwoMillimetresFromOneCamerasSourcePlane)
{
  // Orthogonal views; the point lies 2 mm in front of the first source's plane, 50 mm aside, so
  // it projects some 60000 px off that image's centre.
  const std::vector<Mat34> cameras = { LookAt(Vec3(0, 0, -750), Vec3::Zero(), Vec3::UnitY()),
                                       LookAt(Vec3(-750, 0, 0), Vec3::Zero()) };
  const Vec3 X(10.0, 50.0, -748.0);
  Mat34 P = cameras[0];
  NormalizeProjection(P);
  ASSERT_NEAR(ProjectiveDepth(P, X), 2.0, 1e-9);
  const Triangulation result = Solve(cameras, ProjectAll(cameras, X));
  EXPECT_LT((result.Position - X).norm(), 1e-9);
  EXPECT_LT(result.ReprojectionRms, 1e-6);
  EXPECT_TRUE(result.Covariance.allFinite());
}

TEST(Triangulation, UsesOnlyTheViewsThatSeeThePoint)
{
  const std::vector<Mat34> cameras = FourViews(7.0);
  const Vec3 X(12.0, -30.0, 41.0);
  std::vector<std::optional<Vec2>> pixels = ProjectAll(cameras, X);
  // Cameras 1 and 3 do not see the point.
  pixels[1].reset();
  pixels[3].reset();
  const Triangulation result = Solve(cameras, pixels);
  EXPECT_LT((result.Position - X).norm(), 1e-9);
  EXPECT_EQ(result.ViewCount, 2);
  EXPECT_TRUE(std::isnan(result.Residuals[1]) && std::isnan(result.Residuals[3]));
  EXPECT_LT(result.Residuals[0], 1e-8);
  EXPECT_NEAR(result.StereoAngle, 90.0, 10.0); // PA_Left with LAT_Left
  pixels[2].reset();
  EXPECT_NE(FailureOf(cameras, pixels).find("at least 2"), std::string::npos);
}

TEST(Triangulation, MinimisesTheReprojectionErrorRatherThanTheRayDistance)
{
  // With noise, the gradient of the reprojection cost vanishes at the estimate, and no nearby
  // point (the linear estimate included) reprojects better.
  const std::vector<Mat34> cameras = { LookAt(Vec3(0, 750, 0), Vec3::Zero()),
                                       LookAt(Vec3(-400, -300, 100), Vec3::Zero()),
                                       LookAt(Vec3(-750, 20, 0), Vec3::Zero()) };
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 2.0);
  const Vec3 X(20.0, 10.0, -35.0);
  const auto cost = [&](const std::vector<std::optional<Vec2>>& pixels, const Vec3& Y)
  {
    double sum = 0.0;
    for (std::size_t i = 0; i < cameras.size(); ++i)
    {
      sum += (*pixels[i] - Project(cameras[i], Y)).squaredNorm();
    }
    return sum;
  };
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<std::optional<Vec2>> pixels = ProjectAll(cameras, X);
    for (auto& pixel : pixels)
    {
      *pixel += Vec2(noise(rng), noise(rng));
    }
    const Triangulation result = Solve(cameras, pixels);
    const double best = cost(pixels, result.Position);
    EXPECT_NEAR(result.ReprojectionRms, std::sqrt(best / 3.0), 1e-9);
    EXPECT_LE(best, cost(pixels, result.LinearPosition) + 1e-12);
    for (int axis = 0; axis < 3; ++axis)
    {
      const Vec3 h = 1e-4 * Vec3::Unit(axis);
      const double slope = (cost(pixels, result.Position + h) - cost(pixels, result.Position - h));
      EXPECT_NEAR(slope / 2e-4, 0.0, 1e-4) << "axis " << axis;
    }
  }
}

TEST(Triangulation, BeatsTheRayMidpointWhenTheViewsMagnifyDifferently)
{
  // One source 300 mm from the point, one 1500 mm at 60 degrees: the midpoint weights both rays
  // alike in mm although the far view's pixels say five times less about the point.
  const Vec3 X(5.0, -8.0, 12.0);
  const std::vector<Mat34> cameras = {
    LookAt(X + 300.0 * Vec3(0, 1, 0), X),
    LookAt(X + 1500.0 * Vec3(-std::sin(Radians(60)), std::cos(Radians(60)), 0), X)
  };
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, 0.3);
  double ours = 0.0, midpoint = 0.0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t)
  {
    std::vector<std::optional<Vec2>> pixels = ProjectAll(cameras, X);
    Mat3 A = Mat3::Zero();
    Vec3 b = Vec3::Zero();
    for (std::size_t i = 0; i < cameras.size(); ++i)
    {
      *pixels[i] += Vec2(noise(rng), noise(rng));
      const Vec3 d = BackProjectDirection(cameras[i], *pixels[i]);
      const Mat3 across = Mat3::Identity() - d * d.transpose();
      A += across;
      b += across * ProjectionSource(cameras[i]);
    }
    midpoint += (A.inverse() * b - X).squaredNorm();
    ours += (Solve(cameras, pixels).Position - X).squaredNorm();
  }
  ours = std::sqrt(ours / trials);
  midpoint = std::sqrt(midpoint / trials);
  std::printf("RMS 3D error, 300 mm and 1500 mm views: least squares %.4f mm, midpoint %.4f mm\n",
              ours, midpoint);
  EXPECT_LT(ours, 0.95 * midpoint);
}

TEST(Triangulation, IgnoresTheScaleAndSignOfTheMatrices)
{
  std::vector<Mat34> cameras = StereoPair(7.0, -Vec3::UnitX());
  const Vec3 X(-20.0, 35.0, 8.0);
  const std::vector<std::optional<Vec2>> pixels = ProjectAll(cameras, X);
  const Triangulation reference = Solve(cameras, pixels);
  cameras[0] *= -1e-3;
  cameras[1] *= 42.0;
  const Triangulation scaled = Solve(cameras, pixels);
  EXPECT_LT((scaled.Position - X).norm(), 1e-9);
  EXPECT_LT((scaled.Covariance - reference.Covariance).norm(), 1e-9 * reference.Covariance.norm());
}

TEST(Triangulation, CovariancePredictsTheScatterAtThreeAndSevenDegrees)
{
  // The phantom's geometry: 0.3 px noise, f = 2500 px, sources 750 mm from the isocentre.
  const double sigma = 0.3;
  const Vec3 X(15.0, -10.0, 25.0);
  double depth[2] = { 0, 0 }, predictedDepth[2] = { 0, 0 };
  const double angles[2] = { 3.0, 7.0 };
  for (int a = 0; a < 2; ++a)
  {
    const Scatter s = MonteCarlo(StereoPair(angles[a], Vec3::UnitY()), X, sigma, 4000, 17 + a);
    EXPECT_NEAR(s.DepthSd / s.PredictedDepthSd, 1.0, 0.2) << angles[a] << " degrees";
    EXPECT_NEAR(s.LateralSd / s.PredictedLateralSd, 1.0, 0.2) << angles[a] << " degrees";
    EXPECT_LT((s.Covariance - s.Predicted).norm() / s.Predicted.norm(), 0.2);
    EXPECT_NEAR(s.MeanMahalanobis2, 3.0, 0.6);
    // Two rays +-theta/2 about the viewing direction, lateral 1 sigma sigma_x = sigma Z / f each:
    // depth 1 sigma = sigma_x / (sqrt 2 sin(theta / 2)).
    const double sigmaX = sigma * 750.0 / 2500.0;
    EXPECT_NEAR(s.PredictedDepthSd, sigmaX / (std::sqrt(2.0) * std::sin(Radians(angles[a] / 2))),
                0.05 * s.PredictedDepthSd);
    depth[a] = s.DepthSd;
    predictedDepth[a] = s.PredictedDepthSd;
    std::printf(
      "stereo %.0f deg: depth sd measured %.4f mm, predicted %.4f mm; lateral sd measured "
      "%.4f mm, predicted %.4f mm; mean Mahalanobis^2 %.3f\n",
      angles[a], s.DepthSd, s.PredictedDepthSd, s.LateralSd, s.PredictedLateralSd,
      s.MeanMahalanobis2);
  }
  // Depth uncertainty grows as 1 / sin(theta / 2): about 7/3 from 7 to 3 degrees.
  EXPECT_NEAR(predictedDepth[0] / predictedDepth[1], 7.0 / 3.0, 0.05);
  EXPECT_NEAR(depth[0] / depth[1], 7.0 / 3.0, 0.25);
}

TEST(Triangulation, FourViewsShrinkTheDepthUncertaintyOfAStereoPair)
{
  const Vec3 X(15.0, -10.0, 25.0);
  const std::vector<Mat34> four = FourViews(7.0);
  const std::vector<Mat34> pa(four.begin(), four.begin() + 2);
  const Triangulation pair = Solve(pa, ProjectAll(pa, X));
  const Triangulation all = Solve(four, ProjectAll(four, X));
  EXPECT_LT(all.DepthUncertainty, 0.2 * pair.DepthUncertainty);
  EXPECT_GT(pair.DepthUncertainty, 5.0 * pair.LateralUncertainty);
}

TEST(Triangulation, RefusesParallelRays)
{
  const Vec3 X(5.0, 5.0, 5.0);
  const std::vector<Mat34> same = { LookAt(Vec3(0, 750, 0), Vec3::Zero()),
                                    LookAt(Vec3(0, 750, 0), Vec3::Zero()) };
  EXPECT_NE(FailureOf(same, ProjectAll(same, X)).find("parallel"), std::string::npos);
  const std::vector<Mat34> close = StereoPair(0.3, Vec3::UnitY());
  EXPECT_NE(FailureOf(close, ProjectAll(close, X)).find("nearly parallel"), std::string::npos);
  // The threshold is a parameter: 0.3 degrees is accepted below a 0.2 degree minimum.
  TriangulationParams loose;
  loose.MinimumStereoAngle = 0.2;
  EXPECT_LT((Solve(close, ProjectAll(close, X), loose).Position - X).norm(), 1e-6);
}

TEST(Triangulation, RefusesAPointBehindACamera)
{
  const std::vector<Mat34> cameras = { LookAt(Vec3(0, 750, 0), Vec3::Zero()),
                                       LookAt(Vec3(-750, 0, 0), Vec3::Zero()) };
  TriangulationParams params;
  params.CameraNames = { "PA", "LAT" };
  // Behind the PA source (y > 750), in front of the LAT one.
  const std::string error = FailureOf(cameras, ProjectAll(cameras, Vec3(0, 800, 10)), params);
  EXPECT_NE(error.find("behind the source of PA"), std::string::npos) << error;
  // Behind both.
  const std::vector<Mat34> pair = StereoPair(7.0, Vec3::UnitY());
  EXPECT_NE(FailureOf(pair, ProjectAll(pair, Vec3(0, 1500, 0))).find("behind"), std::string::npos);
}

TEST(Triangulation, RefusesBadInputWithAMessage)
{
  const std::vector<Mat34> cameras = StereoPair(7.0, Vec3::UnitY());
  const Vec3 X(1, 2, 3);
  std::vector<std::optional<Vec2>> pixels = ProjectAll(cameras, X);
  EXPECT_NE(FailureOf({}, {}).find("at least 2"), std::string::npos);
  EXPECT_NE(FailureOf({ cameras[0] }, { pixels[0] }).find("at least 2"), std::string::npos);
  EXPECT_NE(FailureOf(cameras, { pixels[0] }).find("one entry"), std::string::npos);

  std::vector<std::optional<Vec2>> nan = pixels;
  nan[1] = Vec2(std::numeric_limits<double>::quiet_NaN(), 3.0);
  EXPECT_NE(FailureOf(cameras, nan).find("not finite"), std::string::npos);

  std::vector<Mat34> badCameras = cameras;
  badCameras[0](1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_NE(FailureOf(badCameras, pixels).find("camera 0"), std::string::npos);
  badCameras[0] = Mat34::Zero();
  EXPECT_NE(FailureOf(badCameras, pixels).find("singular"), std::string::npos);

  TriangulationParams params;
  params.PixelNoise = 0.0;
  EXPECT_NE(FailureOf(cameras, pixels, params).find("pixel noise"), std::string::npos);
  params.PixelNoise = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(FailureOf(cameras, pixels, params).find("pixel noise"), std::string::npos);
}
} // namespace af
