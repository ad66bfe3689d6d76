/**
 * @file afAngiogramDicom.h
 * @brief The ITK/GDCM side of reading a projection radiograph (XA, RF, CR, DX): header and frames.
 *
 * A bridge file: it includes ITK and GDCM for vtkAFAngiogramReader, which does not. A file
 * reaches GDCM only after AngioFusion's own header scan (Readers/Common/Core/afDicomScan.h, shared
 * with the Medical Volume Reader) has read it up to the pixel data and, for uncompressed data,
 * found every pixel in the file: Debian's GDCM asserts (aborts the process) on some malformed
 * files. Kept free of Eigen on purpose: ITK 5.2 bundles its own Eigen, which must not meet the
 * system Eigen in one translation unit.
 */
#pragma once

#include "afAngiogramMetadata.h"

#include <string>
#include <vector>

namespace af
{
struct AngiogramDicomHeader
{
  int Columns = 0, Rows = 0, Frames = 1;
  std::string Modality, SopClassUid, PhotometricInterpretation;
  bool Compressed = false;     ///< encapsulated pixel data
  bool FitsUnsigned16 = false; ///< decoded values are unsigned integers of at most 16 bits
  DicomAngiogramTags Tags;
  std::vector<std::string> Warnings; ///< what the reader cannot honour (per-frame angles, ...)
};

/// True for the SOP classes this reader accepts (XA, XRF, CR, DX, secondary capture, and their
/// enhanced and multi-frame variants); by modality (XA, RF, CR, DX) when the class is not given.
bool IsProjectionRadiograph(const std::string& sopClassUid, const std::string& modality);

/// The header of a single-component image file; false (with what to fix) otherwise.
bool ReadAngiogramDicomHeader(const std::string& path, AngiogramDicomHeader& header,
                              std::string& error);

/// Decode frame `frame` (0-based) into `pixels` (columns x rows, row 0 first), as float.
bool ReadAngiogramDicomFrame(const std::string& path, const AngiogramDicomHeader& header, int frame,
                             std::vector<float>& pixels, std::string& error);
} // namespace af
