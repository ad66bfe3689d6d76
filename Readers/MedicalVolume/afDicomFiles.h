/**
 * @file afDicomFiles.h
 * @brief The ITK/GDCM side of DICOM reading: series listing, per-file headers, pixel decoding.
 *
 * A bridge file: it includes ITK and GDCM for vtkAFMedicalVolumeReader, which does not. The
 * header scan and the "DICM" check it relies on are afDicom's (Readers/Common/Core/afDicomScan.h).
 *
 * Kept free of Eigen on purpose: ITK 5.2 bundles its own Eigen, which must not meet the system
 * Eigen the rest of AngioFusion uses in one translation unit.
 */
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace af
{
struct DicomSeriesInfo
{
  std::string Uid;         ///< identifier of the series within its folder
  std::string Description; ///< modality, description and size, for people
  std::vector<std::string> Files;
};

/// What one file's header says about its place in the scanner (LPS mm).
struct DicomFileHeader
{
  std::string File;
  bool HasPositionAndOrientation = false;
  double Origin[3] = { 0, 0, 0 };  ///< first pixel (ImagePositionPatient)
  double Direction[3][3] = {};     ///< columns as ITK gives them: row, column, frame axis
  double Spacing[3] = { 1, 1, 1 }; ///< columns, rows, frames
  int Dimensions[3] = { 0, 0, 1 }; ///< columns, rows, frames
  double SliceThickness = 0.0;
  std::string Modality, SeriesDescription, SeriesInstanceUid;
  double RescaleSlope = 1.0, RescaleIntercept = 0.0;
};

/// The image series in a folder (none, with a message, is a failure). `skipped` gets a message
/// for each DICOM file of the folder that was left out as malformed or refused.
bool ListDicomSeries(const std::string& folder, std::vector<DicomSeriesInfo>& series,
                     std::string& error, std::vector<std::string>* skipped = nullptr);

/// One file's header; fails when it is not a single-component DICOM image.
bool ReadDicomFileHeader(const std::string& file, DicomFileHeader& header, std::string& error);

/// Decode the files in order into `voxels` (already sized), rescaled to float. `progress` (if set)
/// gets the fraction done after each file and returns false to stop.
bool ReadDicomPixels(const std::vector<std::string>& files, std::size_t pixelsPerFrame,
                     std::vector<float>& voxels, std::string& error,
                     const std::function<bool(double)>& progress);
} // namespace af
