/**
 * @file afCompositeRows.h
 * @brief The phases of CompositeRows (afOverCompositing.h) that the plain loop
 * (afPlainCompositing.h) does not do, one function per mode: the additive line integral, and the
 * over modes in double precision (mattes, the mask, gradients and shading, pre-integration, two
 * variables); and the pyramid's rays they share. Internal to afOverCompositing.cxx.
 */
#pragma once

#include "afOverCompositing.h"

#include <vector>

namespace af
{
/// The pixel-independent parts of a pyramid's rays: M^-1, M^T, the source, the depths.
struct RayGeometry
{
  Mat3 Minv, Mt;
  Vec3 Source;
  double DepthStep;
  std::vector<double> Depths;

  explicit RayGeometry(const PyramidGeometry& pyramid);
};

/// PyramidGradient with the rays made once.
Vec3 PyramidGradient(const float* samples, const PyramidGeometry& pyramid, const RayGeometry& ray,
                     int ii, int jj, int k);

/// Additive: the line integral of (scalar + AdditiveOffset) ds along the rays of pyramid rows
/// [rowBegin, rowEnd), over the samples inside the volume when its grid is given, leaving out
/// samples with no value (NaN, where the warp read a NaN voxel); one float a pixel.
void AdditiveRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
                  int rowBegin, int rowEnd, float* image);

/// The over modes of pyramid rows [rowBegin, rowEnd) in double precision, for any parameters;
/// premultiplied RGBA a pixel.
void OverModeRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
                  const CompositeTables& tables, double gradientScale, int rowBegin, int rowEnd,
                  float* image);
} // namespace af
