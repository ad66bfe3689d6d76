/**
 * @file vtkAFPyramidRecord.h
 * @brief The codec of a perspective pyramid's geometry to and from the field data of its image:
 * written once by Perspective Pyramid, read by Over Projection, the "Over Composite"
 * representation and the tests, under the names of afFieldNames.h.
 *
 * The pyramid's pixel rectangle [I0, I1] x [J0, J1] and its slice count are the image's extent;
 * everything else travels as field data: the detector camera ("ProjectionMatrix" at detector
 * pixels, "PixelStep", "ImageSize"), the depths ("PyramidDepths", far to near, and
 * "PyramidSliceSpacing"), the antialiasing ("AntialiasingSigma", "FeatherSigma", "Supersampling",
 * "PixelTent"), the warp's kernel ("PyramidInterpolation"), the source ("SourcePosition"), the
 * volume it was warped from ("VolumeGrid", "VolumeEdges") and the view's name ("ViewName").
 */
#pragma once

#include "AngioFusionCommonModule.h"

#include "afGridGeometry.h"
#include "afPyramidGeometry.h"

#include <array>
#include <string>

class vtkImageData;

namespace afvtk
{
/// What a pyramid image says of itself.
struct ANGIOFUSIONCOMMON_EXPORT PyramidRecord
{
  af::PyramidGeometry Geometry;          ///< P at the pyramid's pixels, extent, slices, blur
  std::array<int, 2> ImageSize{ 0, 0 };  ///< the detector's width and height, pixels
  std::string Interpolation;             ///< the warp's kernel ("Linear", ...); "" unknown
  bool HasVolume = false;                ///< whether Volume and VolumeEndsAtOuterSamples are known
  af::GridGeometry Volume;               ///< the grid the pyramid was warped from
  bool VolumeEndsAtOuterSamples = false; ///< where that volume ends (else half a voxel beyond)
  std::string ViewName;                  ///< the angiogram's view name; "" none

  /// The detector camera: Geometry's P at detector pixels, the image size and pixel step.
  af::DetectorCamera Detector() const;
};

/// Write the record's field data onto `pyramid` (whose extent must be the record's rectangle and
/// slices).
ANGIOFUSIONCOMMON_EXPORT void WritePyramidRecord(const PyramidRecord& record, vtkImageData* pyramid);

/// Read a pyramid's record back. "" or what to fix (no pyramid, missing or inconsistent camera,
/// depths or pixel step). Entries a pyramid of an older version lacks keep their defaults.
ANGIOFUSIONCOMMON_EXPORT std::string ReadPyramidRecord(vtkImageData* pyramid, PyramidRecord& record);
} // namespace afvtk
