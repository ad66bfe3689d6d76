/**
 * @file afRasterKind.h
 * @brief Whether a PNG or TIFF file holds a greyscale image, from its header alone: what the
 * Angiogram Reader's CanReadFile asks before it claims a file that ParaView's own image readers
 * read as well (a photo, a colour screenshot).
 */
#pragma once

#include <string>

namespace af
{
/// What an image file's header says of its samples.
enum class RasterKind
{
  Greyscale, ///< one grey value a pixel (PNG grey or grey + alpha; TIFF grey, with or without alpha)
  Colour,    ///< RGB, palette, YCbCr, CMYK, ... or a layout this check does not know
  Unreadable ///< not a PNG or TIFF, or its header is cut short or inconsistent
};

/// The kind of a PNG (its IHDR colour type) or TIFF (the first image's PhotometricInterpretation
/// and SamplesPerPixel; classic and BigTIFF, either byte order). Reads at most a few kilobytes.
RasterKind ReadRasterKind(const std::string& path);
} // namespace af
