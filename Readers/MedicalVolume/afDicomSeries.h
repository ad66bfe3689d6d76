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

/// Decode the pixels of a series whose geometry ReadDicomGeometry computed: its slices
/// [firstSlice, firstSlice + slices) into Voxels, all of them for slices < 0. Only those slices'
/// files are read (a multi-frame file is read whole and its other frames dropped).
bool ReadDicomVoxels(DicomVolume& volume, std::string& error,
                     const std::function<bool(double)>& progress = {}, int firstSlice = 0,
                     int slices = -1);
} // namespace af
