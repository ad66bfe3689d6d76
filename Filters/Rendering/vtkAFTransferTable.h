/**
 * @file vtkAFTransferTable.h
 * @brief ParaView's colour and opacity functions sampled into the compositing's classification
 * table, for Over Projection and the "Over Composite" representation.
 */
#pragma once

#include "AngioFusionRenderingModule.h"
#include "afMaterialClassification.h"

#include <string>

class vtkPiecewiseFunction;
class vtkScalarsToColors;

namespace afvtk
{
/// `entries` evenly spaced samples of the colour function's range (the opacity function's when
/// there is no colour function, else `range` with grey and opacity ramps), opacities per
/// `unitDistance` mm. "" or what to fix (an empty or non-finite range).
ANGIOFUSIONRENDERING_EXPORT std::string MakeTransferTable(vtkScalarsToColors* colours,
                                                          vtkPiecewiseFunction* opacity,
                                                          const double range[2], int entries,
                                                          double unitDistance,
                                                          af::TransferTable& table);
} // namespace afvtk
