#include "afAffineResample.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

namespace af
{
namespace
{
// A continuous index closer than this to a whole index is that index, so that identity maps and
// quarter turns hit the samples exactly (1e-9 voxel is far below float resolution of any value).
constexpr double SnapTolerance = 1e-9;
// Samples this close (in voxels) beyond the half-voxel border still count as inside.
constexpr double EdgeTolerance = 1e-6;

template <Kernel K>
constexpr int TapCount()
{
  return K == Kernel::Nearest ? 1 : (K == Kernel::Linear ? 2 : 4);
}

// floor() for |u| < 2^31 without a library call (the default x86-64 target has no SSE4.1 round).
inline int Floor(double u)
{
  const int i = static_cast<int>(u);
  return i - (u < i ? 1 : 0);
}

// The weights of one axis at continuous index u (within [-0.5, n - 0.5]); returns the first tap.
template <Kernel K>
inline int KernelWeights(double u, double* weight)
{
  if constexpr (K == Kernel::Nearest)
  {
    // Round half up, as MakeAxisWeights does.
    weight[0] = 1.0;
    return Floor(u + 0.5);
  }
  const int whole = Floor(u);
  const double t = u - whole;
  if constexpr (K == Kernel::Linear)
  {
    weight[0] = 1.0 - t;
    weight[1] = t;
    return whole;
  }
  else if constexpr (K == Kernel::CubicBSpline)
  {
    const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    weight[0] = s * s * s / 6.0;
    weight[1] = (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0;
    weight[2] = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0;
    weight[3] = t3 / 6.0;
    return whole - 1;
  }
  else
  {
    // Catmull-Rom, a = -0.5.
    const double t2 = t * t, t3 = t2 * t;
    weight[0] = 0.5 * (-t + 2.0 * t2 - t3);
    weight[1] = 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3);
    weight[2] = 0.5 * (t + 4.0 * t2 - 3.0 * t3);
    weight[3] = 0.5 * (t3 - t2);
    return whole - 1;
  }
}

// Input offsets of the taps of one axis (samples times stride), mirrored at the ends; nearest
// clamps instead, since its border half-voxels belong to the end samples.
template <Kernel K>
inline void TapOffsets(int first, int n, std::size_t stride, std::size_t* offset)
{
  if constexpr (K == Kernel::Nearest)
  {
    offset[0] = static_cast<std::size_t>(std::clamp(first, 0, n - 1)) * stride;
  }
  else
  {
    for (int a = 0; a < TapCount<K>(); ++a)
    {
      offset[a] = static_cast<std::size_t>(MirrorIndex(first + a, n)) * stride;
    }
  }
}

/// One sample at continuous index u (snapped in place to a whole index within SnapTolerance):
/// the fill outside the half-voxel border, else the kernel's weighted taps summed in double,
/// mirrored at the ends.
template <Kernel K>
inline float SampleAt(const float* input, const int n[3], const std::size_t stride[3], double u[3],
                      float fill)
{
  constexpr int taps = TapCount<K>();
  for (int a = 0; a < 3; ++a)
  {
    if (!(u[a] >= -0.5 - EdgeTolerance && u[a] <= n[a] - 0.5 + EdgeTolerance))
    {
      return fill;
    }
  }
  double w[3][taps];
  int first[3];
  bool interior = true;
  for (int a = 0; a < 3; ++a)
  {
    const int nearest = Floor(u[a] + 0.5);
    if (std::abs(u[a] - nearest) < SnapTolerance)
    {
      u[a] = nearest;
    }
    first[a] = KernelWeights<K>(u[a], w[a]);
    interior = interior && first[a] >= 0 && first[a] + taps <= n[a];
  }
  double sum = 0.0;
  if (interior)
  {
    // All taps inside: walk them from one base pointer.
    const float* base = input + first[0] + first[1] * stride[1] + first[2] * stride[2];
    for (int c = 0; c < taps; ++c)
    {
      double sy = 0.0;
      for (int b = 0; b < taps; ++b)
      {
        const float* row = base + c * stride[2] + b * stride[1];
        double sx = 0.0;
        for (int a = 0; a < taps; ++a)
        {
          sx += w[0][a] * row[a];
        }
        sy += w[1][b] * sx;
      }
      sum += w[2][c] * sy;
    }
  }
  else
  {
    std::size_t at[3][taps];
    for (int a = 0; a < 3; ++a)
    {
      TapOffsets<K>(first[a], n[a], stride[a], at[a]);
    }
    for (int c = 0; c < taps; ++c)
    {
      double sy = 0.0;
      for (int b = 0; b < taps; ++b)
      {
        const float* row = input + at[2][c] + at[1][b];
        double sx = 0.0;
        for (int a = 0; a < taps; ++a)
        {
          sx += w[0][a] * row[at[0][a]];
        }
        sy += w[1][b] * sx;
      }
      sum += w[2][c] * sy;
    }
  }
  return static_cast<float>(sum);
}

template <Kernel K>
void ResampleRange(const float* input, const GridGeometry& in, const GridGeometry& out,
                   const Mat4& indexMap, float fill, std::size_t begin, std::size_t end,
                   float* output)
{
  const int n[3] = { in.Dimensions[0], in.Dimensions[1], in.Dimensions[2] };
  const std::size_t stride[3] = { 1, static_cast<std::size_t>(n[0]),
                                  static_cast<std::size_t>(n[0]) * n[1] };
  const std::size_t ox = out.Dimensions[0], oy = out.Dimensions[1];
  const Vec3 stepI = indexMap.block<3, 1>(0, 0);
  const Vec3 stepJ = indexMap.block<3, 1>(0, 1);
  const Vec3 stepK = indexMap.block<3, 1>(0, 2);
  const Vec3 offset = indexMap.block<3, 1>(0, 3);
  std::size_t voxel = begin;
  while (voxel < end)
  {
    // Each row starts from its own (j, k) and each sample from its own i: no sum runs along the
    // row, so the result does not depend on where [begin, end) starts.
    const std::size_t i0 = voxel % ox;
    const std::size_t j = (voxel / ox) % oy;
    const std::size_t k = voxel / (ox * oy);
    const Vec3 rowStart = offset + static_cast<double>(j) * stepJ + static_cast<double>(k) * stepK;
    const std::size_t rowEnd = std::min(end, voxel - i0 + ox);
    for (std::size_t i = i0; voxel < rowEnd; ++voxel, ++i)
    {
      double u[3];
      for (int a = 0; a < 3; ++a)
      {
        u[a] = rowStart[a] + static_cast<double>(i) * stepI[a];
      }
      output[voxel] = SampleAt<K>(input, n, stride, u, fill);
    }
  }
}
} // namespace

Mat4 InputIndexFromOutputIndex(const GridGeometry& in, const GridGeometry& out,
                               const Mat4& inputFromOutput)
{
  // u = (D_in S_in)^-1 (A (o_out + D_out S_out i) + t - o_in): the origins meet in physical space
  // (A o_out + t - o_in is a small vector when the volumes overlap) before any scaling.
  const Mat3 A = inputFromOutput.topLeftCorner<3, 3>();
  const Vec3 t = inputFromOutput.topRightCorner<3, 1>();
  const Mat3 indexFromPhysical = (in.Direction * in.Spacing.asDiagonal()).inverse();
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = indexFromPhysical * A * out.Direction * out.Spacing.asDiagonal();
  m.topRightCorner<3, 1>() = indexFromPhysical * ((A * out.Origin - in.Origin) + t);
  return m;
}

std::string CheckAffine(const Mat4& m, const std::string& what)
{
  std::ostringstream msg;
  if (!m.allFinite())
  {
    msg << what << " has entries that are not finite (NaN or infinity); give a finite 4x4 matrix";
    return msg.str();
  }
  if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0)
  {
    msg << what << "'s last row is (" << m(3, 0) << " " << m(3, 1) << " " << m(3, 2) << " "
        << m(3, 3) << "), not (0 0 0 1); give an affine 4x4 matrix (row-major)";
    return msg.str();
  }
  const Eigen::JacobiSVD<Mat3> svd(m.topLeftCorner<3, 3>());
  const Vec3 sigma = svd.singularValues();
  if (!(sigma[0] > 0.0) || sigma[2] < 1e-12 * sigma[0])
  {
    msg << what << " is not invertible (the singular values of its 3x3 part are " << sigma[0]
        << ", " << sigma[1] << ", " << sigma[2] << "); give a matrix of full rank";
    return msg.str();
  }
  return "";
}

Mat4 InvertAffine(const Mat4& m)
{
  const Mat3 inverse = m.topLeftCorner<3, 3>().inverse();
  Mat4 result = Mat4::Identity();
  result.topLeftCorner<3, 3>() = inverse;
  result.topRightCorner<3, 1>() = -inverse * m.topRightCorner<3, 1>();
  return result;
}

std::string CheckAffineResample(const GridGeometry& inputGrid, const GridGeometry& outputGrid,
                                const Mat4& inputFromOutput, Kernel kernel)
{
  std::string error = CheckGrid(inputGrid, "the input grid");
  if (error.empty())
  {
    error = CheckGrid(outputGrid, "the output grid");
  }
  if (error.empty())
  {
    error = CheckAffine(inputFromOutput, "the transform");
  }
  if (error.empty() && kernel != Kernel::Nearest && kernel != Kernel::Linear &&
      kernel != Kernel::CubicBSpline && kernel != Kernel::CatmullRom)
  {
    error = std::string("the kernel ") + KernelName(kernel) +
      " is not available for affine resampling; choose Nearest, Linear, Cubic B-spline or "
      "Catmull-Rom";
  }
  return error;
}

float ResampleAt(const float* input, const GridGeometry& inputGrid, Kernel kernel,
                 const double u[3], float fill)
{
  const int n[3] = { inputGrid.Dimensions[0], inputGrid.Dimensions[1], inputGrid.Dimensions[2] };
  const std::size_t stride[3] = { 1, static_cast<std::size_t>(n[0]),
                                  static_cast<std::size_t>(n[0]) * n[1] };
  double x[3] = { u[0], u[1], u[2] };
  switch (kernel)
  {
    case Kernel::Nearest:
      return SampleAt<Kernel::Nearest>(input, n, stride, x, fill);
    case Kernel::Linear:
      return SampleAt<Kernel::Linear>(input, n, stride, x, fill);
    case Kernel::CubicBSpline:
      return SampleAt<Kernel::CubicBSpline>(input, n, stride, x, fill);
    case Kernel::CatmullRom:
      return SampleAt<Kernel::CatmullRom>(input, n, stride, x, fill);
    default:
      assert(false && "CheckAffineResample refuses this kernel");
      return fill;
  }
}

std::size_t VoxelCount(const GridGeometry& grid)
{
  return static_cast<std::size_t>(grid.Dimensions[0]) * grid.Dimensions[1] * grid.Dimensions[2];
}

void ResampleAffine(const float* input, const GridGeometry& inputGrid,
                    const GridGeometry& outputGrid, const Mat4& inputFromOutput, Kernel kernel,
                    float fill, std::size_t begin, std::size_t end, float* output)
{
  ResampleIndexMap(input, inputGrid, outputGrid.Dimensions,
                   InputIndexFromOutputIndex(inputGrid, outputGrid, inputFromOutput), kernel, fill,
                   begin, end, output);
}

void ResampleIndexMap(const float* input, const GridGeometry& inputGrid,
                      const std::array<int, 3>& outputDimensions, const Mat4& indexMap,
                      Kernel kernel, float fill, std::size_t begin, std::size_t end, float* output)
{
  GridGeometry outputGrid;
  outputGrid.Dimensions = outputDimensions;
  end = std::min(end, VoxelCount(outputGrid));
  switch (kernel)
  {
    case Kernel::Nearest:
      ResampleRange<Kernel::Nearest>(input, inputGrid, outputGrid, indexMap, fill, begin, end,
                                     output);
      break;
    case Kernel::Linear:
      ResampleRange<Kernel::Linear>(input, inputGrid, outputGrid, indexMap, fill, begin, end,
                                    output);
      break;
    case Kernel::CubicBSpline:
      ResampleRange<Kernel::CubicBSpline>(input, inputGrid, outputGrid, indexMap, fill, begin, end,
                                          output);
      break;
    case Kernel::CatmullRom:
      ResampleRange<Kernel::CatmullRom>(input, inputGrid, outputGrid, indexMap, fill, begin, end,
                                        output);
      break;
    default:
      assert(false && "CheckAffineResample refuses this kernel");
      break;
  }
}
} // namespace af
