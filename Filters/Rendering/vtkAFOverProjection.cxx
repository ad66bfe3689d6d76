#include "vtkAFOverProjection.h"
#include "vtkAFPerspectivePyramid.h"

#include "afFieldNames.h"
#include "afMatte.h"
#include "afOverCompositing.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "vtkAFPyramidRecord.h"
#include "vtkAFTransferTable.h"
#include "vtkAFPieces.h"

#include <vtkBox.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkImplicitFunction.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLinearTransform.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkScalarsToColors.h>
#include <vtkSmartPointer.h>
#include <vtkSphere.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTimerLog.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkAFOverProjection);

vtkAFProcessRequestMacro(vtkAFOverProjection);
vtkCxxSetObjectMacro(vtkAFOverProjection, ColorTransferFunction, vtkScalarsToColors);
vtkCxxSetObjectMacro(vtkAFOverProjection, OpacityTransferFunction, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkAFOverProjection, Matte, vtkImplicitFunction);

/// One rendering: its inputs, read and checked once, and the plain parameters the core composites
/// them with (the copies hold arrays of other types as float while the rendering runs).
struct vtkAFOverProjection::Job
{
  vtkImageData* Input = nullptr;   ///< the pyramid
  vtkDataArray* Scalars = nullptr; ///< its array processed
  afvtk::PyramidRecord Record;     ///< what the pyramid says of itself
  af::PyramidGeometry Pyramid;     ///< Record's geometry
  int ImageSize[2] = { 0, 0 };     ///< the detector's, pixels
  const float* Samples = nullptr;
  std::vector<float> SamplesCopy, SecondCopy, MaskCopy;
  af::CompositeParams Params;
  double GradientScale = 0.0; ///< the one used, units per mm
};

namespace
{
/// A ParaView implicit function's parameters, as the core's matte takes them.
af::MatteShape ReadMatteShape(vtkImplicitFunction* function)
{
  af::MatteShape shape;
  shape.TypeName = function->GetClassName();
  if (auto* transform = vtkLinearTransform::SafeDownCast(function->GetTransform()))
  {
    vtkMatrix4x4* m = transform->GetMatrix();
    shape.Transform = af::MatteShape::Linear;
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        shape.ShapeFromFrame(r, c) = m->GetElement(r, c);
      }
    }
  }
  else if (function->GetTransform())
  {
    shape.Transform = af::MatteShape::NonLinear;
  }
  if (auto* box = vtkBox::SafeDownCast(function))
  {
    shape.Type = af::MatteShape::Box;
    box->GetXMin(shape.Minimum.data());
    box->GetXMax(shape.Maximum.data());
  }
  else if (auto* plane = vtkPlane::SafeDownCast(function))
  {
    shape.Type = af::MatteShape::Plane;
    shape.Origin = af::Vec3(plane->GetOrigin());
    shape.Normal = af::Vec3(plane->GetNormal());
  }
  else if (auto* sphere = vtkSphere::SafeDownCast(function))
  {
    shape.Type = af::MatteShape::Sphere;
    shape.Centre = af::Vec3(sphere->GetCenter());
    shape.Radius = sphere->GetRadius();
  }
  else
  {
    shape.Type = af::MatteShape::Other;
  }
  return shape;
}

/// The one-component scalars of the pyramid on `port` as float (in place, or in `copy`), which
/// must have the input's extent (the same camera and Perspective Pyramid settings); "" or what to
/// fix.
std::string SameExtentValues(vtkImageData* input, vtkInformationVector* port, const char* name,
                             std::vector<float>& copy, const float*& values)
{
  vtkImageData* other =
    port->GetNumberOfInformationObjects() ? vtkImageData::GetData(port) : nullptr;
  int extent[6], otherExtent[6];
  input->GetExtent(extent);
  vtkDataArray* scalars = other ? other->GetPointData()->GetScalars() : nullptr;
  if (other)
  {
    other->GetExtent(otherExtent);
  }
  if (!scalars || scalars->GetNumberOfComponents() != 1 ||
      !std::equal(extent, extent + 6, otherExtent))
  {
    return std::string("the ") + name +
      " input is not a one-component pyramid of the same extent; warp that volume with the same "
      "camera and settings (Perspective Pyramid) and connect it";
  }
  values = afvtk::FloatSamples(scalars, copy);
  return "";
}

/// Additive: the grid of the volume the pyramid was warped from, as the pyramid records it, so
/// that a radiograph integrates the volume alone and not the fill the warp wrote around it (a
/// pyramid without it integrates every sample, as before).
void ReadRadiographVolume(const afvtk::PyramidRecord& record, af::CompositeParams& params)
{
  if (record.HasVolume)
  {
    params.AdditiveVolume = record.Volume;
    params.AdditiveEndsAtOuterSamples = record.VolumeEndsAtOuterSamples;
  }
}

/// "" when `grid` is the grid the pyramid records of its volume, else what to fix.
std::string CheckRecordedGrid(const afvtk::PyramidRecord& record, const af::GridGeometry& grid)
{
  if (!record.HasVolume)
  {
    return "the pyramid does not record the grid of its volume (\"VolumeGrid\"); make it again "
           "with Perspective Pyramid";
  }
  if (!af::SameGrid(record.Volume, grid))
  {
    return "the SourceVolume input is not the volume the pyramid was warped from (another grid: "
           "dimensions, origin, spacing or direction differ); connect that volume";
  }
  return "";
}
} // namespace

vtkAFOverProjection::vtkAFOverProjection()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(4);
  // CT materials: air, fat, soft tissue, bone (HU; the thesis's heated-object colours).
  this->Materials = { -1000, 0, 0, 0, 0, -100, 1, 0.9, 0.5, 0.005, 40, 0.8, 0.2, 0.1, 0.01,
                      1000, 1, 1, 1, 0.3 };
  // MR (T1, T2 on 0..255): background, CSF (dark T1, bright T2), grey matter, white matter, fat.
  this->Materials2 = { 0, 0, 0, 0, 0, 0,           40, 200, 0.2, 0.4, 1.0, 0.002,
                       100, 120, 0.8, 0.4, 0.3, 0.01, 150, 90, 1.0, 0.9, 0.8, 0.02,
                       230, 150, 1.0, 1.0, 0.6, 0.05 };
}

int vtkAFOverProjection::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  if (port >= 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

std::string vtkAFOverProjection::ReadSourceGradients(const afvtk::PyramidRecord& pyramid,
                                                     vtkImageData* volume,
                                                     const char* name, af::CompositeParams& params)
{
  vtkDataArray* values = volume && name ? volume->GetPointData()->GetArray(name) : nullptr;
  if (volume && !values)
  {
    values = volume->GetPointData()->GetScalars();
  }
  if (!values || values->GetNumberOfComponents() != 1 ||
      values->GetNumberOfTuples() != volume->GetNumberOfPoints())
  {
    return "the SourceVolume input has no one-component point scalars; connect the volume the "
           "pyramid was warped from";
  }
  const af::GridGeometry grid = afvtk::GridOfImage(volume);
  const std::string problem = CheckRecordedGrid(pyramid, grid);
  if (!problem.empty())
  {
    return problem;
  }
  // Index-step differences depend on the values and the dimensions only (a volume moved or
  // shallow-copied keeps them): they are computed again only when those change.
  const vtkMTimeType time = values->GetMTime();
  const std::size_t voxels = static_cast<std::size_t>(volume->GetNumberOfPoints());
  if (this->SourceGradientsArray != values || this->SourceGradientsTime != time ||
      this->SourceGradientsDimensions != grid.Dimensions)
  {
    std::vector<float> copy;
    const float* v = afvtk::FloatSamples(values, copy);
    this->SourceGradients.resize(3 * voxels);
    float* out = this->SourceGradients.data();
    afvtk::ParallelFor(
      0, grid.Dimensions[2],
      [&](vtkIdType begin, vtkIdType end)
      { af::VolumeGradients(v, grid, static_cast<int>(begin), static_cast<int>(end), out); });
    this->SourceGradientsArray = values;
    this->SourceGradientsTime = time;
    this->SourceGradientsDimensions = grid.Dimensions;
  }
  params.SourceGradient = this->SourceGradients.data();
  params.SourceGrid = grid;
  return "";
}

vtkSmartPointer<vtkUnsignedCharArray> vtkAFOverProjection::DisplayBytes(const float* rendering,
                                                                        int components,
                                                                        vtkIdType count)
{
  float scale = 1.0f;
  if (components == 1 && count > 0)
  {
    // Scaled to the largest finite ray: an infinite one (an infinite voxel on it) shows white
    // without leaving every other ray black.
    float top = 0.0f;
    for (vtkIdType i = 0; i < count; ++i)
    {
      top = std::isfinite(rendering[i]) && rendering[i] > top ? rendering[i] : top;
    }
    scale = top > 0 ? 1.0f / top : 1.0f;
  }
  auto bytes = vtkSmartPointer<vtkUnsignedCharArray>::New();
  bytes->SetName("RenderingRGBA");
  bytes->SetNumberOfComponents(4);
  bytes->SetNumberOfTuples(count);
  unsigned char* out = bytes->GetPointer(0);
  afvtk::ParallelFor(0, count,
                     [&](vtkIdType begin, vtkIdType end)
                     {
                       af::StraightAlphaBytes(rendering, components, scale,
                                              static_cast<std::size_t>(begin),
                                              static_cast<std::size_t>(end), out);
                     });
  return bytes;
}

vtkAFOverProjection::~vtkAFOverProjection()
{
  this->SetColorTransferFunction(nullptr);
  this->SetOpacityTransferFunction(nullptr);
  this->SetMatte(nullptr);
}

vtkMTimeType vtkAFOverProjection::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  for (vtkObject* o : { static_cast<vtkObject*>(this->ColorTransferFunction),
                        static_cast<vtkObject*>(this->OpacityTransferFunction),
                        static_cast<vtkObject*>(this->Matte) })
  {
    if (o)
    {
      t = std::max(t, o->GetMTime());
    }
  }
  return t;
}

void vtkAFOverProjection::AddMaterial(double value, double red, double green, double blue,
                                      double opacity)
{
  this->Materials.insert(this->Materials.end(), { value, red, green, blue, opacity });
  this->Modified();
}

void vtkAFOverProjection::RemoveAllMaterials()
{
  if (!this->Materials.empty())
  {
    this->Materials.clear();
    this->Modified();
  }
}

void vtkAFOverProjection::AddMaterial2(double first, double second, double red, double green,
                                       double blue, double opacity)
{
  this->Materials2.insert(this->Materials2.end(), { first, second, red, green, blue, opacity });
  this->Modified();
}

void vtkAFOverProjection::RemoveAllMaterials2()
{
  if (!this->Materials2.empty())
  {
    this->Materials2.clear();
    this->Modified();
  }
}

void vtkAFOverProjection::AddLightDirection(double x, double y, double z)
{
  this->LightDirections.insert(this->LightDirections.end(), { x, y, z });
  this->Modified();
}

void vtkAFOverProjection::RemoveAllLightDirections()
{
  if (!this->LightDirections.empty())
  {
    this->LightDirections.clear();
    this->Modified();
  }
}

void vtkAFOverProjection::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << af::CompositeModeName(static_cast<af::CompositeMode>(this->Mode))
     << "\n"
     << indent << "Classification: "
     << (this->Classification == TWO_VARIABLE_MATERIALS ? "two-variable materials"
           : this->Classification == MATERIALS           ? "materials"
                                                         : "transfer functions")
     << ", " << this->Materials.size() / 5 << " materials\n"
     << indent << "ColorTransferFunction: " << this->ColorTransferFunction << "\n"
     << indent << "OpacityTransferFunction: " << this->OpacityTransferFunction << "\n"
     << indent << "ScalarOpacityUnitDistance: " << this->ScalarOpacityUnitDistance << " mm\n"
     << indent << "TableSize: " << this->TableSize << "\n"
     << indent << "AdditiveOffset: " << this->AdditiveOffset << "\n"
     << indent << "GradientScale: " << this->GradientScale << "\n"
     << indent << "Ambient, Diffuse, Specular, SpecularPower: " << this->Ambient << " "
     << this->Diffuse << " " << this->Specular << " " << this->SpecularPower << "\n"
     << indent << "LightAtViewer: " << this->LightAtViewer << ", directional lights: "
     << this->LightDirections.size() / 3 << "\n"
     << indent << "Matte: " << this->Matte << " mode " << this->MatteMode
     << ", feather " << this->MatteFeather << " mm\n"
     << indent << "MaskMode: " << this->MaskMode << "\n"
     << indent << "DepthCueing: " << this->DepthCueing << "\n"
     << indent << "Preintegrated: " << this->Preintegrated << "\n";
}

int vtkAFOverProjection::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                            vtkInformationVector* outputs)
{
  // The pyramid's pixel rectangle, one slice, in angiogram pixel coordinates (a pyramid of
  // PixelStep s has spacing s: its rendering is interpolated onto every detector pixel).
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  vtkInformation* out = outputs->GetInformationObject(0);
  int extent[6];
  in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  double spacing[3] = { 1.0, 1.0, 1.0 };
  if (in->Has(vtkDataObject::SPACING()))
  {
    in->Get(vtkDataObject::SPACING(), spacing);
  }
  const int step = std::max(1, static_cast<int>(std::lround(spacing[0])));
  for (int a = 0; a < 4; ++a)
  {
    extent[a] *= step;
  }
  if (in->Has(vtkAFPerspectivePyramid::IMAGE_SIZE()))
  {
    // The last ray of a coarse pyramid may lie beyond the detector; the rendering does not.
    const int* size = in->Get(vtkAFPerspectivePyramid::IMAGE_SIZE());
    extent[1] = std::min(extent[1], size[0] - 1);
    extent[3] = std::min(extent[3], size[1] - 1);
  }
  extent[4] = extent[5] = 0;
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  out->Set(vtkDataObject::ORIGIN(), 0.0, 0.0, 0.0);
  out->Set(vtkDataObject::SPACING(), 1.0, 1.0, 1.0);
  vtkDataObject::SetPointDataActiveScalarInfo(out, VTK_FLOAT,
                                              this->Mode == ADDITIVE ? 1 : 4);
  return 1;
}

int vtkAFOverProjection::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                             vtkInformationVector*)
{
  // Every pixel needs its whole ray: all slices of the pyramid (and of the mask), always the same
  // request, so the pyramid is not warped again when only the rendering changes.
  afvtk::RequestWholeInput(inputs);
  for (int port : { 1, 2, 3 })
  {
    if (vtkInformation* other = inputs[port]->GetInformationObject(0))
    {
      if (other->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
      {
        other->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
                   other->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
      }
    }
  }
  return 1;
}

int vtkAFOverProjection::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                     vtkInformationVector* outputs)
{
  vtkImageData* output = vtkImageData::GetData(outputs, 0);
  output->Initialize();
  // Read and check every input and property, then build what classifies and weighs the samples.
  Job job;
  std::string problem = this->ReadPyramid(inputs, job);
  if (problem.empty())
  {
    problem = this->ReadCompositing(inputs, job);
  }
  if (problem.empty())
  {
    problem = this->BuildTables(inputs, job);
  }
  if (problem.empty())
  {
    problem = this->BuildMattes(inputs, job);
  }
  if (problem.empty())
  {
    problem = af::CheckComposite(job.Params);
  }
  if (!problem.empty())
  {
    vtkErrorMacro("Over Projection: " << problem << ".");
    return 0;
  }
  // A radiograph integrates along the rays: a low-pass of the volume before the warp (the
  // pyramid's antialiasing for slices coarser than the voxels) only blurs it, laterally too (at
  // 2 mm slices on the head CT: 3.3 times the error of antialiasing off, Benchmarks.md).
  const double sigma = job.Pyramid.AntialiasingSigma;
  if (job.Params.Mode == af::CompositeMode::Additive && job.Record.HasVolume &&
      sigma > 0.25 * job.Record.Volume.Spacing.minCoeff())
  {
    std::ostringstream why;
    why << "the pyramid's antialiasing blurred the volume by " << sigma
        << " mm before the warp, which only loses accuracy in an Additive line integral; set the "
           "Perspective Pyramid's Antialiasing to Off for radiographs";
    vtkAFWarningMacro("Over Projection", why.str());
  }
  // Composite (an abort leaves the output empty) and record how.
  vtkSmartPointer<vtkFloatArray> rendering = this->Composite(job, output);
  if (!rendering)
  {
    output->Initialize();
    return 1;
  }
  // What a view shows: the rendering as straight-alpha RGBA bytes (the active scalars, drawn in
  // their own colours, over what lies behind), beside the float "Rendering" the filters read.
  output->GetPointData()->AddArray(rendering);
  output->GetPointData()->SetScalars(DisplayBytes(
    rendering->GetPointer(0), rendering->GetNumberOfComponents(), rendering->GetNumberOfTuples()));
  vtkFieldData* fd = output->GetFieldData();
  fd->PassData(job.Input->GetFieldData());
  fd->RemoveArray(af::field::PixelStep); // the rendering has every detector pixel
  afvtk::AddString(fd, "RenderingMode", af::CompositeModeName(job.Params.Mode));
  afvtk::AddValues(fd, "GradientScale", &job.GradientScale, 1);
  return 1;
}

std::string vtkAFOverProjection::ReadPyramid(vtkInformationVector** inputs, Job& job)
{
  job.Input = vtkImageData::GetData(inputs[0]);
  std::string problem = afvtk::ReadPyramidRecord(job.Input, job.Record);
  if (!problem.empty())
  {
    return problem;
  }
  job.Pyramid = job.Record.Geometry;
  job.ImageSize[0] = job.Record.ImageSize[0];
  job.ImageSize[1] = job.Record.ImageSize[1];
  job.Scalars = this->GetInputArrayToProcess(0, inputs);
  if (!job.Scalars)
  {
    job.Scalars = job.Input->GetPointData()->GetScalars();
  }
  if (!job.Scalars || job.Scalars->GetNumberOfComponents() != 1 ||
      job.Scalars->GetNumberOfTuples() != job.Input->GetNumberOfPoints())
  {
    return "the pyramid needs one-component point scalars; choose the warped volume's array";
  }
  job.Samples = afvtk::FloatSamples(job.Scalars, job.SamplesCopy);
  return "";
}

std::string vtkAFOverProjection::ReadCompositing(vtkInformationVector** inputs, Job& job)
{
  af::CompositeParams& params = job.Params;
  params.Mode = static_cast<af::CompositeMode>(this->Mode);
  params.Preintegrated = this->Preintegrated;
  params.AdditiveOffset = this->AdditiveOffset;
  if (this->Mode == ADDITIVE)
  {
    ReadRadiographVolume(job.Record, params);
  }
  params.GradientScale = this->GradientScale;
  params.Ambient = this->Ambient;
  params.Diffuse = this->Diffuse;
  params.Specular = this->Specular;
  params.SpecularPower = this->SpecularPower;
  params.Lights.clear();
  if (this->LightAtViewer)
  {
    params.Lights.emplace_back();
  }
  for (std::size_t l = 0; l + 2 < this->LightDirections.size(); l += 3)
  {
    af::CompositeLight light;
    light.AtViewer = false;
    light.Direction = af::Vec3(&this->LightDirections[l]);
    params.Lights.push_back(light);
  }
  if ((this->Mode == GRADIENT || this->Mode == SHADED) && inputs[3]->GetNumberOfInformationObjects())
  {
    return this->ReadSourceGradients(job.Record, vtkImageData::GetData(inputs[3]),
                                     job.Scalars->GetName(), params);
  }
  return "";
}

std::string vtkAFOverProjection::BuildTables(vtkInformationVector** inputs, Job& job)
{
  if (this->Mode == ADDITIVE)
  {
    return "";
  }
  if (this->Classification == TWO_VARIABLE_MATERIALS)
  {
    return this->BuildTwoVariableTable(inputs, job);
  }
  std::string problem;
  if (this->Classification == MATERIALS)
  {
    af::MaterialTableOverMaterials(af::MaterialsFromList(this->Materials), this->TableSize,
                                   job.Params.Table, problem);
    job.Params.Table.UnitDistance = this->ScalarOpacityUnitDistance;
    return problem;
  }
  // The data's range only when no function gives one: over a new pyramid of 64 million samples it
  // costs more than the compositing.
  double range[2] = { 0.0, 1.0 };
  if (!this->ColorTransferFunction && !this->OpacityTransferFunction)
  {
    job.Scalars->GetRange(range, 0);
  }
  return afvtk::MakeTransferTable(this->ColorTransferFunction, this->OpacityTransferFunction, range,
                                  this->TableSize, this->ScalarOpacityUnitDistance,
                                  job.Params.Table);
}

std::string vtkAFOverProjection::BuildTwoVariableTable(vtkInformationVector** inputs, Job& job)
{
  std::string problem =
    SameExtentValues(job.Input, inputs[2], "SecondVariable", job.SecondCopy, job.Params.Second);
  if (!problem.empty())
  {
    return "Classification is Two-Variable Materials but " + problem;
  }
  // The table spans the centres and the data of both variables.
  double range[2][2];
  job.Scalars->GetRange(range[0], 0);
  vtkImageData::GetData(inputs[2])->GetPointData()->GetScalars()->GetRange(range[1], 0);
  // The two-variable table's side is min(TableSize, 512), as TableSize's documentation says.
  const int entries = std::clamp(this->TableSize, 2, af::MaximumTable2Entries);
  af::MaterialTable2OverData(af::Materials2FromList(this->Materials2), range, entries,
                             job.Params.Table2, problem);
  job.Params.Table.UnitDistance = this->ScalarOpacityUnitDistance;
  return problem;
}

std::string vtkAFOverProjection::BuildMattes(vtkInformationVector** inputs, Job& job)
{
  af::CompositeParams& params = job.Params;
  if (this->MatteMode != NO_MATTE)
  {
    if (!this->Matte)
    {
      return "MatteMode is In or Out but no matte shape is set; choose a plane, a sphere or a box";
    }
    af::Matte matte;
    const std::string problem = af::MatteFromShape(
      ReadMatteShape(this->Matte), this->MatteMode == MATTE_IN, this->MatteFeather, matte);
    if (!problem.empty())
    {
      return problem;
    }
    params.Mattes.push_back(matte);
  }
  if (this->MaskMode != NO_MATTE)
  {
    const std::string problem =
      SameExtentValues(job.Input, inputs[1], "Mask", job.MaskCopy, params.Mask);
    if (!problem.empty())
    {
      return "MaskMode is In or Out but " + problem;
    }
    params.MaskInside = this->MaskMode == MATTE_IN;
  }
  if (this->DepthCueing > 0)
  {
    af::Matte ramp;
    ramp.Kind = af::Matte::DepthRamp;
    ramp.Strength = this->DepthCueing;
    params.Mattes.push_back(ramp);
  }
  return "";
}

vtkSmartPointer<vtkFloatArray> vtkAFOverProjection::Composite(Job& job, vtkImageData* output)
{
  const af::PyramidGeometry& pyramid = job.Pyramid;
  const af::CompositeParams& params = job.Params;
  job.GradientScale = this->Mode == GRADIENT && !(this->GradientScale > 0)
    ? 0.5 * af::LargestGradient(job.Samples, pyramid)
    : this->GradientScale;
  // Composite, rows in parallel (the tables made once for all of them); a coarser pyramid's
  // rendering is then interpolated onto every detector pixel it spans.
  const af::CompositeTables tables = af::PrepareComposite(params);
  const int components = af::CompositeComponents(params.Mode);
  int detector[4];
  af::DetectorExtent(pyramid, job.ImageSize, detector);
  int extent[6] = { detector[0], detector[1], detector[2], detector[3], 0, 0 };
  output->SetExtent(extent);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->SetSpacing(1.0, 1.0, 1.0);
  auto rendering = vtkSmartPointer<vtkFloatArray>::New();
  rendering->SetName("Rendering");
  rendering->SetNumberOfComponents(components);
  rendering->SetNumberOfTuples(static_cast<vtkIdType>(detector[1] - detector[0] + 1) *
                               (detector[3] - detector[2] + 1));
  const bool coarse = pyramid.PixelStep > 1;
  std::vector<float> coarseImage(
    coarse ? static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() * components : 0);
  float* image = coarse ? coarseImage.data() : rendering->GetPointer(0);
  const double compositeShare = coarse ? 0.9 : 1.0;
  vtkTimerLogScope timer("Over Projection: composite");
  const auto composite = [&](vtkIdType begin, vtkIdType end)
  {
    af::CompositeRows(job.Samples, pyramid, params, tables, job.GradientScale,
                      static_cast<int>(begin), static_cast<int>(end), image);
  };
  const auto upsample = [&](vtkIdType begin, vtkIdType end)
  {
    af::UpsampleImage(image, pyramid, components, detector, static_cast<int>(begin),
                      static_cast<int>(end), rendering->GetPointer(0));
  };
  if (!afvtk::ParallelForWithProgress(this, pyramid.Height(), 0.0, compositeShare, composite) ||
      (coarse &&
       !afvtk::ParallelForWithProgress(this, detector[3] - detector[2] + 1, compositeShare, 1.0,
                                       upsample)))
  {
    return nullptr;
  }
  return rendering;
}

