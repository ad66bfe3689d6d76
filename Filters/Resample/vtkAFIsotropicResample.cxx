#include "vtkAFIsotropicResample.h"

#include "afVolumeResampling.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "vtkAFPieces.h"

#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <functional>
#include <sstream>
#include <string>

vtkStandardNewMacro(vtkAFIsotropicResample);

// The filter computes the extent it is asked for (ParaView's pieces on MPI ranks) from the input
// samples it needs where the input gives the extents it is asked for (a reader, ParaView's sources
// and image filters); an input that AngioFusion computes whole on the first rank, or that a
// trivial producer holds, is processed whole there, where its data is.
vtkAFProcessRequestInExtentsMacro(vtkAFIsotropicResample);

vtkAFIsotropicResample::vtkAFIsotropicResample()
{
  afvtk::UseThreadedBackend();
}

namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;

} // namespace

int vtkAFIsotropicResample::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                               vtkInformationVector* outputs)
{
  af::GridGeometry grid;
  if (!afvtk::GridFromInformation(inputs[0]->GetInformationObject(0), grid))
  {
    return 1;
  }
  af::IsotropicPlan plan;
  std::string error;
  if (!af::PlanIsotropicResample(grid, this->VoxelSize, plan, error))
  {
    plan.Output = grid; // RequestData reports the error
  }
  afvtk::SetGridInformation(outputs->GetInformationObject(0), plan.Output);
  return 1;
}

std::string vtkAFIsotropicResample::PlanPiece(const af::GridGeometry& grid, vtkInformation* out,
                                              bool translate, af::IsotropicPlan& plan,
                                              af::IsotropicPiece& piece)
{
  if (this->Interpolation < 0 || this->Interpolation > 4)
  {
    std::ostringstream msg;
    msg << "Interpolation must be 0 (nearest) to 4 (windowed sinc), got " << this->Interpolation;
    return msg.str();
  }
  std::string error;
  if (!af::PlanIsotropicResample(grid, this->VoxelSize, plan, error))
  {
    return error;
  }
  // The extent asked of the output (all of it when none was asked, or when it is made whole).
  int extent[6] = { 0, plan.Output.Dimensions[0] - 1, 0, plan.Output.Dimensions[1] - 1,
                    0, plan.Output.Dimensions[2] - 1 };
  if (this->InPieces)
  {
    const int whole[6] = { extent[0], extent[1], extent[2], extent[3], extent[4], extent[5] };
    afvtk::AskedExtent(out, whole, translate, extent);
  }
  piece =
    af::PlanIsotropicPiece(plan, grid.Dimensions.data(),
                           static_cast<af::Kernel>(this->Interpolation), this->AntiAlias, extent);
  return "";
}

int vtkAFIsotropicResample::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                vtkInformationVector* outputs)
{
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  af::GridGeometry grid;
  af::IsotropicPlan plan;
  af::IsotropicPiece piece;
  if (!afvtk::GridFromInformation(in, grid) ||
      !this->PlanPiece(grid, outputs->GetInformationObject(0), true, plan, piece).empty())
  {
    afvtk::RequestWholeInput(inputs); // RequestData reports the error
    return 1;
  }
  // The input samples this piece reads (all of them on one process), asked as the one piece, so
  // that the executive does not turn the request into the input's own piece of the ranks'.
  const int* whole = in->Get(SDDP::WHOLE_EXTENT());
  int extent[6];
  for (int a = 0; a < 6; ++a)
  {
    extent[a] = piece.Input[a] + whole[a - a % 2];
  }
  afvtk::AskExtentAsOnePiece(in, extent);
  return 1;
}

int vtkAFIsotropicResample::RequestData(vtkInformation* request, vtkInformationVector** inputs,
                                        vtkInformationVector* outputs)
{
  vtkImageData* input = vtkImageData::GetData(inputs[0]);
  vtkImageData* output = vtkImageData::GetData(outputs);
  output->Initialize();
  if (afvtk::EmptyPieceInput(this, "Isotropic Resample", input, request, outputs))
  {
    return 1;
  }
  afvtk::VolumeInput in;
  std::string error = afvtk::ReadVolumeInput(input, this->GetInputArrayToProcess(0, inputs), in);
  af::IsotropicPlan plan;
  af::IsotropicPiece piece;
  int held[6]; // the samples the input holds, counted from its whole extent's start
  if (error.empty())
  {
    const af::GridGeometry grid =
      afvtk::WholeGridOf(input, in, inputs[0]->GetInformationObject(0), held);
    error = this->PlanPiece(grid, outputs->GetInformationObject(0), false, plan, piece);
  }
  if (error.empty() && !piece.Empty() && !piece.ReadsWithin(held))
  {
    error = "the input holds only part of the extent this piece of the resampling needs; the "
            "filter upstream must give the extent it is asked for";
  }
  if (!error.empty())
  {
    vtkAFErrorMacro("Isotropic Resample", error);
    return 0;
  }
  if (piece.Empty())
  {
    return 1; // nothing is asked of this piece
  }

  // One 1D pass per axis that moves samples (afVolumeResampling.h); the last writes the output.
  afvtk::SetImageGeometry(output, plan.Output.Dimensions.data(), plan.Output.Origin,
                          plan.Output.Spacing, plan.Output.Direction);
  output->SetExtent(piece.Output.data());
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(in.ArrayName.c_str());
  scalars->SetNumberOfTuples(output->GetNumberOfPoints());
  const af::PassRunner run = [this](std::size_t items, double progressStart, double progressEnd,
                                    const std::function<void(std::size_t, std::size_t)>& work)
  {
    return afvtk::ParallelForWithProgress(
      this, static_cast<vtkIdType>(items), progressStart, progressEnd,
      [&work](vtkIdType begin, vtkIdType end)
      { work(static_cast<std::size_t>(begin), static_cast<std::size_t>(end)); });
  };
  if (!af::ResampleIsotropicPiece(in.Data, held, piece, scalars->GetPointer(0), run))
  {
    output->Initialize(); // aborted
    return 1;
  }
  output->GetPointData()->SetScalars(scalars);
  output->GetFieldData()->PassData(input->GetFieldData());
  return 1;
}

void vtkAFIsotropicResample::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VoxelSize: " << this->VoxelSize << "\n";
  os << indent << "Interpolation: " << this->Interpolation << "\n";
  os << indent << "AntiAlias: " << this->AntiAlias << "\n";
}
