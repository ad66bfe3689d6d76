/**
 * @file afDicomPixelChecks.h
 * @brief The header scan's checks of a data set's pixel data (afDicomScan.h): its declared length,
 * the pixel attributes GDCM fails on, the fragments of compressed data and what follows the pixel
 * data. Internal to the afDicom core.
 */
#pragma once

#include "afDicomElements.h"

#include <functional>
#include <string>
#include <vector>

namespace af
{
namespace dicom
{
/// Reads `n` bytes of the file from byte `pos` into `out`; false when they are not all there.
using ReadRange =
  std::function<bool(unsigned long long pos, std::size_t n, std::vector<unsigned char>& out)>;

/// Why the native PixelData's declared length cannot be read as the image the header describes
/// (beyond the end of the file, or not rows x columns x frames x samples x bits / 8), the entry
/// then refused; "" when it can.
std::string CheckPixelDataLength(DicomScanEntry& entry, const std::string& path);

/// Why the image attributes would make a toolkit fail (a SamplesPerPixel other than 1, 3 or 4, a
/// pixel layout GDCM cannot decode, a PALETTE COLOR image), the entry then refused; "" when they
/// do not.
std::string CheckImageAttributes(DicomScanEntry& entry, const std::string& path);

/// Why what follows the data set's pixel data cannot be read (compressed fragments cut short or
/// malformed, an RLE segment count that does not fit, an element after the pixel data cut
/// short), the entry then refused; "" when it can. `read` reads any part of the file.
std::string CheckAfterPixelData(const ReadRange& read, const Parser& parser, DicomScanEntry& entry,
                                const std::string& path);
} // namespace dicom
} // namespace af
