#include "afPerspectivePyramid.h"

#include "afBrickMap.h"
#include "afCubicSlices.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace af
{
namespace
{
/// Across the rays the low-pass brings a sample's blur to this many pixel footprints (sigma),
constexpr double AntialiasingWidth = 0.7;
/// counting the interpolation's own blur (the linear kernel's sigma, voxel / sqrt(6)): chosen so
/// that a single voxel's additive projection stays within 0.05 px of P X when the pixels are
/// coarser than the voxels (tested).
constexpr double TentSigma = 0.408248290463863;
/// Supersampled antialiasing: the pixel tent [b, 1 - 2b, b] at half-pixel taps takes what a blur
/// budget of this many pixels (sigma) leaves beyond the kernel's own, b = 2 (0.46^2 - sigma_k^2),
/// at most 1/4. Measured (TestAntialiasing, TestRenderingPSF): the worst FWHM over orientations
/// stays within 1.3 px from one pixel per voxel up, and a single voxel's centroid within 0.09 px of
/// P X.
constexpr double PixelBlurBudget = 0.46;

/// Index-from-physical linear part of a grid: diag(1 / spacing) D^-1.
Mat3 IndexFromPhysical(const GridGeometry& grid)
{
  return grid.Spacing.cwiseInverse().asDiagonal() * grid.Direction.inverse();
}

/// Gaussian smoothing weights for one axis of n samples (mirrored ends), sigma in samples.
AxisWeights GaussianAxisWeights(double sigma, int n)
{
  AxisWeights w;
  const int half = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  w.TapsPerSample = 2 * half + 1;
  w.First.resize(n);
  w.Weights.assign(static_cast<std::size_t>(n) * w.TapsPerSample, 0.0f);
  std::vector<double> g(w.TapsPerSample);
  double sum = 0.0;
  for (int t = -half; t <= half; ++t)
  {
    g[t + half] = std::exp(-0.5 * t * t / (sigma * sigma));
    sum += g[t + half];
  }
  for (int j = 0; j < n; ++j)
  {
    w.First[j] = j - half;
    for (int t = 0; t < w.TapsPerSample; ++t)
    {
      w.Weights[static_cast<std::size_t>(j) * w.TapsPerSample + t] = static_cast<float>(g[t] / sum);
    }
  }
  return w;
}

/// Whether the parameters give a depth range of their own (not 0 0).
bool GivenDepths(const PyramidParams& params)
{
  return params.DepthRange[0] != 0 || params.DepthRange[1] != 0;
}

/// "" or what to fix in the volume's grid or the parameters.
std::string CheckPyramidInput(const GridGeometry& volume, const PyramidParams& params)
{
  std::ostringstream msg;
  const std::string gridProblem = CheckGrid(volume, "the volume");
  if (!gridProblem.empty())
  {
    return gridProblem;
  }
  const int W = params.ImageSize[0], H = params.ImageSize[1];
  if (W < 1 || H < 1)
  {
    msg << "the image size must be positive (got " << W << " x " << H
        << "); connect the angiogram or give ImageSize";
    return msg.str();
  }
  if (!(params.SliceSpacing >= 0) || !std::isfinite(params.SliceSpacing))
  {
    return "SliceSpacing must be 0 (the volume's smallest spacing) or a positive number of mm";
  }
  if (GivenDepths(params) &&
      !(params.DepthRange[0] > 0 && params.DepthRange[1] > params.DepthRange[0] &&
        std::isfinite(params.DepthRange[1])))
  {
    return "DepthRange must be 0 0 (the volume's own) or 0 < near < far mm";
  }
  if (!(params.Feather >= 0) || !std::isfinite(params.Feather))
  {
    return "Feather must be 0 or a positive FWHM in mm";
  }
  if (params.Interpolation != Kernel::Nearest && params.Interpolation != Kernel::Linear &&
      params.Interpolation != Kernel::CubicBSpline && params.Interpolation != Kernel::CatmullRom)
  {
    return "the interpolation must be Nearest, Linear, Cubic B-spline or Catmull-Rom";
  }
  return CheckPixelStep(params.PixelStep, true);
}

/// The depths and the pixel coordinates that the volume's corners reach under a camera; the
/// pixels only of the corners in front of the source.
struct CornerReach
{
  double Nearest = std::numeric_limits<double>::infinity(), Farthest = -Nearest;
  double UMin = Nearest, UMax = -Nearest, VMin = Nearest, VMax = -Nearest;
};

CornerReach ReachOfCorners(const std::vector<Vec3>& corners, const Mat34& P)
{
  CornerReach reach;
  for (const Vec3& x : corners)
  {
    const Vec3 h = P * x.homogeneous();
    reach.Nearest = std::min(reach.Nearest, h(2));
    reach.Farthest = std::max(reach.Farthest, h(2));
    if (h(2) > 0)
    {
      reach.UMin = std::min(reach.UMin, h(0) / h(2));
      reach.UMax = std::max(reach.UMax, h(0) / h(2));
      reach.VMin = std::min(reach.VMin, h(1) / h(2));
      reach.VMax = std::max(reach.VMax, h(1) / h(2));
    }
  }
  return reach;
}

/// The pyramid's depth range (the parameters' or the volume's own) and its pixel rectangle (the
/// volume's, inside the image); "" or why the volume cannot be seen.
std::string SetDepthsAndPixels(const CornerReach& reach, const PyramidParams& params,
                               PyramidGeometry& pyramid)
{
  std::ostringstream msg;
  if (!(reach.Nearest > 0))
  {
    msg << "the volume reaches behind the X-ray source (its nearest corner is at depth "
        << reach.Nearest
        << " mm): the source lies inside or beside the volume; check the camera and the volume's "
           "coordinates";
    return msg.str();
  }
  const bool givenDepths = GivenDepths(params);
  const int W = params.ImageSize[0], H = params.ImageSize[1];
  pyramid.NearDepth = givenDepths ? params.DepthRange[0] : reach.Nearest;
  pyramid.FarDepth = givenDepths ? params.DepthRange[1] : reach.Farthest;
  pyramid.I0 = std::max(0, static_cast<int>(std::floor(reach.UMin)));
  pyramid.I1 = std::min(W - 1, static_cast<int>(std::ceil(reach.UMax)));
  pyramid.J0 = std::max(0, static_cast<int>(std::floor(reach.VMin)));
  pyramid.J1 = std::min(H - 1, static_cast<int>(std::ceil(reach.VMax)));
  if (pyramid.I0 > pyramid.I1 || pyramid.J0 > pyramid.J1)
  {
    msg << "the volume does not project into the " << W << " x " << H
        << " image (it projects onto u " << reach.UMin << ".." << reach.UMax << ", v " << reach.VMin
        << ".." << reach.VMax << "); check that the camera and the volume share frame coordinates";
    return msg.str();
  }
  return "";
}

/// The pixel step (automatic: the largest whose footprint at the far depth needs no low-pass)
/// and the camera and pixel rectangle of every step-th pixel.
void SetPixelStep(double voxel, const PyramidParams& params, PyramidGeometry& pyramid)
{
  int pixelStep = params.PixelStep;
  if (pixelStep == 0)
  {
    // The largest step whose footprint at the far depth needs no low-pass.
    const Mat3 Minv = pyramid.P.leftCols<3>().inverse();
    const double footprint = pyramid.FarDepth * std::max(Minv.col(0).norm(), Minv.col(1).norm());
    pixelStep = std::clamp(
      static_cast<int>(TentSigma * voxel / (AntialiasingWidth * footprint) + 1e-9), 1,
      MaximumPixelStep);
  }
  if (pixelStep > 1)
  {
    // The camera of every pixelStep-th pixel: u' = u / s.
    const double s = pixelStep;
    pyramid.P.topRows<2>() /= s;
    pyramid.I0 = static_cast<int>(std::floor(pyramid.I0 / s));
    pyramid.J0 = static_cast<int>(std::floor(pyramid.J0 / s));
    pyramid.I1 = static_cast<int>(std::ceil(pyramid.I1 / s));
    pyramid.J1 = static_cast<int>(std::ceil(pyramid.J1 / s));
  }
  pyramid.PixelStep = pixelStep;
}

/// The number of slices at the slice spacing (0: the smallest voxel); "" or why there are too
/// many.
std::string SetSlices(double voxel, const PyramidParams& params, PyramidGeometry& pyramid)
{
  const double step = params.SliceSpacing > 0 ? params.SliceSpacing : voxel;
  const double slices = std::ceil((pyramid.FarDepth - pyramid.NearDepth) / step - 1e-9) + 1.0;
  const double samples = slices * pyramid.Width() * pyramid.Height();
  if (slices > params.MaximumSlices || samples > 2147483647.0)
  {
    std::ostringstream msg;
    msg << "the pyramid would need " << slices << " slices of " << pyramid.Width() << " x "
        << pyramid.Height() << " pixels; raise SliceSpacing (now " << step << " mm)";
    return msg.str();
  }
  pyramid.Slices = std::max(2, static_cast<int>(slices));
  return "";
}

/// The antialiasing of a pyramid whose pixels are coarse against the voxels: the pixel tent of
/// half-pixel samples (Supersampled) and the Gaussian low-pass across the rays.
void SetAntialiasing(double voxel, const PyramidParams& params, PyramidGeometry& pyramid)
{
  // Across the rays: a pixel's footprint at the far end (the largest); along them: the slice
  // step, which only aliases when it is longer than a voxel.
  const Mat3 Minv = pyramid.P.leftCols<3>().inverse();
  const double lateral = pyramid.FarDepth * std::max(Minv.col(0).norm(), Minv.col(1).norm());
  const double kernel = TentSigma * voxel;
  double across = AntialiasingWidth * lateral;
  if (params.Antialiasing == Antialias::Supersampled)
  {
    // Where the kernel leaves room in the budget: half-pixel samples and the pixel tent, whose
    // double zero at 1 cycle/px removes the pixel grid's first alias from a point's centroid;
    // the Gaussian below then only has to serve the half-pixel grid.
    const double tent =
      2.0 * (PixelBlurBudget * PixelBlurBudget - (kernel * kernel) / (lateral * lateral));
    if (tent > 0.0)
    {
      pyramid.Supersampling = 2;
      pyramid.PixelTent = std::min(0.25, tent);
      across *= 0.5;
    }
    else
    {
      across = 0.0;
    }
  }
  // Nothing along the rays: a low-pass for slices farther apart than a voxel (a Gaussian of
  // sqrt(dz^2 - h^2) / 2, as earlier versions made) blurs the volume across the rays too, and
  // against the exact image it raised the error of every mode at every such spacing (head CT,
  // Colour Opacity at 1.5, 2 and 3 mm slices: 0.043, 0.084, 0.144 RMS with it, 0.009, 0.017,
  // 0.038 without; a radiograph at 2 mm: 8.2e-3 against 2.5e-3; Benchmarks.md).
  pyramid.AntialiasingSigma = across > kernel ? std::sqrt(across * across - kernel * kernel) : 0.0;
}
} // namespace

std::string PlanPyramid(const GridGeometry& volume, const Mat34& P, const PyramidParams& params,
                        PyramidGeometry& pyramid)
{
  pyramid = PyramidGeometry();
  const std::string inputProblem = CheckPyramidInput(volume, params);
  if (!inputProblem.empty())
  {
    return inputProblem;
  }

  // The volume's corners (cell convention: half a voxel beyond the outermost centres; or at
  // those centres).
  const std::vector<Vec3> corners = BoxCorners(volume, params.EndAtOuterSamples);
  Vec3 centre = Vec3::Zero();
  for (const Vec3& x : corners)
  {
    centre += x / 8.0;
  }
  pyramid.P = P;
  if (!NormalizeProjection(pyramid.P, IsMirrored(P, centre)))
  {
    return "the projection matrix is not finite or its left 3x3 block is singular; recover the "
           "camera again";
  }
  const std::string reachProblem =
    SetDepthsAndPixels(ReachOfCorners(corners, pyramid.P), params, pyramid);
  if (!reachProblem.empty())
  {
    return reachProblem;
  }

  // The pixels and slices to sample, and how they are kept from aliasing.
  const double voxel = volume.Spacing.minCoeff();
  SetPixelStep(voxel, params, pyramid);
  const std::string slicesProblem = SetSlices(voxel, params, pyramid);
  if (!slicesProblem.empty())
  {
    return slicesProblem;
  }
  pyramid.FeatherSigma = params.Feather / 2.3548200450309493;
  if (params.Antialiasing != Antialias::Off)
  {
    SetAntialiasing(voxel, params, pyramid);
  }
  return "";
}

bool SampleInsideVolume(const double x[3], const GridGeometry& volume, bool endAtOuterSamples)
{
  constexpr double Tolerance = 1e-6;
  const double border = endAtOuterSamples ? 0.0 : 0.5;
  for (int a = 0; a < 3; ++a)
  {
    if (!(x[a] >= -border - Tolerance && x[a] <= volume.Dimensions[a] - 1 + border + Tolerance))
    {
      return false;
    }
  }
  return true;
}

void DetectorExtent(const PyramidGeometry& pyramid, const int imageSize[2], int extent[4])
{
  const int s = pyramid.PixelStep;
  extent[0] = s * pyramid.I0;
  extent[1] = s * pyramid.I1;
  extent[2] = s * pyramid.J0;
  extent[3] = s * pyramid.J1;
  if (imageSize[0] > 0 && imageSize[1] > 0)
  {
    extent[1] = std::min(extent[1], imageSize[0] - 1);
    extent[3] = std::min(extent[3], imageSize[1] - 1);
  }
}

void UpsampleImage(const float* coarse, const PyramidGeometry& pyramid, int components,
                   const int extent[4], int rowBegin, int rowEnd, float* fine)
{
  const int s = pyramid.PixelStep, w = pyramid.Width(), h = pyramid.Height();
  const int fineWidth = extent[1] - extent[0] + 1;
  // Per column: the left coarse column and its weight (the same for every row).
  std::vector<int> left(fineWidth);
  std::vector<float> weight(fineWidth);
  for (int c = 0; c < fineWidth; ++c)
  {
    const int offset = extent[0] + c - s * pyramid.I0;
    left[c] = std::min(offset / s, w - 2 >= 0 ? w - 2 : 0);
    weight[c] = w > 1 ? static_cast<float>(offset - s * left[c]) / s : 0.0f;
  }
  for (int r = rowBegin; r < rowEnd; ++r)
  {
    const int offset = extent[2] + r - s * pyramid.J0;
    const int top = std::min(offset / s, h - 2 >= 0 ? h - 2 : 0);
    const float t = h > 1 ? static_cast<float>(offset - s * top) / s : 0.0f;
    const float* row0 = coarse + static_cast<std::size_t>(top) * w * components;
    const float* row1 = h > 1 ? row0 + static_cast<std::size_t>(w) * components : row0;
    float* out = fine + static_cast<std::size_t>(r) * fineWidth * components;
    for (int c = 0; c < fineWidth; ++c)
    {
      const float f = weight[c];
      const float* a = row0 + static_cast<std::size_t>(left[c]) * components;
      const float* b = row1 + static_cast<std::size_t>(left[c]) * components;
      const int next = w > 1 ? components : 0;
      for (int q = 0; q < components; ++q)
      {
        const float upper = a[q] + f * (a[q + next] - a[q]);
        const float lower = b[q] + f * (b[q + next] - b[q]);
        out[static_cast<std::size_t>(c) * components + q] = upper + t * (lower - upper);
      }
    }
  }
}

Mat4 SliceIndexMap(const GridGeometry& volume, const PyramidGeometry& pyramid, int k)
{
  const Mat3 A = IndexFromPhysical(volume);
  const Mat3 Minv = pyramid.P.leftCols<3>().inverse();
  const Vec3 source = -Minv * pyramid.P.col(3);
  const double z = pyramid.Depth(k);
  const Mat3 B = z * (A * Minv);
  Mat4 map = Mat4::Zero();
  map.block<3, 1>(0, 0) = B.col(0);
  map.block<3, 1>(0, 1) = B.col(1);
  // The source's index first (one subtraction of large coordinates), then the ray to (I0, J0).
  map.block<3, 1>(0, 3) = A * (source - volume.Origin) + B * Vec3(pyramid.I0, pyramid.J0, 1.0);
  map(3, 3) = 1.0;
  return map;
}

namespace
{
/// One slice with the linear kernel: a sample whose eight taps all lie inside the volume is
/// interpolated here, one clearly outside gets the fill, and the thin shell between (border
/// half-voxels, mirrored taps) goes through the general resampler, so the result is its own.
void ResampleSliceLinear(const float* samples, const GridGeometry& volume,
                         const std::array<int, 3>& sliceDims, const Mat4& map, float fill,
                         const BrickMap* bricks, float* slice)
{
  const bool vector = bricks && BrickedVectorKernel(*bricks);
  const int nx = volume.Dimensions[0], ny = volume.Dimensions[1], nz = volume.Dimensions[2];
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * ny;
  // Beyond this much past the half-voxel border a sample is outside whatever the tolerance.
  constexpr double Margin = 1e-3;
  const double lo = -0.5 - Margin;
  const double hx = nx - 0.5 + Margin, hy = ny - 0.5 + Margin, hz = nz - 0.5 + Margin;
  const double dx = map(0, 0), dy = map(1, 0), dz = map(2, 0);
  const int w = sliceDims[0];
  for (int j = 0; j < sliceDims[1]; ++j)
  {
    const double x0 = map(0, 3) + j * map(0, 1), y0 = map(1, 3) + j * map(1, 1),
                 z0 = map(2, 3) + j * map(2, 1);
    float* out = slice + static_cast<std::size_t>(j) * w;
    const double row[3] = { x0, y0, z0 }, step[3] = { dx, dy, dz };
    for (int i = 0; i < w; ++i)
    {
      // Eight at a time from the bricks where all their taps lie inside the volume (the index is
      // affine along the row: the run's two ends tell), the same values as below.
      while (vector && i + 8 <= w && RunInside(volume, row, step, i, 8, 0))
      {
        InterpolateBricked8(*bricks, row, step, i, out + i);
        i += 8;
      }
      if (i >= w)
      {
        break;
      }
      const double x = x0 + i * dx, y = y0 + i * dy, z = z0 + i * dz;
      if (x < lo || y < lo || z < lo || x > hx || y > hy || z > hz)
      {
        out[i] = fill;
        continue;
      }
      // floor() for values above -1 (anything lower fails the test below anyway).
      const int fx = static_cast<int>(x + 1.0) - 1, fy = static_cast<int>(y + 1.0) - 1,
                fz = static_cast<int>(z + 1.0) - 1;
      if (fx < 0 || fy < 0 || fz < 0 || fx > nx - 2 || fy > ny - 2 || fz > nz - 2)
      {
        const double u[3] = { x, y, z };
        out[i] = ResampleAt(samples, volume, Kernel::Linear, u, fill);
        continue;
      }
      const float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy),
                  tz = static_cast<float>(z - fz);
      const float* p = samples + fx + fy * sy + fz * sz;
      const float a = p[0] + tx * (p[1] - p[0]);
      const float b = p[sy] + tx * (p[sy + 1] - p[sy]);
      const float c = p[sz] + tx * (p[sz + 1] - p[sz]);
      const float d = p[sz + sy] + tx * (p[sz + sy + 1] - p[sz + sy]);
      const float near = a + ty * (b - a), far = c + ty * (d - c);
      out[i] = near + tz * (far - near);
    }
  }
}
/// The volume ending at its outermost sample centres: the fill where a sample's index lies
/// beyond [0, n - 1] on any axis (by more than a rounding's worth).
void FillBeyondOuterSamples(const GridGeometry& volume, const std::array<int, 3>& sliceDims,
                            const Mat4& map, float fill, float* slice)
{
  // A sample is beyond when its index (SliceSampleIndex) lies outside [0, n - 1] on an axis, with
  // SampleInsideVolume's tolerance. Along a row the index is monotone in i (so is its rounding):
  // the samples kept are one run, found from the straight-line estimate and then settled by the
  // exact test at its ends (the same test, so the same samples as testing each one).
  constexpr double Tolerance = 1e-6; // SampleInsideVolume's, for the estimate only
  const int w = sliceDims[0];
  for (int j = 0; j < sliceDims[1]; ++j)
  {
    const auto inside = [&](int i)
    {
      double u[3];
      SliceSampleIndex(map, i, j, u);
      return SampleInsideVolume(u, volume, true);
    };
    double low = 0.0, high = w - 1.0;
    for (int a = 0; a < 3; ++a)
    {
      const double start = map(a, 3) + j * map(a, 1), step = map(a, 0);
      const double lo = -Tolerance, hi = volume.Dimensions[a] - 1 + Tolerance;
      if (step == 0.0)
      {
        if (start < lo || start > hi)
        {
          high = -1.0; // this row lies beyond on axis a
        }
        continue;
      }
      const double t0 = (lo - start) / step, t1 = (hi - start) / step;
      low = std::max(low, std::min(t0, t1));
      high = std::min(high, std::max(t0, t1));
    }
    float* row = slice + static_cast<std::size_t>(j) * w;
    // Clamped before the casts: the axes' ranges may lie far beyond the row.
    int first = static_cast<int>(std::ceil(std::clamp(low, 0.0, static_cast<double>(w))));
    int last = static_cast<int>(std::floor(std::clamp(high, -1.0, w - 1.0)));
    if (first > last)
    {
      // None by the estimate. Rounding could keep a sample only where the axes' ranges nearly
      // meet (the estimate is the exact range of real columns): test those few, fill the rest.
      first = w;
      last = -1;
      if (low - high <= 2.0)
      {
        const int from = static_cast<int>(std::floor(std::clamp(high, 0.0, w - 1.0))) - 1;
        const int to = static_cast<int>(std::ceil(std::clamp(low, 0.0, w - 1.0))) + 1;
        for (int i = std::max(from, 0); i <= std::min(to, w - 1); ++i)
        {
          if (inside(i))
          {
            first = std::min(first, i);
            last = i;
          }
        }
      }
    }
    while (first <= last && !inside(first))
    {
      ++first;
    }
    while (first > 0 && inside(first - 1))
    {
      --first;
    }
    while (last >= first && !inside(last))
    {
      --last;
    }
    while (last < w - 1 && last >= first && inside(last + 1))
    {
      ++last;
    }
    std::fill(row, row + first, fill);
    std::fill(row + std::max(first, last + 1), row + w, fill);
  }
}
} // namespace

namespace
{
/// The pixel tent [b, 1 - 2b, b] from a slice sampled at half-pixel steps ((2 w + 1) x (2 h + 1)
/// samples from half a pixel before the first pixel) onto its w x h pixels: along the rows into
/// `rows` ((w) x (2 h + 1)), then along the columns.
void PixelTent(const float* fine, int w, int h, float b, std::vector<float>& rows, float* out)
{
  const float c = 1.0f - 2.0f * b;
  const int fw = 2 * w + 1;
  rows.resize(static_cast<std::size_t>(w) * (2 * h + 1));
  for (int n = 0; n < 2 * h + 1; ++n)
  {
    const float* in = fine + static_cast<std::size_t>(n) * fw;
    float* row = rows.data() + static_cast<std::size_t>(n) * w;
    for (int i = 0; i < w; ++i)
    {
      row[i] = b * (in[2 * i] + in[2 * i + 2]) + c * in[2 * i + 1];
    }
  }
  for (int j = 0; j < h; ++j)
  {
    const float* a = rows.data() + static_cast<std::size_t>(2 * j) * w;
    for (int i = 0; i < w; ++i)
    {
      out[static_cast<std::size_t>(j) * w + i] = b * (a[i] + a[i + 2 * w]) + c * a[i + w];
    }
  }
}
} // namespace

void ResamplePyramidSlices(const float* samples, const GridGeometry& volume,
                           const PyramidGeometry& pyramid, const PyramidParams& params, int kBegin,
                           int kEnd, float* output, const BrickMap* bricks)
{
  const int w = pyramid.Width(), h = pyramid.Height();
  const std::size_t sliceSize = static_cast<std::size_t>(w) * h;
  // Supersampled: the slice at half-pixel steps, from half a pixel before the first pixel to half
  // a pixel after the last, then the pixel tent onto the pixels.
  const bool halfPixels = pyramid.Supersampling == 2;
  const std::array<int, 3> sliceDims{ halfPixels ? 2 * w + 1 : w, halfPixels ? 2 * h + 1 : h, 1 };
  Mat4 fineFromPixel = Mat4::Identity();
  if (halfPixels)
  {
    fineFromPixel.diagonal().head<2>().setConstant(0.5);
    fineFromPixel(0, 3) = fineFromPixel(1, 3) = -0.5;
  }
  std::vector<float> fine(halfPixels ? static_cast<std::size_t>(sliceDims[0]) * sliceDims[1] : 0);
  std::vector<float> rows;
  const bool fast = params.Interpolation == Kernel::Linear && volume.Dimensions[0] > 1 &&
    volume.Dimensions[1] > 1 && volume.Dimensions[2] > 1;
  const bool cubic =
    params.Interpolation == Kernel::CubicBSpline || params.Interpolation == Kernel::CatmullRom;
  for (int k = kBegin; k < kEnd; ++k)
  {
    const Mat4 map = SliceIndexMap(volume, pyramid, k) * fineFromPixel;
    float* slice = halfPixels ? fine.data() : output + k * sliceSize;
    if (fast)
    {
      ResampleSliceLinear(samples, volume, sliceDims, map, params.Fill, bricks, slice);
    }
    else if (cubic)
    {
      ResampleSliceCubic(samples, volume, sliceDims, map, params.Interpolation, params.Fill,
                         true, slice);
    }
    else
    {
      ResampleIndexMap(samples, volume, sliceDims, map, params.Interpolation, params.Fill, 0,
                       static_cast<std::size_t>(sliceDims[0]) * sliceDims[1], slice);
    }
    if (params.EndAtOuterSamples)
    {
      FillBeyondOuterSamples(volume, sliceDims, map, params.Fill, slice);
    }
    if (halfPixels)
    {
      PixelTent(fine.data(), w, h, static_cast<float>(pyramid.PixelTent), rows,
                output + k * sliceSize);
    }
  }
}

std::vector<float> PreparePyramidInput(
  const float* voxels, const GridGeometry& volume, const PyramidGeometry& pyramid,
  const PyramidParams& params,
  const std::function<void(std::size_t, const std::function<void(std::size_t, std::size_t)>&)>&
    parallel)
{
  const int dims[3] = { volume.Dimensions[0], volume.Dimensions[1], volume.Dimensions[2] };
  const double blur = pyramid.BlurSigma();
  if (!(blur > 0) && params.Interpolation != Kernel::CubicBSpline)
  {
    return {}; // the voxels themselves
  }
  std::vector<float> samples(voxels, voxels + VoxelCount(volume));
  if (blur > 0)
  {
    std::vector<float> smoothed(samples.size());
    for (int axis = 0; axis < 3; ++axis)
    {
      const double sigma = blur / volume.Spacing(axis);
      // Below a quarter sample a Gaussian's neighbours weigh under 4e-4: no blur worth a pass.
      if (dims[axis] < 2 || sigma < 0.25)
      {
        continue;
      }
      const AxisWeights weights = GaussianAxisWeights(sigma, dims[axis]);
      parallel(WorkItems(dims, axis, weights),
               [&](std::size_t begin, std::size_t end)
               { ResampleAxis(samples.data(), dims, axis, weights, smoothed.data(), begin, end); });
      samples.swap(smoothed);
    }
  }
  if (params.Interpolation == Kernel::CubicBSpline)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      parallel(PrefilterWorkItems(dims, axis),
               [&](std::size_t begin, std::size_t end)
               { BSplinePrefilterAxis(samples.data(), dims, axis, begin, end); });
    }
  }
  return samples;
}
} // namespace af
