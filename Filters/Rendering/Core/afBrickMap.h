/**
 * @file afBrickMap.h
 * @brief A volume cut into bricks of 8^3 voxels for ray marching (afRayMarching.h): each brick's
 * value range, against which a transfer function says the brick is empty, and the voxels (and
 * optionally their gradients) held brick by brick, so that a sample's taps are contiguous whatever
 * the direction of the ray.
 */
#pragma once

#include "afGridGeometry.h"

#include <array>
#include <cstddef>
#include <vector>

namespace af
{
/// Each brick's value range: brick (a, b, c) holds the samples whose index floors lie in
/// [8a, 8a + 7] x [8b, 8b + 7] x [8c, 8c + 7], and so it spans the voxels their linear taps read,
/// [8a, 8a + 8] (clipped to the volume) on each axis.
///
/// It also holds the volume's voxels brick by brick, each brick's 9 x 9 x 9 voxels (its own and the
/// next brick's first layer) contiguous: a sample's eight taps then lie in one brick, and the
/// samples of neighbouring rays on neighbouring slices in a few kilobytes, whatever the direction
/// of the rays (the volume's own x-fastest layout puts a step along z 256 kB away).
struct BrickMap
{
  static constexpr int Size = 8;   ///< voxels a side
  static constexpr int Shift = 3;  ///< log2(Size)
  static constexpr int Stored = 9; ///< voxels a side held per brick (Size + 1)
  std::array<int, 3> Bricks{ 0, 0, 0 };
  std::vector<float> Minimum, Maximum; ///< per brick, x fastest
  std::vector<float> Voxels;           ///< Stored^3 per brick, bricks and voxels x fastest
  std::vector<float> Gradients;        ///< optional: 3 per stored voxel (AddBrickedGradients)
  /// Where the voxel of index floors f (all in [0, n - 2]) lies in Voxels; its neighbour along x,
  /// y, z is 1, Stored, Stored^2 further.
  std::size_t At(const int f[3]) const
  {
    return this->BrickOf(f) * (Stored * Stored * Stored) + (f[0] & (Size - 1)) +
      Stored * (f[1] & (Size - 1)) + Stored * Stored * (f[2] & (Size - 1));
  }
  /// The brick of a sample with index floors f (all in [0, n - 2]).
  std::size_t BrickOf(const int f[3]) const
  {
    return (static_cast<std::size_t>(f[2] >> Shift) * this->Bricks[1] + (f[1] >> Shift)) *
      this->Bricks[0] +
      (f[0] >> Shift);
  }
};

/// The brick map of a volume (its voxels x fastest). NaN voxels make a brick's range NaN, which
/// is never skipped.
BrickMap BuildBrickMap(const float* voxels, const GridGeometry& volume);

/// Linear interpolation of an interior sample (continuous index x, all its floors f in
/// [0, n - 2]) from the bricks: the same arithmetic, and so the same value, as the pyramid's
/// linear slice resampler reading the volume itself.
float InterpolateBricked(const BrickMap& bricks, const int f[3], const double x[3]);

/// Whether this processor runs InterpolateBricked8 (AVX2) on these bricks (32-bit offsets).
bool BrickedVectorKernel(const BrickMap& bricks);

/// Eight interior samples of a slice row (RunInside(volume, row, step, i, 8, 0)): indices row + i step for pixels i .. i + 7 (double),
/// written to out[0 .. 7], each equal to InterpolateBricked's (AVX2 without FMA: the same products
/// and sums in the same order). Call only where BrickedVectorKernel says so.
void InterpolateBricked8(const BrickMap& bricks, const double row[3], const double step[3], int i,
                         float* out);

/// Hold the volume's gradients (VolumeGradients of it: 3 floats per voxel, per index step) in the
/// bricks' layout too, for Shaded: a sample's gradient then comes from the taps its value came
/// from.
void AddBrickedGradients(BrickMap& map, const float* gradient, const GridGeometry& volume);

/// The gradient (per index step, as stored) of an interior sample at continuous index x (its
/// floors f, all in [0, n - 2]) from the bricked gradients, trilinear in double: out[0 .. 2].
void InterpolateBrickedGradient(const BrickMap& bricks, const int f[3], const double x[3],
                                double out[3]);

} // namespace af
