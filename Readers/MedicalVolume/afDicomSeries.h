/**
 * @file afDicomSeries.h
 * @brief A DICOM series as a volume: headers from ITK/GDCM (afDicomFiles.h), the grid from
 * AngioFusion's own stack geometry, so a gantry-tilted series keeps its sheared geometry.
 */
#pragma once

#include "afDicomFiles.h"
#include "afSliceGeometry.h"

namespace af
{
struct DicomVolume
{
  StackGeometry Geometry;
  std::vector<float> Voxels; ///< i fastest, slices in Geometry.Files order, rescaled values
  std::string Modality, SeriesDescription, SeriesInstanceUid;
  double RescaleSlope = 1.0, RescaleIntercept = 0.0;
  bool MultiFrame = false;
};

/// Read the headers of a series' files and compute its grid (no pixel data yet).
bool ReadDicomGeometry(const std::vector<std::string>& files, DicomVolume& volume,
                       std::string& error);

/// Decode the pixels of a series whose geometry ReadDicomGeometry computed.
bool ReadDicomVoxels(DicomVolume& volume, std::string& error,
                     const std::function<bool(double)>& progress = {});
} // namespace af
