#include "vtkAFIsotropicResample.h"

#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"

#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <utility>

vtkStandardNewMacro(vtkAFIsotropicResample);

namespace
{
struct AxisPass
{
  const float* Input;
  const int* Dims;
  int Axis;
  const af::AxisWeights& Weights;
  float* Output;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    af::ResampleAxis(Input, Dims, Axis, Weights, Output, static_cast<std::size_t>(begin),
                     static_cast<std::size_t>(end));
  }
};

struct Prefilter
{
  float* Volume;
  const int* Dims;
  int Axis;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    af::BSplinePrefilterAxis(Volume, Dims, Axis, static_cast<std::size_t>(begin),
                             static_cast<std::size_t>(end));
  }
};
} // namespace

vtkAFIsotropicResample::vtkAFIsotropicResample()
{
  afvtk::UseThreadedBackend();
}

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

int vtkAFIsotropicResample::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                vtkInformationVector*)
{
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
          in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  return 1;
}

int vtkAFIsotropicResample::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                        vtkInformationVector* outputs)
{
  vtkImageData* input = vtkImageData::GetData(inputs[0]);
  vtkImageData* output = vtkImageData::GetData(outputs);
  output->Initialize();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  if (this->Interpolation < 0 || this->Interpolation > 4)
  {
    vtkErrorMacro("Interpolation must be 0 (nearest) to 4 (windowed sinc), got "
                  << this->Interpolation);
    return 0;
  }
  afvtk::VolumeInput in;
  std::string error = afvtk::ReadVolumeInput(input, this->GetInputArrayToProcess(0, inputs), in);
  af::IsotropicPlan plan;
  if (error.empty())
  {
    af::PlanIsotropicResample(afvtk::GridOf(in), this->VoxelSize, plan, error);
  }
  if (!error.empty())
  {
    vtkErrorMacro("Isotropic Resample: " << error);
    return 0;
  }

  // One 1D pass per axis; the B-spline's prefilter runs along axes that are not downsampled.
  const af::Kernel kernel = static_cast<af::Kernel>(this->Interpolation);
  std::vector<float> current = std::move(in.Voxels), next;
  int dims[3] = { in.Dimensions[0], in.Dimensions[1], in.Dimensions[2] };
  for (int axis = 0; axis < 3; ++axis)
  {
    const double progressStart = axis / 3.0, progressEnd = (axis + 1) / 3.0;
    if (kernel == af::Kernel::CubicBSpline && plan.Step[axis] <= 1.0)
    {
      const Prefilter prefilter{ current.data(), dims, axis };
      if (!afvtk::ParallelForWithProgress(this, static_cast<vtkIdType>(af::LineCount(dims, axis)),
                                          progressStart, progressStart, prefilter))
      {
        return 1;
      }
    }
    const af::AxisWeights weights = af::MakeAxisWeights(
      kernel, plan.Start[axis], plan.Step[axis], plan.Output.Dimensions[axis], this->AntiAlias);
    int outDims[3] = { dims[0], dims[1], dims[2] };
    outDims[axis] = plan.Output.Dimensions[axis];
    next.assign(static_cast<std::size_t>(outDims[0]) * outDims[1] * outDims[2], 0.0f);
    const AxisPass pass{ current.data(), dims, axis, weights, next.data() };
    if (!afvtk::ParallelForWithProgress(this, static_cast<vtkIdType>(af::LineCount(dims, axis)),
                                        progressStart, progressEnd, pass))
    {
      return 1;
    }
    current.swap(next);
    std::copy(outDims, outDims + 3, dims);
  }

  afvtk::SetImageGeometry(output, plan.Output.Dimensions.data(), plan.Output.Origin,
                          plan.Output.Spacing, plan.Output.Direction);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(in.ArrayName.c_str());
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(current.size()));
  std::copy(current.begin(), current.end(), scalars->GetPointer(0));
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
