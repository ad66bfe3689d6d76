/**
 * @file vtkAFRenderingCamera.h
 * @brief The camera of an angiogram for the rendering filters (its projection matrix and the
 * detector's size in pixels), internal to the module. A pyramid's own geometry is read with
 * vtkAFPyramidRecord.h.
 */
#pragma once

#include "afProjection.h"

#include <string>

class vtkDataObject;
class vtkImageData;

namespace afvtk
{
/// P (afvtk::ReadProjectionMatrix) and the image size of `camera`: the dimensions of a vtkImageData
/// (an angiogram carrying its ProjectionMatrix), else "ImageSize" (2 values) in a table column or
/// the field data (Angiogram Camera's outputs); `size` is left as it is when neither is present.
/// "" or what to fix.
std::string ReadRenderingCamera(vtkDataObject* camera, af::Mat34& P, int size[2]);
} // namespace afvtk
