/**
 * @file afGridGeometry.h
 * @brief A volume's sampling grid (dimensions, origin, spacing, direction) in LPS mm, shared by
 * every capability, with its check and its 18-number record.
 *
 * Sample (i, j, k) lies at origin + direction * (spacing .* (i, j, k)) (mm): origin is the first
 * sample's centre, the direction's columns are the unit index axes. The record is the layout the
 * pyramid's field data "VolumeGrid" carries: dimensions (3), origin (3), spacing (3), then the
 * direction column by column (9).
 */
#pragma once

#include "afRigidTransform.h"

#include <array>
#include <string>
#include <vector>

namespace af
{
struct GridGeometry
{
  std::array<int, 3> Dimensions{ 0, 0, 0 };
  Vec3 Origin = Vec3::Zero();
  Vec3 Spacing = Vec3::Ones();
  Mat3 Direction = Mat3::Identity(); ///< unit columns

  /// The physical position (mm) of a continuous index.
  Vec3 PhysicalFromIndex(const Vec3& index) const
  {
    return this->Origin + this->Direction * this->Spacing.cwiseProduct(index);
  }
  /// The number of samples, in 64 bits.
  long long Count() const
  {
    return static_cast<long long>(this->Dimensions[0]) * this->Dimensions[1] * this->Dimensions[2];
  }
};

/// "" when a grid can be resampled from or into, else what to fix: dimensions >= 1, finite positive
/// spacing, a finite origin, a finite direction with |det| >= 1e-6. `what` names the grid.
std::string CheckGrid(const GridGeometry& grid, const std::string& what);

/// The eight corners of the grid's box, mm: its cells' outer faces (half a voxel beyond the
/// outermost sample centres), or those centres when endAtOuterSamples.
std::vector<Vec3> BoxCorners(const GridGeometry& grid, bool endAtOuterSamples);

/// The grid's 18-number record (see the file comment).
std::vector<double> GridRecord(const GridGeometry& grid);

/// A grid from its record; false (grid untouched) when `record` does not hold 18 finite numbers
/// with whole positive dimensions.
bool GridFromRecord(const std::vector<double>& record, GridGeometry& grid);

/// Whether two grids are the same within a relative 1e-9 in every number.
bool SameGrid(const GridGeometry& a, const GridGeometry& b);

/// Whether the samples at continuous indices row + i step, i in [first, first + count), all lie
/// `reach` voxels or more inside the grid's outer samples (by 1e-6 voxel): their floors in
/// [reach, n - 2 - reach] on every axis, so that a kernel whose taps reach `reach` voxels beyond a
/// sample's two neighbours reads inside the grid (linear: 0, cubic: 1). The index is affine in i:
/// the run's two ends decide.
bool RunInside(const GridGeometry& grid, const double row[3], const double step[3], int first,
               int count, int reach);
} // namespace af
