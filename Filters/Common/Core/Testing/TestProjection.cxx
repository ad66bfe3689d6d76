#include "afProjection.h"

#include <gtest/gtest.h>

#include <random>

namespace af
{
namespace
{
Mat3 RandomRotation(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-180.0, 180.0);
  return RotationFromAnglesXYZ(Vec3(u(rng), u(rng), u(rng)));
}
} // namespace

TEST(Projection, DecompositionRecoversComposedCameras)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> f(500.0, 5000.0), c(-200.0, 800.0), s(-5.0, 5.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    Mat3 K;
    K << f(rng), s(rng), c(rng), 0, f(rng), c(rng), 0, 0, 1;
    const Mat3 R = RandomRotation(rng);
    // Large offsets: a source a metre away from a frame far from the world origin.
    const Vec3 source = Vec3(c(rng), c(rng), c(rng)) * 10.0;
    Mat34 P = ComposeProjection(K, R, -R * source);
    // An arbitrary scale (including a negative one) must not matter.
    P *= (trial % 2 ? -1.0 : 1.0) * (0.001 + trial);
    CameraDecomposition d;
    ASSERT_TRUE(DecomposeProjection(P, d));
    EXPECT_LT((d.K - K).norm() / K.norm(), 1e-10);
    EXPECT_LT((d.R - R).norm(), 1e-10);
    EXPECT_NEAR(d.R.determinant(), 1.0, 1e-12);
    EXPECT_LT((d.Source - source).norm(), 1e-8 * source.norm());
  }
}

TEST(Projection, ACameraLookingAlongADirectionHasItsRowsDownTheImage)
{
  // A camera looking along +y with the image's rows down -z (a PA view of the frame): u = +x.
  const Mat3 pa = RotationLookingAlong(Vec3(0, 3, 0), Vec3(0, 0.2, -2));
  EXPECT_LT((pa - (Mat3() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished()).norm(), 1e-15);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 100; ++n)
  {
    const Vec3 forward(u(rng), u(rng), u(rng)), down(u(rng), u(rng), u(rng));
    const Mat3 R = RotationLookingAlong(forward, down);
    EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14); // a right-handed frame: not a mirrored image
    EXPECT_LT((R.row(2).transpose() - forward.normalized()).norm(), 1e-15);
    // Image rows run down: `down` has no component along u and a positive one along v.
    EXPECT_NEAR(R.row(0).dot(down), 0.0, 1e-14);
    EXPECT_GT(R.row(1).dot(down), 0.0);
  }
}

TEST(Projection, NormalisedDepthIsTheDistanceAlongTheViewingDirection)
{
  Mat3 K;
  K << 2500, 0, 255.5, 0, 2500, 255.5, 0, 0, 1;
  const Mat3 R = RotationFromAnglesXYZ(Vec3(90, 0, 0));
  const Vec3 source(0, -750, 0);
  Mat34 P = -3.0 * ComposeProjection(K, R, -R * source);
  ASSERT_TRUE(NormalizeProjection(P));
  const Vec3 X(10, 20, -30);
  EXPECT_NEAR(ProjectiveDepth(P, X), R.row(2).dot(X - source), 1e-9);
  EXPECT_GT(P.leftCols<3>().determinant(), 0);
}

TEST(Projection, RejectsSingularMatrices)
{
  Mat34 P = Mat34::Zero();
  EXPECT_FALSE(NormalizeProjection(P));
  P << 1, 2, 3, 4, 2, 4, 6, 8, 0, 0, 1, 1; // rank-deficient left block
  CameraDecomposition d;
  EXPECT_FALSE(DecomposeProjection(P, d));
  P(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(NormalizeProjection(P));
}
} // namespace af
