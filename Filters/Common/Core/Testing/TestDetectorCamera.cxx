#include "afDetectorCamera.h"
#include "afGridGeometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace af
{
namespace
{
/// A C-arm-like camera: the source about 1 m from a head-sized scene at `centre`, square pixels,
/// the piercing point near the image centre, any orientation.
Mat34 RandomCamera(std::mt19937& rng, const Vec3& centre, double fv, double skew = 0.0,
                   double aspect = 1.0)
{
  std::uniform_real_distribution<double> angle(-180.0, 180.0), offset(-40.0, 40.0);
  const Mat3 R = RotationFromAnglesXYZ(Vec3(angle(rng), angle(rng), angle(rng)));
  const Vec3 source = centre - 1000.0 * R.row(2).transpose();
  Mat3 K;
  K << fv * aspect, skew, 255.5 + offset(rng), 0.0, fv, 255.5 + offset(rng), 0.0, 0.0, 1.0;
  return ComposeProjection(K, R, -R * source);
}

double LargestPixelDifference(const Mat34& A, const Mat34& B, const Vec3& centre)
{
  double worst = 0.0;
  for (int c = 0; c < 8; ++c)
  {
    const Vec3 X = centre + 90.0 * Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    worst = std::max(worst, (Project(A, X) - Project(B, X)).norm());
  }
  return worst;
}
} // namespace

TEST(DetectorCamera, OneNormalisationKeepsTheSceneInFrontOfMirroredAndPlainCameras)
{
  std::mt19937 rng(3);
  const Vec3 centre(1.0e5, -2.0e4, 3.0e3); // far from the world origin
  for (int trial = 0; trial < 100; ++trial)
  {
    Mat34 P = RandomCamera(rng, centre, 2000.0);
    const bool mirror = trial % 2 == 1;
    if (mirror)
    {
      P.row(0) = 511.0 * P.row(2) - P.row(0); // the stored image flipped left-right
    }
    const Mat34 scaled = P * ((trial % 3 == 0 ? -1.0 : 1.0) * (0.01 + trial));
    DetectorCamera camera;
    ASSERT_EQ(DetectorCamera::Make(scaled, centre, { 512, 512 }, 1, camera), "");
    EXPECT_EQ(camera.Mirrored, mirror);
    EXPECT_NEAR(camera.P.row(2).head<3>().norm(), 1.0, 1e-12);
    EXPECT_EQ(camera.P.leftCols<3>().determinant() < 0, mirror);
    EXPECT_NEAR(camera.Depth(centre), 1000.0, 1e-6);
    EXPECT_LT(LargestPixelDifference(camera.P, P, centre), 1e-9);
    EXPECT_LT((camera.Source() - (centre - 1000.0 * camera.P.row(2).head<3>().transpose())).norm(), 1e-6);
  }
}

TEST(DetectorCamera, RefusesSingularOrNonFiniteMatricesAndBadPixelSteps)
{
  DetectorCamera camera;
  Mat34 P = Mat34::Zero();
  P(2, 3) = 1.0;
  EXPECT_NE(DetectorCamera::Make(P, Vec3::Zero(), { 8, 8 }, 1, camera), "");
  P = ComposeProjection(Mat3::Identity(), Mat3::Identity(), Vec3(0, 0, 10));
  P(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(DetectorCamera::Make(P, Vec3::Zero(), { 8, 8 }, 1, camera), "");
  P(0, 0) = 1.0;
  EXPECT_EQ(DetectorCamera::Make(P, Vec3::Zero(), { 8, 8 }, 1, camera), "");
  EXPECT_NE(DetectorCamera::Make(P, Vec3::Zero(), { 8, 8 }, 0, camera), "");
  EXPECT_NE(DetectorCamera::Make(P, Vec3::Zero(), { 8, 8 }, 65, camera), "");
}

TEST(DetectorCamera, PixelStepsAreWholeNumbersFromOneTo64OrAutomatic)
{
  for (int s = 1; s <= MaximumPixelStep; ++s)
  {
    EXPECT_EQ(CheckPixelStep(s, false), "");
  }
  EXPECT_EQ(CheckPixelStep(0, true), "");
  EXPECT_NE(CheckPixelStep(0, false), "");
  EXPECT_NE(CheckPixelStep(1.5, true), "");
  EXPECT_NE(CheckPixelStep(65, true), "");
  EXPECT_NE(CheckPixelStep(-1, true), "");
  EXPECT_NE(CheckPixelStep(std::nan(""), true), "");
  EXPECT_NE(CheckPixelStep(2.5, false, "CompositePixelStep").find("CompositePixelStep"),
            std::string::npos);
}

TEST(DetectorCamera, ASteppedCameraSeesEverySthPixel)
{
  std::mt19937 rng(5);
  const Vec3 centre(0.0, 0.0, 0.0);
  DetectorCamera camera;
  ASSERT_EQ(DetectorCamera::Make(RandomCamera(rng, centre, 1800.0), centre, { 512, 512 }, 3, camera), "");
  const Mat34 stepped = camera.SteppedP();
  const Vec3 X(12.0, -30.0, 45.0);
  EXPECT_LT((Project(stepped, X) * 3.0 - Project(camera.P, X)).norm(), 1e-9);
  EXPECT_NEAR(ProjectiveDepth(stepped, X), camera.Depth(X), 1e-9);
  EXPECT_LT((DetectorCamera::DetectorP(stepped, 3) - camera.P).norm(), 1e-12 * camera.P.norm());
}

TEST(DetectorCamera, AViewCameraRoundTripReproducesTheDetectorsPixels)
{
  std::mt19937 rng(7);
  const Vec3 centre(-3.0e4, 5.0e4, 120.0);
  for (int trial = 0; trial < 100; ++trial)
  {
    const int width = 256 + 64 * (trial % 5), height = 256 + 32 * (trial % 7);
    const Mat34 P = RandomCamera(rng, centre, 1500.0 + 20.0 * trial);
    CameraDecomposition d;
    ASSERT_TRUE(DecomposeProjection(P, d));
    const ViewCamera view = ViewOfDetector(d, width, height, 1000.0);
    EXPECT_NEAR((view.FocalPoint - centre).norm(), 0.0, 1e-6);
    Mat3 R;
    Vec3 t;
    EyeFromWorld(view, R, t);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    const Mat34 back = DetectorOfView(R, t, view.ViewAngle, false, view.WindowCenter, width, height);
    EXPECT_LT(LargestPixelDifference(back, P, centre), 1e-7) << "trial " << trial;
    // The horizontal view angle of the same view gives the same camera.
    const double horizontal =
      Degrees(2.0 * std::atan(width / double(height) * std::tan(Radians(0.5 * view.ViewAngle))));
    const Mat34 wide = DetectorOfView(R, t, horizontal, true, view.WindowCenter, width, height);
    EXPECT_LT(LargestPixelDifference(wide, P, centre), 1e-7);
  }
}

TEST(DetectorCamera, TheViewsFocalPointLiesAtTheWindowCentresPixel)
{
  ViewCamera view;
  view.Position = Vec3(10.0, 20.0, 500.0);
  view.FocalPoint = Vec3(10.0, 20.0, 0.0);
  view.ViewUp = Vec3(0.0, 1.0, 0.0);
  view.ViewAngle = 30.0;
  view.WindowCenter = Vec2(0.25, -0.5);
  Mat3 R;
  Vec3 t;
  EyeFromWorld(view, R, t);
  const Mat34 P = DetectorOfView(R, t, view.ViewAngle, false, view.WindowCenter, 400, 300);
  // The window centre shifts the view window by half-widths: the focal point moves the other way.
  const Vec2 pixel = Project(P, view.FocalPoint);
  EXPECT_NEAR(pixel[0], 199.5 - 0.25 * 200.0, 1e-9);
  EXPECT_NEAR(pixel[1], 149.5 - 0.5 * 150.0, 1e-9);
  // Up in the world is up on screen: a smaller row.
  EXPECT_LT(Project(P, view.FocalPoint + Vec3(0.0, 1.0, 0.0))[1], pixel[1]);
  EXPECT_GT(Project(P, view.FocalPoint + Vec3(1.0, 0.0, 0.0))[0], pixel[0]);
  EXPECT_NEAR(ProjectiveDepth(P, view.FocalPoint), 500.0, 1e-9);
}

TEST(GridGeometry, ItsRecordRoundTripsAndRefusesWhatIsNotAGrid)
{
  GridGeometry grid;
  grid.Dimensions = { 256, 200, 108 };
  grid.Origin = Vec3(-1.0e5, 2.5, 3.25);
  grid.Spacing = Vec3(0.957, 0.957, 1.5);
  grid.Direction = RotationFromAnglesXYZ(Vec3(10.0, -20.0, 30.0));
  const std::vector<double> record = GridRecord(grid);
  ASSERT_EQ(record.size(), 18u);
  GridGeometry back;
  ASSERT_TRUE(GridFromRecord(record, back));
  EXPECT_TRUE(SameGrid(back, grid));
  EXPECT_EQ(back.Dimensions, grid.Dimensions);
  EXPECT_EQ((back.Direction - grid.Direction).norm(), 0.0);
  EXPECT_LT((back.PhysicalFromIndex(Vec3(1, 2, 3)) - grid.PhysicalFromIndex(Vec3(1, 2, 3))).norm(), 1e-9);

  GridGeometry moved = grid;
  moved.Origin[1] += 1e-3;
  EXPECT_FALSE(SameGrid(moved, grid));
  std::vector<double> bad = record;
  bad.pop_back();
  EXPECT_FALSE(GridFromRecord(bad, back));
  bad = record;
  bad[0] = 2.5;
  EXPECT_FALSE(GridFromRecord(bad, back));
  bad = record;
  bad[7] = std::nan("");
  EXPECT_FALSE(GridFromRecord(bad, back));
  bad = record;
  bad[2] = 0;
  EXPECT_FALSE(GridFromRecord(bad, back));
  EXPECT_TRUE(SameGrid(back, grid)); // untouched by the refusals
  EXPECT_EQ(grid.Count(), 256LL * 200 * 108);
}

TEST(GridGeometry, ARunOfSamplesIsInsideWhereItsKernelsTapsAre)
{
  GridGeometry grid;
  grid.Dimensions = { 10, 12, 14 };
  // Eight samples along x from x0, at y = 5 and z = 6: the linear taps of floors 0 .. 8, the cubic
  // ones of floors 1 .. 7.
  const double step[3] = { 1.0, 0.0, 0.0 };
  const auto inside = [&](double x0, int reach)
  {
    const double row[3] = { x0, 5.0, 6.0 };
    return RunInside(grid, row, step, 0, 8, reach);
  };
  EXPECT_TRUE(inside(0.0 + 1e-5, 0));  // floors 0 .. 7
  EXPECT_TRUE(inside(1.9, 0));         // floors 1 .. 8, the last's neighbour sample 9
  EXPECT_FALSE(inside(2.0, 0));        // floor 9 has no neighbour
  EXPECT_FALSE(inside(-1e-5, 0));      // floor -1
  EXPECT_FALSE(inside(0.5, 1));        // floor 0: a cubic tap at -1
  EXPECT_FALSE(inside(1.0 + 1e-5, 1)); // floor 8: a cubic tap at 10, past the last sample
  EXPECT_TRUE(inside(1.0 + 1e-5, 0));
  const double half[3] = { 0.5, 0.0, 0.0 };
  const double from[3] = { 1.5, 5.0, 6.0 };
  EXPECT_TRUE(RunInside(grid, from, half, 0, 8, 1)); // x = 1.5 .. 5: floors 1 .. 5
  // Along another axis and from a later sample: samples 4 .. 7 of a run down z from z = 0.
  const double down[3] = { 0.0, 0.0, 2.0 };
  const double start[3] = { 4.0, 4.0, 0.0 };
  EXPECT_TRUE(RunInside(grid, start, down, 4, 2, 1)); // z = 8, 10: floors within [1, 11]
  EXPECT_FALSE(RunInside(grid, start, down, 4, 3, 1)); // z = 12 reaches past the last sample
  const double nan[3] = { std::nan(""), 5.0, 6.0 };
  EXPECT_FALSE(RunInside(grid, nan, step, 0, 8, 0));
}
} // namespace af
