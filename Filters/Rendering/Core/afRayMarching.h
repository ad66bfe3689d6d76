/**
 * @file afRayMarching.h
 * @brief The fused path of a new view: each ray of a perspective pyramid marched through the
 * volume itself, its samples interpolated, classified and composited with the "over" operator as
 * they are reached, front to back, without a materialised pyramid.
 *
 * The rays, depths and samples are the pyramid's own (afPerspectivePyramid.h): sample k of pixel
 * (i, j) is read at the continuous index SliceIndexMap(k) (i, j, 0, 1) with the linear kernel,
 * exactly as ResamplePyramidSlices computes it, and composited with the arithmetic of the plain
 * kernel (afPlainCompositing.h) or of the Additive mode (afOverCompositing.h). So the image equals
 * Over Projection of Perspective Pyramid on the same settings (tested to 1e-6), while a new view
 * costs only the samples that can change the image:
 * - a ray starts and ends where it enters and leaves the volume (when the outside fill is
 *   transparent under the transfer function);
 * - a ray stops once its transmittance falls below the termination threshold;
 * - a ray crosses bricks of 8 x 8 x 8 voxels whose value range the transfer function maps to zero
 *   extinction in one step (the brick map holds each brick's minimum and maximum, rebuilt only
 *   when the volume changes; which bricks are empty is decided per transfer function). Skipped
 *   samples are exactly those that would add nothing, so skipping does not change the image.
 *
 * Every pixel depends only on its own ray: any split of the rows over threads gives the same image.
 *
 * @warning Only what the materialised path computes per sample can be fused: the linear kernel,
 * no antialiasing low-pass or supersampled slices, no feather; one variable classified by its
 * table (Colour Opacity, Opacity Only) or Additive; no mattes, masks, pre-integration or shading.
 * CheckMarch says which of these a setting needs, and the caller then warps the pyramid instead.
 */
#pragma once

#include "afOverCompositing.h"

#include <array>
#include <string>
#include <vector>

namespace af
{
/// Each brick's value range: brick (a, b, c) holds the samples whose index floors lie in
/// [8a, 8a + 7] x [8b, 8b + 7] x [8c, 8c + 7], and so it spans the voxels their linear taps read,
/// [8a, 8a + 8] (clipped to the volume) on each axis.
struct BrickMap
{
  static constexpr int Size = 8; ///< voxels a side
  std::array<int, 3> Bricks{ 0, 0, 0 };
  std::vector<float> Minimum, Maximum; ///< per brick, x fastest
};

/// The brick map of a volume (its voxels x fastest). NaN voxels make a brick's range NaN, which
/// is never skipped.
BrickMap BuildBrickMap(const float* voxels, const GridGeometry& volume);

/// "" when a pyramid of these settings can be marched (the fused path gives its image), else the
/// setting that needs the materialised pyramid.
std::string CheckMarch(const PyramidGeometry& pyramid, const PyramidParams& pyramidParams,
                       const CompositeParams& composite);

/// One rendering by ray marching: what every row shares (the slices' index maps, the rays' table,
/// which bricks are empty), made once; Rows() may then run on many threads.
class RayMarch
{
public:
  /// `voxels` and `bricks` are the volume's (BuildBrickMap of it); `tables` PrepareComposite's of
  /// `composite`. All must outlive this object. Call CheckMarch and CheckComposite first.
  RayMarch(const float* voxels, const GridGeometry& volume, const BrickMap& bricks,
           const PyramidGeometry& pyramid, const PyramidParams& pyramidParams,
           const CompositeParams& composite, const CompositeTables& tables);

  /// Render pyramid rows [rowBegin, rowEnd) into `image` (pyramid.Width() x pyramid.Height()
  /// pixels of CompositeComponents(mode) floats, as CompositeRows writes it). Returns the number of
  /// samples interpolated, for benchmarks.
  std::size_t Rows(int rowBegin, int rowEnd, float* image) const;

  /// The share of bricks the transfer function leaves empty (0..1).
  double EmptyBrickShare() const;

private:
  /// The value of pixel (i, j)'s sample on slice k, as ResamplePyramidSlices computes it; `row`
  /// holds one slice row of scratch for the general resampler at the volume's border.
  float Sample(int i, int j, int k, const double x[3], std::vector<float>& row) const;
  /// Whether the brick of an interior sample with index floors f is empty.
  bool EmptyBrick(const int f[3]) const;
  void Ray(int i, int j, std::vector<float>& row, float* out, std::size_t& samples) const;

  const float* Voxels;
  GridGeometry Volume;
  const BrickMap& Bricks;
  PyramidGeometry Pyramid;
  PyramidParams Params;
  const CompositeParams& Composite;
  std::vector<Mat4> Maps; ///< SliceIndexMap of each slice
  Mat3 Minv;
  // The plain kernel's table and where its extinction is zero.
  const float* Packed = nullptr;
  int Entries = 0;
  float Lowest = 0.0f, ToIndex = 0.0f, ZeroBelow = 0.0f, ZeroFrom = 0.0f;
  bool FillVisible = true; ///< samples outside the volume (the fill) add to the image
  std::vector<unsigned char> Empty; ///< per brick: the transfer function maps its range to zero
};
} // namespace af
