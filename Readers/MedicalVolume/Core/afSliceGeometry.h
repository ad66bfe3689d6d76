/**
 * @file afSliceGeometry.h
 * @brief The grid of a stack of DICOM slices, from each slice's position and orientation.
 *
 * Slices are sorted by their ImagePositionPatient along the slice normal (row x column cosines).
 * The grid's third axis is the mean step between slice positions, which differs from the normal
 * when the gantry was tilted: the tilt is the angle between the two (thesis 4.3.1), derived from
 * positions and orientations only, never from the vendor's gantry-tilt tag.
 */
#pragma once

#include "afRigidTransform.h"

#include <array>
#include <string>
#include <vector>

namespace af
{
struct SliceHeader
{
  std::string File;
  Vec3 Position = Vec3::Zero();      ///< ImagePositionPatient, LPS mm (centre of the first pixel)
  Vec3 RowDirection = Vec3::UnitX(); ///< first three ImageOrientationPatient values
  Vec3 ColumnDirection = Vec3::UnitY(); ///< last three ImageOrientationPatient values
  double ColumnSpacing = 1.0;           ///< mm between columns (PixelSpacing[1])
  double RowSpacing = 1.0;              ///< mm between rows (PixelSpacing[0])
  int Columns = 0, Rows = 0;
  double SliceThickness = 0.0; ///< mm, 0 when absent
};

struct StackGeometry
{
  std::vector<std::string> Files; ///< in grid order (increasing position along the normal)
  std::array<int, 3> Dimensions{ 0, 0, 0 };
  Vec3 Origin = Vec3::Zero();        ///< the first slice's position
  Vec3 Spacing = Vec3::Ones();       ///< columns, rows, |step|
  Mat3 Direction = Mat3::Identity(); ///< columns: row direction, column direction, step / |step|
  Vec3 Normal = Vec3::UnitZ();       ///< row x column
  Vec3 Step = Vec3::UnitZ();         ///< mean step between consecutive slices, mm
  double TiltDegrees = 0.0;          ///< angle between Step and Normal
  std::vector<std::string> Warnings;
};

/// Sort and check a stack of single-frame slices and compute its grid. Fails with a message naming
/// the slices at fault when they differ in orientation, size or pixel spacing, when two share a
/// position, or when slices are missing (a step more than 1.5 times the median step); warns when
/// steps vary by more than 1% of the median.
bool ComputeStackGeometry(std::vector<SliceHeader> slices, StackGeometry& geometry,
                          std::string& error);
} // namespace af
