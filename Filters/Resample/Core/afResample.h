/**
 * @file afResample.h
 * @brief Separable resampling of volumes: interpolation kernels, per-axis weights, B-spline
 * prefilter.
 *
 * Both AngioFusion resampling filters move samples along grid axes only (gantry-tilt correction
 * shifts each slice in its own plane; isotropic resampling changes the spacing of an axis), so
 * every resampling is a sequence of 1D resamplings along axes. The weights of one axis are computed
 * once and applied to every line, and the result equals the tensor-product (bilinear, tricubic,
 * ...) interpolation.
 *
 * Kernels: nearest, linear, cubic B-spline (approximating; made interpolating by the recursive
 * prefilter, so it reproduces the samples exactly), Catmull-Rom (interpolating cubic, a = -0.5) and
 * a Lanczos windowed sinc (a = 3). When an axis is downsampled by s > 1 every kernel but nearest is
 * stretched by s (and scaled by 1/s), a low-pass that keeps the result free of aliasing.
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace af
{
enum class Kernel
{
  Nearest = 0,
  Linear = 1,
  CubicBSpline = 2,
  CatmullRom = 3,
  LanczosSinc = 4
};

const char* KernelName(Kernel kernel);

/// Index i of a signal of n samples with the whole-sample mirror boundary
/// (..., s[1], s[0], s[1], ...), the boundary the B-spline prefilter assumes, so that prefiltered
/// coefficients reproduce the samples up to the edges. Every resampler mirrors this way.
inline int MirrorIndex(int i, int n)
{
  if (n == 1)
  {
    return 0;
  }
  const int period = 2 * n - 2;
  i %= period;
  if (i < 0)
  {
    i += period;
  }
  return i < n ? i : period - i;
}

/// The weights that resample one axis: output sample j = sum_t Weights[j][t] * input[First[j] + t],
/// with indices outside 0..n-1 mirrored about the end samples.
struct AxisWeights
{
  std::vector<int> First;
  std::vector<int> Taps;
  std::vector<float> Weights; ///< Taps per output sample, contiguous
  int TapsPerSample = 0;
  bool Identity = false; ///< every output sample is exactly one input sample
};

/// Weights for output samples at continuous input indices u_j = start + j * step, j = 0..count-1.
/// `step` > 1 downsamples: with `antialias` the kernel is stretched by `step` (unless it is
/// Nearest).
AxisWeights MakeAxisWeights(Kernel kernel, double start, double step, int count,
                            bool antialias = true);

/// The part of an axis of `n` samples that output samples [first, first + count) of `weights`
/// read: input samples [Lo, Hi], with those output samples' weights re-indexed to a buffer that
/// starts at Lo. ResampleAxis on that part of the axis gives the same values, bit for bit, as on
/// the whole axis, and so does ResampleAxis on any part that contains it (First shifted to that
/// part's start): where the taps mirror about an end sample, the part reaches to that end.
/// `whole` keeps the whole axis (one that the B-spline prefilter runs along). A count of 0 reads
/// nothing (Hi < Lo).
struct AxisPart
{
  AxisWeights Weights;
  int Lo = 0;
  int Hi = -1;
};
AxisPart PartOfAxis(const AxisWeights& weights, int n, int first, int count, bool whole);

/// Resample a volume (x fastest) along one axis (0, 1, 2) with the given weights; `output` must
/// hold the volume with that axis resized to the weights' count. Work items [begin, end) are done
/// (see WorkItems); callers split them over threads. Memory is walked contiguously on every axis:
/// along y and z whole rows and slices are combined, never strided lines.
void ResampleAxis(const float* input, const int dims[3], int axis, const AxisWeights& weights,
                  float* output, std::size_t begin, std::size_t end);

/// Number of independent work items of ResampleAxis: lines for x, z-slices for y, output slices for
/// z.
std::size_t WorkItems(const int dims[3], int axis, const AxisWeights& weights);

/// Turn samples into cubic B-spline coefficients along one axis, in place (mirror boundaries), so
/// that B-spline interpolation reproduces the samples. Work items [begin, end) of
/// PrefilterWorkItems are done.
void BSplinePrefilterAxis(float* volume, const int dims[3], int axis, std::size_t begin,
                          std::size_t end);

/// Number of independent work items of BSplinePrefilterAxis: lines for x, z-slices for y, rows of
/// the xy plane for z.
std::size_t PrefilterWorkItems(const int dims[3], int axis);

/// Number of lines along `axis` (the product of the other two dimensions).
std::size_t LineCount(const int dims[3], int axis);
} // namespace af
