/**
 * @file afPhantomVolume.h
 * @brief Simulated CT/MR acquisition of the phantom: slice geometry (with gantry tilt) and
 * sampling.
 *
 * Scanner coordinates are DICOM patient coordinates (LPS, mm). Slices are stacked along the table
 * (scanner z for axial); a gantry tilt rotates each slice plane about its column (i) axis while the
 * stack still steps along the table, so the grid is sheared: the direction matrix's third column is
 * the table axis, not the slice normal. Each voxel averages the phantom over its pixel footprint
 * and the slice thickness (a rectangular slice profile along the slice normal), sampled finely only
 * where a surface passes near the voxel.
 */
#pragma once

#include "afPhantomScene.h"

#include <array>
#include <cstdint>
#include <string>

namespace af
{
enum class SliceOrientation
{
  Axial = 0,
  Coronal = 1,
  Sagittal = 2
};

struct AcquisitionParams
{
  Modality Imaging = Modality::CT;
  SliceOrientation Orientation = SliceOrientation::Axial;
  std::array<int, 2> SliceDimensions{ 256, 256 }; ///< columns (i), rows (j)
  std::array<double, 2> PixelSpacing{ 1.0, 1.0 }; ///< mm along i and j
  int NumberOfSlices = 64;
  double SliceSpacing = 2.0;            ///< mm between slice centres, along the table
  double SliceThickness = 2.0;          ///< mm, along the slice normal
  double GantryTilt = 0.0;              ///< degrees about the i axis, |tilt| <= 45, axial only
  Vec3 FrameRotation = Vec3::Zero();    ///< degrees, scannerFromFrame rotation (x, then y, then z)
  Vec3 FrameTranslation = Vec3::Zero(); ///< mm, scannerFromFrame translation
  int PartialVolumeSamples = 2;         ///< samples per pixel axis near surfaces, 1..8
  double NoiseStandardDeviation = 0.0;  ///< in image units (HU or a.u.)
  std::uint64_t Seed = 1;
};

/// Empty when the parameters make sense, else a message that says what to fix.
std::string ValidateAcquisition(const AcquisitionParams& params);

struct VolumeGeometry
{
  std::array<int, 3> Dimensions{ 0, 0, 0 };
  Vec3 Spacing = Vec3::Ones();       ///< mm along i, j, k (k: the table step)
  Vec3 Origin = Vec3::Zero();        ///< scanner mm of voxel (0, 0, 0)
  Mat3 Direction = Mat3::Identity(); ///< unit columns: i, j and the table step (sheared if tilted)
  Vec3 SliceNormal = Vec3::UnitZ();  ///< unit normal of the slice planes
  Mat4 ScannerFromFrame = Mat4::Identity();
  Mat4 FrameFromScanner = Mat4::Identity();

  /// Scanner mm of a continuous index.
  Vec3 ScannerFromIndex(double i, double j, double k) const
  {
    return this->Origin + this->Direction * Vec3(i * Spacing[0], j * Spacing[1], k * Spacing[2]);
  }
  /// The step between slice centres (mm vector).
  Vec3 SliceStep() const { return this->Direction.col(2) * this->Spacing[2]; }
};

/// The grid is centred on the scanner origin. Call ValidateAcquisition first.
VolumeGeometry MakeVolumeGeometry(const AcquisitionParams& params);

/// Sample slices [kBegin, kEnd) into full-volume arrays (index i + nx * (j + ny * k)).
/// Thread-safe for disjoint slice ranges; the result does not depend on how slices are split.
void SampleVolumeSlices(const PhantomScene& scene, const VolumeGeometry& geometry,
                        const AcquisitionParams& params, int kBegin, int kEnd, float* intensity,
                        std::uint8_t* labels);
} // namespace af
