#include "vtkAFIsotropicResample.h"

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

#include <memory>
#include <utility>

vtkStandardNewMacro(vtkAFIsotropicResample);

vtkAFProcessRequestMacro(vtkAFIsotropicResample);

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
  // Every output voxel may need any input voxel.
  afvtk::RequestWholeInput(inputs);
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
    // Empty in, empty out (STYLE 10), but said: an empty volume is most often a reader's failure.
    vtkAFWarningMacro("Isotropic Resample",
                      "the input volume is empty (no voxels), so the output is empty "
                      "too; check the reader or filter upstream");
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
    vtkAFErrorMacro("Isotropic Resample", error);
    return 0;
  }

  // One 1D pass per axis that moves samples; the B-spline's prefilter runs along axes that are
  // not downsampled. Buffers: the input (read in place), one working volume per pass, and the
  // output array, which the last pass writes directly.
  const af::Kernel kernel = static_cast<af::Kernel>(this->Interpolation);
  std::vector<int> axes;
  for (int axis = 0; axis < 3; ++axis)
  {
    if (!(plan.Step[axis] == 1.0 && plan.Start[axis] == 0.0 &&
          plan.Output.Dimensions[axis] == in.Dimensions[axis]))
    {
      axes.push_back(axis);
    }
  }
  afvtk::SetImageGeometry(output, plan.Output.Dimensions.data(), plan.Output.Origin,
                          plan.Output.Spacing, plan.Output.Direction);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(in.ArrayName.c_str());
  scalars->SetNumberOfTuples(output->GetNumberOfPoints());
  float* result = scalars->GetPointer(0);
  int dims[3] = { in.Dimensions[0], in.Dimensions[1], in.Dimensions[2] };
  if (axes.empty())
  {
    std::copy(in.Data, in.Data + scalars->GetNumberOfTuples(), result);
  }
  const float* source = in.Data;
  std::unique_ptr<float[]> work, next;
  for (std::size_t m = 0; m < axes.size(); ++m)
  {
    const int axis = axes[m];
    const double progressStart = static_cast<double>(m) / axes.size();
    const double progressEnd = static_cast<double>(m + 1) / axes.size();
    const std::size_t size = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
    if (kernel == af::Kernel::CubicBSpline && plan.Step[axis] <= 1.0)
    {
      if (source != work.get())
      {
        // The prefilter works in place: never on the input.
        std::unique_ptr<float[]> copy(new float[size]);
        std::copy(source, source + size, copy.get());
        work = std::move(copy);
        source = work.get();
      }
      const Prefilter prefilter{ work.get(), dims, axis };
      const auto items = static_cast<vtkIdType>(af::PrefilterWorkItems(dims, axis));
      if (!afvtk::ParallelForWithProgress(this, items, progressStart, progressStart, prefilter))
      {
        output->Initialize();
        return 1;
      }
    }
    const af::AxisWeights weights = af::MakeAxisWeights(
      kernel, plan.Start[axis], plan.Step[axis], plan.Output.Dimensions[axis], this->AntiAlias);
    int outDims[3] = { dims[0], dims[1], dims[2] };
    outDims[axis] = plan.Output.Dimensions[axis];
    const bool last = m + 1 == axes.size();
    if (!last)
    {
      next.reset(new float[static_cast<std::size_t>(outDims[0]) * outDims[1] * outDims[2]]);
    }
    float* destination = last ? result : next.get();
    const AxisPass pass{ source, dims, axis, weights, destination };
    const auto items = static_cast<vtkIdType>(af::WorkItems(dims, axis, weights));
    if (!afvtk::ParallelForWithProgress(this, items, progressStart, progressEnd, pass))
    {
      output->Initialize();
      return 1;
    }
    if (!last)
    {
      work = std::move(next);
      source = work.get();
    }
    std::copy(outDims, outDims + 3, dims);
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

