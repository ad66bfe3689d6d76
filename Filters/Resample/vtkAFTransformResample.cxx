#include "vtkAFTransformResample.h"

#include "afAffineResample.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "vtkAFPieces.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMatrix3x3.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <memory>
#include <sstream>

vtkStandardNewMacro(vtkAFTransformResample);

vtkAFProcessRequestMacro(vtkAFTransformResample);

namespace
{
constexpr double PrefilterShare = 0.15; // of the progress bar, for the B-spline prefilter

// The pipeline information of an optional port, or null when nothing is connected.
vtkInformation* OptionalInformation(vtkInformationVector* port)
{
  return port && port->GetNumberOfInformationObjects() > 0 ? port->GetInformationObject(0)
                                                           : nullptr;
}

bool AnnouncedGrid(vtkInformation* info, af::GridGeometry& grid)
{
  return afvtk::GridFromInformation(info, grid);
}

// The 4x4 row-major matrix in a data object's field data; "" or what to fix.
std::string ReadFieldMatrix(vtkDataObject* carrier, const std::string& name, af::Mat4& m)
{
  if (name.empty())
  {
    return "TransformArrayName is empty; name the Transform input's field-data array that holds "
           "the 4x4 matrix (FixedFromMoving for the Landmark Registration's output)";
  }
  vtkFieldData* fd = carrier ? carrier->GetFieldData() : nullptr;
  vtkDataArray* array = fd ? fd->GetArray(name.c_str()) : nullptr;
  if (!array)
  {
    std::ostringstream msg;
    msg << "the Transform input has no numeric field-data array \"" << name << "\" (it has:";
    const int count = fd ? fd->GetNumberOfArrays() : 0;
    for (int i = 0; i < count; ++i)
    {
      msg << (i ? ", " : " ") << (fd->GetArrayName(i) ? fd->GetArrayName(i) : "(unnamed)");
    }
    msg << (count ? ")" : " nothing)")
        << "; set Transform Array Name to the array holding the 4x4 matrix, or connect the "
           "Landmark Registration's output";
    return msg.str();
  }
  const vtkIdType values = array->GetNumberOfTuples() * array->GetNumberOfComponents();
  if (values != 16)
  {
    return "the Transform input's array \"" + name + "\" holds " + std::to_string(values) +
      " values; a 4x4 matrix needs 16 (row-major)";
  }
  for (int n = 0; n < 16; ++n)
  {
    const int components = array->GetNumberOfComponents();
    m(n / 4, n % 4) = array->GetComponent(n / components, n % components);
  }
  return "";
}
} // namespace

struct vtkAFTransformResample::Request
{
  afvtk::VolumeInput In;
  af::GridGeometry InGrid;  ///< the moving volume's grid (its first sample at the origin)
  af::GridGeometry OutGrid; ///< the Reference's grid, or InGrid
  af::Mat4 MovingFromFixed = af::Mat4::Identity();
  af::Kernel Kernel = af::Kernel::CubicBSpline;
};

vtkAFTransformResample::vtkAFTransformResample()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(3);
}

int vtkAFTransformResample::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  }
  else
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  }
  if (port > 0)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkAFTransformResample::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                               vtkInformationVector* outputs)
{
  // The output grid is the Reference's, else the input's; RequestData reports a bad one.
  af::GridGeometry grid;
  vtkInformation* reference = OptionalInformation(inputs[1]);
  if (!(reference && AnnouncedGrid(reference, grid)) &&
      !AnnouncedGrid(inputs[0]->GetInformationObject(0), grid))
  {
    return 1;
  }
  afvtk::SetGridInformation(outputs->GetInformationObject(0), grid);
  return 1;
}

int vtkAFTransformResample::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                vtkInformationVector*)
{
  // Any output voxel may need any input voxel; of the Reference only its geometry is used.
  afvtk::RequestWholeInput(inputs);
  if (vtkInformation* reference = OptionalInformation(inputs[1]))
  {
    if (reference->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      reference->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
                     reference->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
  return 1;
}

std::string vtkAFTransformResample::ReadRequest(vtkInformationVector** inputs, Request& r)
{
  if (this->Kernel < NEAREST || this->Kernel > CATMULL_ROM)
  {
    return "Kernel must be 0 (nearest), 1 (linear), 2 (cubic B-spline) or 3 (Catmull-Rom), got " +
      std::to_string(this->Kernel);
  }
  r.Kernel = static_cast<af::Kernel>(this->Kernel);

  // The moving volume.
  vtkImageData* input = vtkImageData::GetData(inputs[0]);
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return "the Input holds no volume; connect the moving CT or MR (vtkImageData with point "
           "scalars)";
  }
  std::string error = afvtk::ReadVolumeInput(input, this->GetInputArrayToProcess(0, inputs), r.In);
  if (!error.empty())
  {
    return error;
  }
  r.InGrid = afvtk::GridOfImage(input);

  // The output grid: the Reference's, else the input's.
  r.OutGrid = r.InGrid;
  if (OptionalInformation(inputs[1]))
  {
    vtkImageData* reference = vtkImageData::GetData(inputs[1]);
    if (!reference)
    {
      return "the Reference is not image data; connect the fixed volume (vtkImageData) whose grid "
             "the output takes, or disconnect it to keep the input's grid";
    }
    r.OutGrid = afvtk::GridOfImage(reference);
    const auto& d = r.OutGrid.Dimensions;
    if (d[0] < 1 || d[1] < 1 || d[2] < 1)
    {
      return "the Reference has zero dimensions (" + std::to_string(d[0]) + " x " +
        std::to_string(d[1]) + " x " + std::to_string(d[2]) +
        "); connect a volume with at least one sample along each axis, or disconnect it to keep "
        "the input's grid";
    }
    error = af::CheckGrid(r.OutGrid, "the Reference");
    if (!error.empty())
    {
      return error;
    }
  }

  // The matrix: from the Transform input's field data, else the Matrix property.
  af::Mat4 given = af::Mat4::Identity();
  std::string matrixName = "the Matrix property";
  if (OptionalInformation(inputs[2]))
  {
    error = ReadFieldMatrix(vtkDataObject::GetData(inputs[2]), this->TransformArrayName, given);
    matrixName = "the Transform input's \"" + this->TransformArrayName + "\" matrix";
  }
  else
  {
    for (int n = 0; n < 16; ++n)
    {
      given(n / 4, n % 4) = this->Matrix[n];
    }
  }
  if (error.empty())
  {
    error = af::CheckAffine(given, matrixName);
  }
  if (!error.empty())
  {
    return error;
  }
  r.MovingFromFixed = this->Invert ? given : af::InvertAffine(given);
  return af::CheckAffineResample(r.InGrid, r.OutGrid, r.MovingFromFixed, r.Kernel);
}

int vtkAFTransformResample::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                        vtkInformationVector* outputs)
{
  vtkImageData* output = vtkImageData::GetData(outputs);
  output->Initialize();
  Request request;
  const std::string error = this->ReadRequest(inputs, request);
  if (!error.empty())
  {
    vtkAFErrorMacro("Resample With Transform", error);
    return 0;
  }
  const afvtk::VolumeInput& in = request.In;
  const af::GridGeometry& inGrid = request.InGrid;
  const af::GridGeometry& outGrid = request.OutGrid;
  const af::Mat4& movingFromFixed = request.MovingFromFixed;
  const af::Kernel kernel = request.Kernel;
  if (this->FillWithMinimum && this->OutsideValue != 0.0)
  {
    vtkWarningMacro("Resample With Transform: Outside Value ("
                    << this->OutsideValue
                    << ") is not used while Fill With Minimum is on; outside samples get the "
                       "input's minimum ("
                    << in.Minimum << "). Turn Fill With Minimum off to use it.");
  }
  const float fill = static_cast<float>(this->FillWithMinimum ? in.Minimum : this->OutsideValue);

  // Cubic B-spline: interpolate the coefficients, computed in a copy (never in the input).
  const float* source = in.Data;
  std::unique_ptr<float[]> coefficients;
  double progress = 0.0;
  if (kernel == af::Kernel::CubicBSpline)
  {
    const std::size_t size = af::VoxelCount(inGrid);
    coefficients.reset(new float[size]);
    std::copy(in.Data, in.Data + size, coefficients.get());
    const int dims[3] = { inGrid.Dimensions[0], inGrid.Dimensions[1], inGrid.Dimensions[2] };
    for (int axis = 0; axis < 3; ++axis)
    {
      float* volume = coefficients.get();
      const auto items = static_cast<vtkIdType>(af::PrefilterWorkItems(dims, axis));
      const double next = PrefilterShare * (axis + 1) / 3.0;
      if (!afvtk::ParallelForWithProgress(this, items, progress, next,
                                          [&](vtkIdType begin, vtkIdType end)
                                          {
                                            af::BSplinePrefilterAxis(
                                              volume, dims, axis, static_cast<std::size_t>(begin),
                                              static_cast<std::size_t>(end));
                                          }))
      {
        output->Initialize();
        return 1;
      }
      progress = next;
    }
    source = coefficients.get();
  }

  // Resample row by row of the output grid.
  afvtk::SetImageGeometry(output, outGrid.Dimensions.data(), outGrid.Origin, outGrid.Spacing,
                          outGrid.Direction);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(in.ArrayName.c_str());
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(af::VoxelCount(outGrid)));
  float* result = scalars->GetPointer(0);
  const std::size_t rowLength = static_cast<std::size_t>(outGrid.Dimensions[0]);
  const auto rows = static_cast<vtkIdType>(outGrid.Dimensions[1]) * outGrid.Dimensions[2];
  if (!afvtk::ParallelForWithProgress(this, rows, progress, 1.0,
                                      [&](vtkIdType begin, vtkIdType end)
                                      {
                                        af::ResampleAffine(source, inGrid, outGrid, movingFromFixed,
                                                           kernel, fill, begin * rowLength,
                                                           end * rowLength, result);
                                      }))
  {
    output->Initialize();
    return 1;
  }
  output->GetPointData()->SetScalars(scalars);
  afvtk::AddMatrix(output->GetFieldData(), "MovingFromFixed", movingFromFixed);
  return 1;
}

void vtkAFTransformResample::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Kernel: " << this->Kernel << "\n";
  os << indent << "TransformArrayName: " << this->TransformArrayName << "\n";
  os << indent << "Matrix:";
  for (double v : this->Matrix)
  {
    os << " " << v;
  }
  os << "\n";
  os << indent << "Invert: " << this->Invert << "\n";
  os << indent << "FillWithMinimum: " << this->FillWithMinimum << "\n";
  os << indent << "OutsideValue: " << this->OutsideValue << "\n";
}

