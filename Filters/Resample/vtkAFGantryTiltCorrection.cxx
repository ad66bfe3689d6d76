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

vtkStandardNewMacro(vtkAFGantryTiltCorrection);

vtkAFProcessRequestMacro(vtkAFGantryTiltCorrection);

namespace
{
struct SliceShifter
{
  const float* Input;
  const af::GridGeometry& InputGrid;
  const af::TiltCorrectionPlan& Plan;
  af::Kernel Kernel;
  float Fill;
  float* Output;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    af::CorrectTiltSlices(Input, InputGrid, Plan, Kernel, Fill, static_cast<int>(begin),
                          static_cast<int>(end), Output);
  }
};
} // namespace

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

int vtkAFGantryTiltCorrection::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                   vtkInformationVector*)
{
  // Every output voxel may need any input voxel.
  afvtk::RequestWholeInput(inputs);
  return 1;
}

int vtkAFGantryTiltCorrection::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                           vtkInformationVector* outputs)
{
  vtkImageData* input = vtkImageData::GetData(inputs[0]);
  vtkImageData* output = vtkImageData::GetData(outputs);
  output->Initialize();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    // Empty in, empty out (STYLE 10), but said: an empty volume is most often a reader's failure.
    vtkAFWarningMacro("Gantry Tilt Correction",
                      "the input volume is empty (no voxels), so the output is empty "
                      "too; check the reader or filter upstream");
    return 1;
  }
  if (this->Interpolation < NEAREST || this->Interpolation > WINDOWED_SINC)
  {
    vtkErrorMacro("Interpolation must be 0 (nearest) to 4 (windowed sinc), got "
                  << this->Interpolation);
    return 0;
  }
  if (this->OutputExtent < KEEP_GRID || this->OutputExtent > PAD_TO_DATA)
  {
    vtkErrorMacro("OutputExtent must be 0 (keep grid), 1 (crop to data) or 2 (pad to data), got "
                  << this->OutputExtent);
    return 0;
  }
  if (!this->FillWithMinimum && !std::isfinite(this->FillValue))
  {
    vtkErrorMacro("FillValue must be finite; set a value or turn FillWithMinimum on");
    return 0;
  }
  afvtk::VolumeInput in;
  std::string error = afvtk::ReadVolumeInput(input, this->GetInputArrayToProcess(0, inputs), in);
  const af::GridGeometry grid = afvtk::GridOf(in);
  af::TiltCorrectionPlan plan;
  if (error.empty())
  {
    af::PlanTiltCorrection(grid, this->UserTilt, this->TiltAngle, this->TiltAxis,
                           static_cast<af::TiltExtent>(this->OutputExtent), plan, error);
  }
  if (!error.empty())
  {
    vtkAFErrorMacro("Gantry Tilt Correction", error);
    return 0;
  }

  afvtk::SetImageGeometry(output, plan.Output.Dimensions.data(), plan.Output.Origin,
                          plan.Output.Spacing, plan.Output.Direction);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(in.ArrayName.c_str());
  scalars->SetNumberOfTuples(output->GetNumberOfPoints());
  const float fill = static_cast<float>(this->FillWithMinimum ? in.Minimum : this->FillValue);
  const SliceShifter shifter{ in.Data, grid,
                              plan,    static_cast<af::Kernel>(this->Interpolation),
                              fill,    scalars->GetPointer(0) };
  if (!afvtk::ParallelForWithProgress(this, grid.Dimensions[2], 0.0, 1.0, shifter))
  {
    output->Initialize();
    return 1;
  }
  output->GetPointData()->SetScalars(scalars);
  output->GetFieldData()->PassData(input->GetFieldData());
  afvtk::AddValues(output->GetFieldData(), "CorrectedGantryTilt", &plan.TiltDegrees, 1);
  afvtk::AddValues(output->GetFieldData(), "CorrectedSliceStep", plan.Step.data(), 3);
  const double zero = 0.0;
  afvtk::AddValues(output->GetFieldData(), "GantryTilt", &zero, 1);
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

