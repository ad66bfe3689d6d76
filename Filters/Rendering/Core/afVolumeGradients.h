/**
 * Gradients of a volume on its own grid, for shading a perspective pyramid with the original
 * data's gradients: central differences per index step (one-sided at the faces), and their
 * trilinear interpolation at any frame point, turned into frame mm by the grid's
 * index-from-physical map A: grad_X f = A^T g.
 */
#pragma once

#include "afGridGeometry.h"

#include <array>

namespace af
{
/// Central differences of a volume on its own grid, per index step (gi, gj, gk per voxel, x
/// fastest; one-sided at the faces), for the z slices [sliceBegin, sliceEnd). `gradient` holds 3
/// floats per voxel of the whole volume.
void VolumeGradients(const float* voxels, const GridGeometry& grid, int sliceBegin, int sliceEnd,
                     float* gradient);

/// VolumeGradients interpolated trilinearly at frame points (clamped to the grid), in frame mm.
class VolumeGradientField
{
public:
  VolumeGradientField(const float* gradient, const GridGeometry& grid);
  Vec3 At(const Vec3& X) const;

private:
  const float* Gradient;
  std::array<int, 3> Dimensions;
  Mat3 A;          ///< index from physical
  Mat3 Transposed; ///< physical gradient from index gradient
  Vec3 Origin;
};
} // namespace af
