/**
 * @file vtkAFAngiogramPixels.h
 * @brief The one-component pixel array of a 2D angiogram, as the filters that search angiograms
 * read it (internal to the module).
 */
#pragma once

#include <string>
#include <vector>

class vtkDataArray;
class vtkImageData;

namespace afvtk
{
/// Copy the pixels of `image` (2D vtkImageData, one slice, at least 2 x 2) from `chosen` (the
/// array the user selected, may be null), else the point array `fallback`, else the active
/// scalars, into `pixels` (row-major, width x height). "" on success, else what to fix.
std::string ReadAngiogramPixels(vtkImageData* image, vtkDataArray* chosen, const char* fallback,
                                std::vector<float>& pixels, int& width, int& height);
} // namespace afvtk
