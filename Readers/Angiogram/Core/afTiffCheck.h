/**
 * @file afTiffCheck.h
 * @brief Checks that a TIFF file is one the Angiogram Reader can decode before vtkTIFFReader
 * (libtiff) sees it: libtiff falls back to an RGBA conversion for what it cannot decode (an
 * unknown compression, say), which would reach the reader as "a colour image".
 *
 * The check walks the chain of image file directories (IFDs, one per page; offsets within the
 * file, no loops, at most 4096 pages), reads each page's size, samples, bits, compression,
 * photometric interpretation and sample format, and requires its strips or tiles to lie inside
 * the file (all the bytes an uncompressed page needs). Little- and big-endian classic TIFF;
 * BigTIFF is refused.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace af
{
struct TiffHeader
{
  std::uint32_t Width = 0, Height = 0; ///< of the first page, pixels
  int BitsPerSample = 1;               ///< 8, 16 or 32
  int SamplesPerPixel = 1;             ///< 1 grey, 3 RGB (accepted when R = G = B), 2/4 with alpha
  int Compression = 1;  ///< TIFF code: 1 none, 5 LZW, 7 JPEG, 8/32946 Deflate, 32773 PackBits
  int Photometric = 1;  ///< 0 white is zero, 1 black is zero, 2 RGB
  int SampleFormat = 1; ///< 1 unsigned, 2 signed, 3 IEEE float
  int Pages = 0;
};

/// Check a TIFF held in memory; `name` names it in messages. Pages whose decoded samples would
/// exceed `maximumBytes` together are refused.
bool CheckTiffBytes(const std::vector<unsigned char>& bytes, const std::string& name,
                    TiffHeader& header, std::string& error,
                    std::uint64_t maximumBytes = std::uint64_t(4) << 30);

/// Read and check a TIFF file.
bool CheckTiffFile(const std::string& path, TiffHeader& header, std::string& error,
                   std::uint64_t maximumBytes = std::uint64_t(4) << 30);
} // namespace af
