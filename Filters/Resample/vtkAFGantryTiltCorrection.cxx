#include "vtkAFGantryTiltCorrection.h"

#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "afVolumeResampling.h"
#include "vtkAFPieces.h"

#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkAFGantryTiltCorrection);

// The filter computes the extent it is asked for (ParaView's pieces on MPI ranks) from the input
// slices it needs where the input gives the extents it is asked for (a reader, ParaView's sources
// and image filters); an input that AngioFusion computes whole on the first rank, or that a
// trivial producer holds, is processed whole there, where its data is.
vtkAFProcessRequestInExtentsMacro(vtkAFGantryTiltCorrection);

namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;

struct SliceShifter
{
  const float* Input;
  const af::GridGeometry& InputGrid;
  const af::TiltCorrectionPlan& Plan;
  af::Kernel Kernel;
  float Fill;
  const int* Extent;
  float* Output;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    af::CorrectTiltPiece(Input, InputGrid, Plan, Kernel, Fill, Extent,
                         Extent[4] + static_cast<int>(begin), Extent[4] + static_cast<int>(end),
                         Output);
  }
};
/// The input's field data, and what the correction did: the tilt it removed, the slice step it
/// made, and a gantry tilt of 0 now.
void WriteCorrectionFields(vtkImageData* input, const af::TiltCorrectionPlan& plan,
                           vtkImageData* output)
{
  output->GetFieldData()->PassData(input->GetFieldData());
  afvtk::AddValues(output->GetFieldData(), "CorrectedGantryTilt", &plan.TiltDegrees, 1);
  afvtk::AddValues(output->GetFieldData(), "CorrectedSliceStep", plan.Step.data(), 3);
  const double zero = 0.0;
  afvtk::AddValues(output->GetFieldData(), "GantryTilt", &zero, 1);
}
} // namespace

std::string vtkAFGantryTiltCorrection::CheckProperties() const
{
  std::ostringstream problem;
  if (this->Interpolation < NEAREST || this->Interpolation > WINDOWED_SINC)
  {
    problem << "Interpolation must be 0 (nearest) to 4 (windowed sinc), got "
            << this->Interpolation;
  }
  else if (this->OutputExtent < KEEP_GRID || this->OutputExtent > PAD_TO_DATA)
  {
    problem << "OutputExtent must be 0 (keep grid), 1 (crop to data) or 2 (pad to data), got "
            << this->OutputExtent;
  }
  else if (!this->FillWithMinimum && !std::isfinite(this->FillValue))
  {
    problem << "FillValue must be finite; set a value or turn FillWithMinimum on";
  }
  return problem.str();
}

vtkAFGantryTiltCorrection::vtkAFGantryTiltCorrection()
{
  afvtk::UseThreadedBackend();
}

int vtkAFGantryTiltCorrection::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                                  vtkInformationVector* outputs)
{
  af::GridGeometry grid;
  if (!afvtk::GridFromInformation(inputs[0]->GetInformationObject(0), grid))
  {
    return 1; // an empty input gives an empty output
  }
  af::TiltCorrectionPlan plan;
  std::string error;
  if (!af::PlanTiltCorrection(grid, this->UserTilt, this->TiltAngle, this->TiltAxis,
                              static_cast<af::TiltExtent>(this->OutputExtent), plan, error))
  {
    // RequestData reports it; announce the input's grid meanwhile.
    plan.Output = grid;
  }
  afvtk::SetGridInformation(outputs->GetInformationObject(0), plan.Output);
  return 1;
}

void vtkAFGantryTiltCorrection::InputSlices(int first, int last, int slices, int range[2]) const
{
  // Each output slice comes from the input slice of the same index; the fill may be the minimum
  // of the whole volume.
  range[0] = this->FillWithMinimum ? 0 : first;
  range[1] = this->FillWithMinimum ? slices - 1 : last;
}

int vtkAFGantryTiltCorrection::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                   vtkInformationVector* outputs)
{
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  if (!this->InPieces || !in->Has(SDDP::WHOLE_EXTENT()))
  {
    afvtk::RequestWholeInput(inputs); // the whole volume, on the first piece
    return 1;
  }
  // The slices this piece of the output reads, whole in their plane (all of them on one process).
  af::GridGeometry grid;
  af::TiltCorrectionPlan plan;
  std::string error;
  if (!afvtk::GridFromInformation(in, grid) ||
      !af::PlanTiltCorrection(grid, this->UserTilt, this->TiltAngle, this->TiltAxis,
                              static_cast<af::TiltExtent>(this->OutputExtent), plan, error))
  {
    afvtk::RequestWholeInput(inputs); // RequestData reports the error
    return 1;
  }
  const int* whole = in->Get(SDDP::WHOLE_EXTENT());
  const int outWhole[6] = { 0, plan.Output.Dimensions[0] - 1, 0, plan.Output.Dimensions[1] - 1,
                            0, plan.Output.Dimensions[2] - 1 };
  int asked[6];
  afvtk::AskedExtent(outputs->GetInformationObject(0), outWhole, true, asked);
  int extent[6] = { whole[0], whole[1], whole[2], whole[3], 0, -1 };
  if (asked[4] <= asked[5])
  {
    int range[2];
    this->InputSlices(asked[4], asked[5], whole[5] - whole[4] + 1, range);
    extent[4] = whole[4] + range[0];
    extent[5] = whole[4] + range[1];
  }
  afvtk::AskExtentAsOnePiece(in, extent);
  return 1;
}

int vtkAFGantryTiltCorrection::RequestData(vtkInformation* request, vtkInformationVector** inputs,
                                           vtkInformationVector* outputs)
{
  vtkImageData* input = vtkImageData::GetData(inputs[0]);
  vtkImageData* output = vtkImageData::GetData(outputs);
  output->Initialize();
  if (afvtk::EmptyPieceInput(this, "Gantry Tilt Correction", input, request, outputs))
  {
    return 1;
  }
  afvtk::VolumeInput in;
  std::string error = this->CheckProperties();
  if (error.empty())
  {
    error = afvtk::ReadVolumeInput(input, this->GetInputArrayToProcess(0, inputs), in);
  }
  af::GridGeometry grid;
  af::TiltCorrectionPlan plan;
  int held[6]; // the input slices the data holds, counted from the whole extent's start
  if (error.empty())
  {
    grid = afvtk::WholeGridOf(input, in, inputs[0]->GetInformationObject(0), held);
    af::PlanTiltCorrection(grid, this->UserTilt, this->TiltAngle, this->TiltAxis,
                           static_cast<af::TiltExtent>(this->OutputExtent), plan, error);
  }
  if (!error.empty())
  {
    vtkAFErrorMacro("Gantry Tilt Correction", error);
    return 0;
  }

  // The output samples asked of this piece (all of them on one process), from the input slices
  // they read, whole in their plane.
  const int outWhole[6] = { 0, plan.Output.Dimensions[0] - 1, 0, plan.Output.Dimensions[1] - 1,
                            0, plan.Output.Dimensions[2] - 1 };
  int extent[6];
  std::copy(outWhole, outWhole + 6, extent);
  if (this->InPieces)
  {
    afvtk::AskedExtent(outputs->GetInformationObject(0), outWhole, false, extent);
  }
  if (extent[1] < extent[0] || extent[3] < extent[2] || extent[5] < extent[4])
  {
    return 1; // nothing is asked of this piece
  }
  int range[2];
  this->InputSlices(extent[4], extent[5], grid.Dimensions[2], range);
  if (held[0] != 0 || held[1] != grid.Dimensions[0] - 1 || held[2] != 0 ||
      held[3] != grid.Dimensions[1] - 1 || held[4] > range[0] || held[5] < range[1])
  {
    vtkAFErrorMacro("Gantry Tilt Correction",
                    "the input holds only part of the slices this piece of the correction needs; "
                    "the filter upstream must give the extent it is asked for");
    return 0;
  }

  afvtk::SetImageGeometry(output, plan.Output.Dimensions.data(), plan.Output.Origin,
                          plan.Output.Spacing, plan.Output.Direction);
  output->SetExtent(extent);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(in.ArrayName.c_str());
  scalars->SetNumberOfTuples(output->GetNumberOfPoints());
  const float fill = static_cast<float>(this->FillWithMinimum ? in.Minimum : this->FillValue);
  const float* slices = in.Data +
    static_cast<std::size_t>(grid.Dimensions[0]) * grid.Dimensions[1] * (extent[4] - held[4]);
  const SliceShifter shifter{ slices,
                              grid,
                              plan,
                              static_cast<af::Kernel>(this->Interpolation),
                              fill,
                              extent,
                              scalars->GetPointer(0) };
  if (!afvtk::ParallelForWithProgress(this, extent[5] - extent[4] + 1, 0.0, 1.0, shifter))
  {
    output->Initialize();
    return 1;
  }
  output->GetPointData()->SetScalars(scalars);
  WriteCorrectionFields(input, plan, output);
  return 1;
}

void vtkAFGantryTiltCorrection::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Interpolation: " << this->Interpolation << "\n";
  os << indent << "OutputExtent: " << this->OutputExtent << "\n";
  os << indent << "UserTilt: " << this->UserTilt << "\n";
  os << indent << "TiltAngle: " << this->TiltAngle << "\n";
  os << indent << "TiltAxis: " << this->TiltAxis << "\n";
  os << indent << "FillWithMinimum: " << this->FillWithMinimum << "\n";
  os << indent << "FillValue: " << this->FillValue << "\n";
}

