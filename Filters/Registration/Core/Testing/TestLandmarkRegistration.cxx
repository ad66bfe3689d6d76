#include "afLandmarkRegistration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace af
{
namespace
{
std::vector<Vec3> RandomPoints(std::mt19937& rng, int n, double spread, const Vec3& offset)
{
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i)
  {
    points.push_back(offset + Vec3(u(rng), u(rng), u(rng)));
  }
  return points;
}

std::vector<Vec3> Apply(const Mat4& m, const std::vector<Vec3>& points)
{
  std::vector<Vec3> out;
  for (const Vec3& p : points)
  {
    out.push_back(TransformPoint(m, p));
  }
  return out;
}
} // namespace

TEST(LandmarkRegistration, RecoversNoiseFreeTransformsExactlyFarFromTheOrigin)
{
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial)
  {
    const std::vector<Vec3> moving = RandomPoints(rng, 6, 80.0, Vec3(1e4, -2e4, 5e3));
    const Mat3 R = RotationFromAnglesXYZ(Vec3(trial * 7.0, -trial * 3.0, 170.0 - trial));
    Mat4 truth = MakeRigid(R, Vec3(-3e4, 1e3, 42.0));
    for (TransformModel model :
         { TransformModel::Rigid, TransformModel::Similarity, TransformModel::Affine })
    {
      Mat4 m = truth;
      if (model == TransformModel::Similarity)
      {
        m.topLeftCorner<3, 3>() *= 1.07;
      }
      if (model == TransformModel::Affine)
      {
        m.topLeftCorner<3, 3>() = m.topLeftCorner<3, 3>() *
          (Mat3() << 1.1, 0.05, 0, 0, 0.95, 0.02, 0.01, 0, 1.03).finished();
      }
      LandmarkRegistration result;
      std::string error;
      ASSERT_TRUE(RegisterLandmarks(moving, Apply(m, moving), model, result, error)) << error;
      EXPECT_LT((result.FixedFromMoving - m).cwiseAbs().maxCoeff(), 1e-6)
        << static_cast<int>(model);
      EXPECT_LT(result.FreRms, 1e-6);
    }
  }
}

TEST(LandmarkRegistration, FreAndTreStatisticsMatchTheirPredictions)
{
  // 10 fiducials, isotropic Gaussian localisation error of 0.5 mm per axis (FLE RMS 0.866 mm).
  std::mt19937 rng(7);
  const std::vector<Vec3> fiducials = RandomPoints(rng, 10, 60.0, Vec3(0, 0, 0));
  const std::vector<Vec3> targets = { Vec3(0, 0, 0), Vec3(20, -10, 30), Vec3(90, 80, -70) };
  const double sigma = 0.5, fle = sigma * std::sqrt(3.0);
  const Mat4 truth = MakeRigid(RotationFromAnglesXYZ(Vec3(10, 20, 30)), Vec3(5, -6, 7));
  std::normal_distribution<double> noise(0.0, sigma);
  const int trials = 4000;
  double fre2 = 0.0, fleEstimate2 = 0.0;
  std::vector<double> tre2(targets.size(), 0.0);
  for (int t = 0; t < trials; ++t)
  {
    std::vector<Vec3> moving = fiducials, fixed = Apply(truth, fiducials);
    for (std::size_t i = 0; i < moving.size(); ++i)
    {
      moving[i] += Vec3(noise(rng), noise(rng), noise(rng)) / std::sqrt(2.0);
      fixed[i] += Vec3(noise(rng), noise(rng), noise(rng)) / std::sqrt(2.0);
    }
    LandmarkRegistration r;
    std::string error;
    ASSERT_TRUE(RegisterLandmarks(moving, fixed, TransformModel::Rigid, r, error)) << error;
    fre2 += r.FreRms * r.FreRms;
    fleEstimate2 += r.FleRms * r.FleRms;
    for (std::size_t k = 0; k < targets.size(); ++k)
    {
      tre2[k] += (TransformPoint(r.FixedFromMoving, targets[k]) - TransformPoint(truth, targets[k]))
                   .squaredNorm();
    }
  }
  const double n = static_cast<double>(fiducials.size());
  EXPECT_NEAR(std::sqrt(fre2 / trials), fle * std::sqrt(1.0 - 2.0 / n),
              0.1 * fle * std::sqrt(1.0 - 2.0 / n));
  EXPECT_NEAR(std::sqrt(fleEstimate2 / trials), fle, 0.1 * fle);
  for (std::size_t k = 0; k < targets.size(); ++k)
  {
    const double predicted = PredictedTargetError(fiducials, fle, targets[k]);
    const double measured = std::sqrt(tre2[k] / trials);
    std::printf("target %zu: TRE measured %.4f mm, predicted %.4f mm\n", k, measured, predicted);
    EXPECT_NEAR(measured, predicted, 0.1 * predicted) << "target " << k;
  }
}

TEST(LandmarkRegistration, AMirroredSetGivesAProperRotation)
{
  std::mt19937 rng(3);
  const std::vector<Vec3> moving = RandomPoints(rng, 8, 50.0, Vec3::Zero());
  Mat4 mirror = Mat4::Identity();
  mirror(0, 0) = -1.0;
  LandmarkRegistration r;
  std::string error;
  ASSERT_TRUE(RegisterLandmarks(moving, Apply(mirror, moving), TransformModel::Rigid, r, error))
    << error;
  const Mat3 rotation = r.FixedFromMoving.topLeftCorner<3, 3>();
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-9);
  EXPECT_TRUE(r.Reflected);
  EXPECT_GT(r.FreRms, 1.0);
}

TEST(LandmarkRegistration, CollinearFailsCoplanarWorksExceptForAffine)
{
  std::vector<Vec3> line = { Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2), Vec3(5, 5, 5) };
  LandmarkRegistration r;
  std::string error;
  EXPECT_FALSE(RegisterLandmarks(line, line, TransformModel::Rigid, r, error));
  EXPECT_NE(error.find("collinear"), std::string::npos);

  const std::vector<Vec3> plane = { Vec3(0, 0, 0), Vec3(40, 0, 0), Vec3(0, 30, 0),
                                    Vec3(25, 25, 0) };
  const Mat4 m = MakeRigid(RotationFromAnglesXYZ(Vec3(30, -40, 50)), Vec3(1, 2, 3));
  ASSERT_TRUE(RegisterLandmarks(plane, Apply(m, plane), TransformModel::Rigid, r, error)) << error;
  EXPECT_TRUE(r.Coplanar);
  EXPECT_FALSE(r.Reflected);
  EXPECT_LT((r.FixedFromMoving - m).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_FALSE(RegisterLandmarks(plane, Apply(m, plane), TransformModel::Affine, r, error));
  EXPECT_NE(error.find("coplanar"), std::string::npos);
}

TEST(LandmarkRegistration, TooFewMismatchedOrNonFinitePointsAreRefused)
{
  const std::vector<Vec3> three = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0) };
  LandmarkRegistration r;
  std::string error;
  EXPECT_FALSE(RegisterLandmarks({ Vec3(0, 0, 0), Vec3(1, 0, 0) }, { Vec3(0, 0, 0), Vec3(1, 0, 0) },
                                 TransformModel::Rigid, r, error));
  EXPECT_NE(error.find("too few"), std::string::npos);
  EXPECT_FALSE(RegisterLandmarks(three, three, TransformModel::Affine, r, error));
  EXPECT_NE(error.find("at least 4"), std::string::npos);
  EXPECT_FALSE(RegisterLandmarks(three, { Vec3(0, 0, 0) }, TransformModel::Rigid, r, error));
  EXPECT_NE(error.find("differ in size"), std::string::npos);
  std::vector<Vec3> bad = three;
  bad[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(RegisterLandmarks(bad, three, TransformModel::Rigid, r, error));
  EXPECT_NE(error.find("non-finite"), std::string::npos);
}
} // namespace af
