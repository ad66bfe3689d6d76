// The perspective viewing pyramid: samples on the pixel rays at their depths (exact for linear
// data with linear and cubic B-spline kernels, 1e4 mm from the origin), the thesis's per-slice
// scaling as the special case of a volume turned to the view, mirrored cameras, planning of the
// depth range and pixel rectangle, pixel steps and their upsampling, and the errors of bad
// geometry (antialiasing has its own file, TestAntialiasing.cxx).
#include "PyramidScenes.h"
#include "afAffineResample.h"
#include "afAvx2.h"
#include "afCubicSlices.h"
#include "afPerspectivePyramid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <limits>
#include <random>

using namespace aftest;

TEST(PerspectivePyramid, SamplesLieOnThePixelRaysAtTheirDepths)
{
  const af::Vec3 offset(1e4, -2e4, 5e3);
  const af::GridGeometry g = Grid(offset + af::Vec3(-40, -40, -40), af::Vec3(2, 2, 2), 41,
                                  af::RotationFromAnglesXYZ(af::Vec3(10, -20, 30)));
  const af::Mat34 P = Camera(offset, af::Vec3(0.3, 1, 0.2), af::Vec3(0, 0, -1));
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(g, P, Params(), pyramid), "");
  for (int k : { 0, pyramid.Slices / 2, pyramid.Slices - 1 })
  {
    for (const auto& ij :
         { std::pair<double, double>(pyramid.I0, pyramid.J0),
           std::pair<double, double>(0.5 * (pyramid.I0 + pyramid.I1), pyramid.J1) })
    {
      const af::Vec3 h = pyramid.P * pyramid.Point(ij.first, ij.second, k).homogeneous();
      EXPECT_NEAR(h(2), pyramid.Depth(k), 1e-7);
      EXPECT_NEAR(h(0) / h(2), ij.first, 1e-8);
      EXPECT_NEAR(h(1) / h(2), ij.second, 1e-8);
    }
  }
  EXPECT_GT(pyramid.FarDepth, pyramid.NearDepth);
  EXPECT_NEAR(pyramid.DepthStep(), 2.0, 0.05);
}

TEST(PerspectivePyramid, LinearDataIsReproducedByLinearAndCubicKernels)
{
  const af::Vec3 offset(1e4, -2e4, 5e3);
  const af::GridGeometry g = Grid(offset + af::Vec3(-40, -40, -40), af::Vec3(2, 2, 2), 41,
                                  af::RotationFromAnglesXYZ(af::Vec3(10, -20, 30)));
  const af::Vec3 a(0.3, -0.7, 1.1);
  const std::vector<float> voxels = LinearVolume(g, a, offset);
  const af::Mat34 P = Camera(offset, af::Vec3(0.3, 1, 0.2), af::Vec3(0, 0, -1));
  const af::Mat3 indexFromPhysical = g.Spacing.cwiseInverse().asDiagonal() * g.Direction.inverse();
  for (af::Kernel kernel : { af::Kernel::Linear, af::Kernel::CubicBSpline })
  {
    af::PyramidParams params = Params(kernel);
    af::PyramidGeometry pyramid;
    ASSERT_EQ(af::PlanPyramid(g, P, params, pyramid), "");
    EXPECT_EQ(pyramid.AntialiasingSigma, 0.0); // 2 mm voxels, 0.3-0.4 mm pixel footprints
    const std::vector<float> out = Build(voxels, g, pyramid, params);
    double worst = 0.0;
    int checked = 0;
    std::size_t n = 0;
    for (int k = 0; k < pyramid.Slices; ++k)
      for (int j = pyramid.J0; j <= pyramid.J1; ++j)
        for (int i = pyramid.I0; i <= pyramid.I1; ++i, ++n)
        {
          const af::Vec3 X = pyramid.Point(i, j, k);
          const af::Vec3 index = indexFromPhysical * (X - g.Origin);
          // Away from the mirrored borders, where linear data stays linear (the B-spline
          // prefilter's mirrored start-up decays as 0.27^distance).
          const double margin = kernel == af::Kernel::Linear ? 1.0 : 9.0;
          if ((index.array() < margin).any() || (index.array() > 40.0 - margin).any() ||
              (i + j + k) % 7)
          {
            continue;
          }
          worst = std::max(worst, std::abs(out[n] - a.dot(X - offset)));
          ++checked;
        }
    EXPECT_GT(checked, 1000);
    EXPECT_LT(worst, 2e-4) << af::KernelName(kernel); // float samples of values up to ~60
  }
}

TEST(PerspectivePyramid, TheCubicSliceKernelIsTheGeneralResamplerInSinglePrecision)
{
  // Random voxels (the hardest case for float sums: neighbours of either sign) on a turned grid
  // far from the origin, an oblique camera whose slices cut the volume and its border: the cubic
  // slice kernel (its vector path and its scalar path) against the general resampler, which sums
  // in double, on every sample of several slices, for both cubic kernels.
  const af::Vec3 offset(1e4, -2e4, 5e3);
  af::GridGeometry g = Grid(offset + af::Vec3(-30, -30, -30), af::Vec3(2, 1.5, 2.5), 31,
                            af::RotationFromAnglesXYZ(af::Vec3(10, -20, 30)));
  g.Dimensions = { 29, 37, 23 };
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-100.0f, 100.0f);
  std::vector<float> voxels(af::VoxelCount(g));
  for (float& v : voxels)
  {
    v = value(rng);
  }
  const af::Mat34 P = Camera(offset, af::Vec3(0.3, 1, 0.2), af::Vec3(0, 0, -1));
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(g, P, Params(), pyramid), "");
  const std::array<int, 3> dims{ pyramid.Width(), pyramid.Height(), 1 };
  const std::size_t size = static_cast<std::size_t>(dims[0]) * dims[1];
  for (af::Kernel kernel : { af::Kernel::CubicBSpline, af::Kernel::CatmullRom })
  {
    double worst = 0.0;
    std::size_t filled = 0, differing = 0;
    for (int k : { 0, pyramid.Slices / 3, pyramid.Slices / 2, pyramid.Slices - 1 })
    {
      const af::Mat4 map = af::SliceIndexMap(g, pyramid, k);
      std::vector<float> general(size), scalar(size), vector(size);
      af::ResampleIndexMap(voxels.data(), g, dims, map, kernel, -1000.0f, 0, size, general.data());
      af::ResampleSliceCubic(voxels.data(), g, dims, map, kernel, -1000.0f, false, scalar.data());
      af::ResampleSliceCubic(voxels.data(), g, dims, map, kernel, -1000.0f, true, vector.data());
      for (std::size_t n = 0; n < size; ++n)
      {
        ASSERT_EQ(std::memcmp(&scalar[n], &vector[n], sizeof(float)), 0)
          << af::KernelName(kernel) << ": the vector path differs at sample " << n << " of slice "
          << k << " (" << vector[n] << " against " << scalar[n] << ")";
        worst = std::max(worst, static_cast<double>(std::abs(scalar[n] - general[n])));
        filled += general[n] == -1000.0f;
        differing += scalar[n] != general[n];
      }
    }
    // Values up to 100 (a cubic's overshoot up to ~130): float rounding of 64 products.
    EXPECT_LT(worst, 1e-4) << af::KernelName(kernel);
    // The slices cut the volume: both the fill and the interior are there, and the interior was
    // summed by the single-precision kernel (it differs from the double sums by rounding).
    EXPECT_GT(filled, size / 10) << af::KernelName(kernel);
    EXPECT_GT(differing, size / 10) << af::KernelName(kernel);
  }
  if (!af::ProcessorHasAvx2())
  {
    GTEST_SKIP() << "this processor has no AVX2: only the scalar path was compared";
  }
}

TEST(PerspectivePyramid, TheThesisPerSliceScalingIsTheSpecialCaseOfAVolumeTurnedToTheView)
{
  // Camera axes are the volume's: slices parallel to the detector, as after the thesis's steps
  // 1-5 (the volume re-oriented and re-positioned). Steps I-XII give the scaling of each slice
  // about the piercing-point column; the pyramid's slice map must be that scaling.
  const af::Vec3 target(3, -4, 10);
  const af::Mat34 P = Camera(target, af::Vec3(0, 1, 0), af::Vec3(0, 0, -1), 700.0, 240.25, 270.5);
  af::CameraDecomposition camera;
  ASSERT_TRUE(af::DecomposeProjection(P, camera));
  const af::Mat3 R = camera.R, K = camera.K;
  const af::Vec3 source = camera.Source;
  const af::Vec3 spacing(0.8, 0.8, 1.5);
  af::GridGeometry g =
    Grid(target - R.transpose() * af::Vec3(40, 40, 40), spacing, 100, R.transpose());
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(g, P, Params(), pyramid), "");
  const auto screen = [&](const af::Vec3& X)
  {
    const af::Vec3 h = pyramid.P * X.homogeneous();
    return af::Vec2(h(0) / h(2), h(1) / h(2));
  };
  for (int k : { 0, 17, pyramid.Slices - 1 })
  {
    const double z = pyramid.Depth(k);
    // I: J on the viewing ray at this slice's depth; I and K at the slice's edge on J's row and
    // column (II, V, VIII: voxel to frame), projected by M (III, VI, IX).
    const af::Vec3 J = source + z * R.row(2).transpose();
    const af::Vec3 I = J + 40.0 * R.row(0).transpose();
    const af::Vec3 Kp = J + 40.0 * R.row(1).transpose();
    const double Cx = std::abs(screen(I)(0) - screen(J)(0)) / (I - J).norm();   // X
    const double Cy = std::abs(screen(Kp)(1) - screen(J)(1)) / (Kp - J).norm(); // XI
    const af::Mat4 map = af::SliceIndexMap(g, pyramid, k);
    // One pixel step moves 1 / C mm along the volume's own axis, nothing along the others.
    EXPECT_NEAR(map(0, 0), 1.0 / (Cx * spacing(0)), 1e-12);
    EXPECT_NEAR(map(1, 1), 1.0 / (Cy * spacing(1)), 1e-12);
    EXPECT_NEAR(map(1, 0), 0.0, 1e-12);
    EXPECT_NEAR(map(2, 0), 0.0, 1e-12);
    EXPECT_NEAR(map(0, 1), 0.0, 1e-12);
    EXPECT_NEAR(map(2, 1), 0.0, 1e-12);
    // Centred on the piercing-point column: pixel (u0, v0) samples J.
    const af::Vec3 atPiercing =
      map.block<3, 3>(0, 0) * af::Vec3(K(0, 2) - pyramid.I0, K(1, 2) - pyramid.J0, 0.0) +
      map.block<3, 1>(0, 3);
    const af::Vec3 indexOfJ =
      g.Spacing.cwiseInverse().asDiagonal() * g.Direction.inverse() * (J - g.Origin);
    EXPECT_LT((atPiercing - indexOfJ).norm(), 1e-9);
  }
}

TEST(PerspectivePyramid, AMirroredCameraMirrorsThePyramid)
{
  const af::GridGeometry g = Grid(af::Vec3(-31, -29, -30), af::Vec3(1.5, 1.5, 1.5), 41);
  std::vector<float> voxels(af::VoxelCount(g));
  for (std::size_t n = 0; n < voxels.size(); ++n)
  {
    voxels[n] = static_cast<float>((n * 2654435761u) % 1000);
  }
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(-1, 0.2, 0), af::Vec3(0, 0, -1));
  af::Mat3 F;
  F << -1, 0, 511, 0, 1, 0, 0, 0, 1;
  const af::Mat34 mirrored = F * P;
  af::PyramidGeometry a, b;
  ASSERT_EQ(af::PlanPyramid(g, P, Params(), a), "");
  ASSERT_EQ(af::PlanPyramid(g, mirrored, Params(), b), "");
  EXPECT_LT(b.P.leftCols<3>().determinant(), 0.0);
  ASSERT_EQ(a.Slices, b.Slices);
  ASSERT_EQ(a.I0, 511 - b.I1);
  ASSERT_EQ(a.J0, b.J0);
  const std::vector<float> pa = Build(voxels, g, a, Params()), pb = Build(voxels, g, b, Params());
  double worst = 0.0;
  for (int k = 0; k < a.Slices; k += 5)
    for (int j = 0; j < a.Height(); ++j)
      for (int i = 0; i < a.Width(); ++i)
      {
        const std::size_t na = (static_cast<std::size_t>(k) * a.Height() + j) * a.Width() + i;
        const std::size_t nb =
          (static_cast<std::size_t>(k) * b.Height() + j) * b.Width() + (b.Width() - 1 - i);
        worst = std::max(worst, static_cast<double>(std::abs(pa[na] - pb[nb])));
      }
  EXPECT_LT(worst, 1e-3);
}

TEST(PerspectivePyramid, PlanningCoversTheVolumeInsideTheImageOnly)
{
  const af::GridGeometry g = Grid(af::Vec3(-50, -50, -50), af::Vec3(1, 1, 1), 101);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1));
  af::PyramidGeometry pyramid;
  af::PyramidParams params = Params();
  ASSERT_EQ(af::PlanPyramid(g, P, params, pyramid), "");
  // Corners at depth 750 -+ 50.5 mm, slice step at most 1 mm.
  EXPECT_NEAR(pyramid.NearDepth, 699.5, 1e-9);
  EXPECT_NEAR(pyramid.FarDepth, 800.5, 1e-9);
  EXPECT_EQ(pyramid.Slices, 102);
  // The near face spans +-50.5 mm * 2500 / 699.5 = +-180.5 px about the centre.
  EXPECT_EQ(pyramid.I0, static_cast<int>(std::floor(255.5 - 50.5 * 2500 / 699.5)));
  EXPECT_EQ(pyramid.I1, static_cast<int>(std::ceil(255.5 + 50.5 * 2500 / 699.5)));
  // Closer: the volume overflows the image, and the pyramid stops at its edges.
  const af::Mat34 close = Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1), 300.0);
  ASSERT_EQ(af::PlanPyramid(g, close, params, pyramid), "");
  EXPECT_EQ(pyramid.I0, 0);
  EXPECT_EQ(pyramid.I1, 511);
  // Given depths and slice spacing.
  params.DepthRange[0] = 720.0;
  params.DepthRange[1] = 780.0;
  params.SliceSpacing = 0.5;
  ASSERT_EQ(af::PlanPyramid(g, P, params, pyramid), "");
  EXPECT_EQ(pyramid.Slices, 121);
  EXPECT_NEAR(pyramid.DepthStep(), 0.5, 1e-12);
}

TEST(PerspectivePyramid, BadGeometryIsAnError)
{
  const af::GridGeometry g = Grid(af::Vec3(-50, -50, -50), af::Vec3(1, 1, 1), 101);
  const af::Mat34 P = Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1));
  af::PyramidGeometry pyramid;
  af::PyramidParams params = Params();
  const auto fails = [&](const af::GridGeometry& grid, const af::Mat34& camera,
                         const af::PyramidParams& p, const std::string& words)
  {
    const std::string error = af::PlanPyramid(grid, camera, p, pyramid);
    EXPECT_NE(error.find(words), std::string::npos)
      << "expected '" << words << "', got '" << error << "'";
  };
  // The source inside the volume.
  fails(g, Camera(af::Vec3::Zero(), af::Vec3(0, 1, 0), af::Vec3(0, 0, -1), 20.0), params,
        "behind the X-ray source");
  // A volume beside the image.
  af::GridGeometry far = g;
  far.Origin = af::Vec3(2000, 0, 0);
  fails(far, P, params, "does not project into the 512 x 512 image");
  af::Mat34 singular = P;
  singular.leftCols<3>().setZero();
  fails(g, singular, params, "singular");
  af::Mat34 nan = P;
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  fails(g, nan, params, "not finite");
  af::GridGeometry nanSpacing = g;
  nanSpacing.Spacing(1) = std::numeric_limits<double>::quiet_NaN();
  fails(nanSpacing, P, params, "spacing");
  af::PyramidParams p = params;
  p.ImageSize[0] = 0;
  fails(g, P, p, "image size");
  p = params;
  p.SliceSpacing = 1e-4;
  fails(g, P, p, "raise SliceSpacing");
  p = params;
  p.DepthRange[0] = 800.0;
  p.DepthRange[1] = 700.0;
  fails(g, P, p, "DepthRange");
  p = params;
  p.Interpolation = af::Kernel::LanczosSinc;
  fails(g, P, p, "interpolation");
}

TEST(PerspectivePyramid, APixelStepSamplesEveryStepthPixelRay)
{
  // A 40 mm volume of 2 mm voxels under 0.4 mm pixels (0.3 mm at the volume): about 6 pixels a
  // voxel, the case a pixel step is for.
  const af::Vec3 offset(1e4, -2e4, 5e3);
  const af::GridGeometry g = Grid(offset + af::Vec3(-20, -20, -20), af::Vec3(2, 2, 2), 21);
  const af::Mat34 P = Camera(offset, af::Vec3(0.3, 1, 0.2), af::Vec3(0, 0, -1));
  af::PyramidParams params = Params();
  af::PyramidGeometry fine, coarse;
  ASSERT_EQ(af::PlanPyramid(g, P, params, fine), "");
  params.PixelStep = 3;
  ASSERT_EQ(af::PlanPyramid(g, P, params, coarse), "");
  EXPECT_EQ(coarse.PixelStep, 3);
  EXPECT_EQ(coarse.Slices, fine.Slices);
  // Coarse pixel (i, j) is detector pixel (3 i, 3 j), on every slice.
  for (int k : { 0, coarse.Slices - 1 })
  {
    for (int i : { coarse.I0, coarse.I1 })
    {
      const af::Vec3 X = coarse.Point(i, coarse.J1, k);
      const af::Vec3 h = fine.P * X.homogeneous();
      EXPECT_NEAR(h(0) / h(2), 3.0 * i, 1e-8);
      EXPECT_NEAR(h(1) / h(2), 3.0 * coarse.J1, 1e-8);
      EXPECT_NEAR(h(2), fine.Depth(k), 1e-7);
    }
  }
  // The detector pixels it spans cover the fine pyramid's, by less than a step.
  int extent[4];
  const int unclipped[2] = { 0, 0 };
  af::DetectorExtent(coarse, unclipped, extent);
  EXPECT_LE(extent[0], fine.I0);
  EXPECT_GT(extent[0], fine.I0 - 3);
  EXPECT_GE(extent[1], fine.I1);
  EXPECT_LT(extent[1], fine.I1 + 3);
  EXPECT_LE(extent[2], fine.J0);
  EXPECT_GE(extent[3], fine.J1);
  // On the detector it ends at the image's last pixel, never beyond.
  const int size[2] = { fine.I1 + 1, fine.J1 + 1 };
  af::DetectorExtent(coarse, size, extent);
  EXPECT_EQ(extent[1], fine.I1);
  EXPECT_EQ(extent[3], fine.J1);

  // Automatic: the largest step with no low-pass (one more would need the Gaussian's).
  params.Antialiasing = af::Antialias::Gaussian;
  params.PixelStep = 0;
  af::PyramidGeometry automatic, beyond;
  ASSERT_EQ(af::PlanPyramid(g, P, params, automatic), "");
  EXPECT_GT(automatic.PixelStep, 1);
  EXPECT_EQ(automatic.AntialiasingSigma, 0.0);
  params.PixelStep = automatic.PixelStep + 1;
  ASSERT_EQ(af::PlanPyramid(g, P, params, beyond), "");
  EXPECT_GT(beyond.AntialiasingSigma, 0.0);

  params.PixelStep = -1;
  EXPECT_NE(af::PlanPyramid(g, P, params, coarse).find("PixelStep"), std::string::npos);
  params.PixelStep = 65;
  EXPECT_NE(af::PlanPyramid(g, P, params, coarse).find("PixelStep"), std::string::npos);
}

TEST(PerspectivePyramid, UpsamplingReproducesABilinearImageOnEveryDetectorPixel)
{
  af::PyramidGeometry coarse;
  coarse.PixelStep = 4;
  coarse.I0 = 3;
  coarse.I1 = 9;
  coarse.J0 = 5;
  coarse.J1 = 8;
  // Two components: 1 + 0.5 u - 0.25 v + 0.01 u v and its negative, on coarse pixels.
  const auto f = [](double u, double v) { return 1.0 + 0.5 * u - 0.25 * v + 0.01 * u * v; };
  const int w = coarse.Width(), h = coarse.Height();
  std::vector<float> image(static_cast<std::size_t>(w) * h * 2);
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const double u = 4.0 * (coarse.I0 + i), v = 4.0 * (coarse.J0 + j);
      image[2 * (j * w + i)] = static_cast<float>(f(u, v));
      image[2 * (j * w + i) + 1] = static_cast<float>(-f(u, v));
    }
  }
  int extent[4];
  const int size[2] = { 35, 512 }; // the last ray (u = 36) lies beyond the image
  af::DetectorExtent(coarse, size, extent);
  ASSERT_EQ(extent[0], 12);
  ASSERT_EQ(extent[1], 34);
  const int fw = extent[1] - extent[0] + 1, fh = extent[3] - extent[2] + 1;
  std::vector<float> fine(static_cast<std::size_t>(fw) * fh * 2, -99.0f);
  // In two halves, as two threads would.
  af::UpsampleImage(image.data(), coarse, 2, extent, 0, fh / 2, fine.data());
  af::UpsampleImage(image.data(), coarse, 2, extent, fh / 2, fh, fine.data());
  double worst = 0.0;
  for (int r = 0; r < fh; ++r)
  {
    for (int c = 0; c < fw; ++c)
    {
      const double expected = f(extent[0] + c, extent[2] + r);
      worst = std::max(worst, std::abs(fine[2 * (r * fw + c)] - expected));
      worst = std::max(worst, std::abs(fine[2 * (r * fw + c) + 1] + expected));
    }
  }
  EXPECT_LT(worst, 2e-5);
}
