#include "vtkAFPerspectivePyramid.h"

#include "afBrickMap.h"
#include "afFieldNames.h"
#include "afPerspectivePyramid.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "vtkAFPipelineKeys.h"
#include "vtkAFPyramidRecord.h"
#include "vtkAFRenderingCamera.h"
#include "vtkAFPieces.h"

#include <vtkAlgorithmOutput.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationIntegerVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkMatrix3x3.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTimerLog.h>

#include <sstream>

vtkStandardNewMacro(vtkAFPerspectivePyramid);

vtkAFProcessRequestMacro(vtkAFPerspectivePyramid);
vtkInformationKeyRestrictedMacro(vtkAFPerspectivePyramid, IMAGE_SIZE, IntegerVector, 2);

namespace
{
constexpr double PrepareShare = 0.2; // of the progress bar, for the low-pass and the prefilter

/// The camera's P and image size (ImageSize when set, else the camera's); "" or what to fix.
std::string ReadCamera(vtkDataObject* camera, const int imageSize[2], af::Mat34& P, int size[2])
{
  size[0] = size[1] = 0;
  const std::string problem = afvtk::ReadRenderingCamera(camera, P, size);
  if (!problem.empty())
  {
    return problem;
  }
  if (imageSize[0] != 0 || imageSize[1] != 0)
  {
    size[0] = imageSize[0];
    size[1] = imageSize[1];
  }
  if (size[0] < 1 || size[1] < 1)
  {
    return "the image size is unknown: set ImageSize (width and height in pixels) or connect a "
           "camera that carries it (Angiogram Camera with its angiogram, or the angiogram)";
  }
  return "";
}

/// What the inputs announce of what the pyramid's extent depends on.
enum class AnnouncedInput
{
  All,          ///< the volume's grid and the camera are announced: plan from them
  OnlyWithData, ///< the volume's grid or the camera is only known from the data
  Nothing       ///< an input is missing or empty: nothing to plan (RequestData reports it)
};

/// The volume's grid, the camera's P and the image size (ImageSize when set, else the camera's
/// extent) from the inputs' pipeline information alone.
AnnouncedInput ReadAnnouncedInputs(vtkInformationVector** inputs, const int imageSize[2],
                                   af::GridGeometry& grid, af::Mat34& P, int size[2])
{
  vtkInformation* volume = inputs[0]->GetInformationObject(0);
  vtkInformation* camera =
    inputs[1]->GetNumberOfInformationObjects() ? inputs[1]->GetInformationObject(0) : nullptr;
  if (!volume || !camera)
  {
    return AnnouncedInput::Nothing; // RequestData says what to connect
  }
  // The volume: its announced grid, unless its origin, spacing and direction come with its data
  // (a volume localised with rewritten geometry, or derived from one).
  if (volume->Has(vtkAFPipelineKeys::GEOMETRY_FROM_DATA()) ||
      !volume->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return AnnouncedInput::OnlyWithData;
  }
  if (!afvtk::GridFromInformation(volume, grid))
  {
    return AnnouncedInput::Nothing; // an empty volume: RequestData reports it
  }
  // The camera: its announced P (the phantom's angiograms), and the image's size from its extent
  // unless ImageSize is set; or a camera held as data by a trivial producer (a table made in
  // Python, the representation's view camera), which is its own announcement. A camera fitted to
  // data (Angiogram Camera's table) announces none.
  size[0] = size[1] = 0;
  if (vtkDataObject* held = vtkAFPipelineKeys::HeldData(camera))
  {
    return ReadCamera(held, imageSize, P, size).empty() ? AnnouncedInput::All
                                                        : AnnouncedInput::Nothing;
  }
  if (!vtkAFPipelineKeys::AnnouncedProjection(camera, P))
  {
    return AnnouncedInput::OnlyWithData;
  }
  if (imageSize[0] != 0 || imageSize[1] != 0)
  {
    size[0] = imageSize[0];
    size[1] = imageSize[1];
  }
  else if (camera->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    int extent[6];
    camera->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
    size[0] = extent[1] - extent[0] + 1;
    size[1] = extent[3] - extent[2] + 1;
  }
  return size[0] >= 1 && size[1] >= 1 ? AnnouncedInput::All : AnnouncedInput::Nothing;
}

/// The same from the inputs' data, brought up to date for it (see the comment inside).
bool ReadUpstreamData(vtkAlgorithm* pyramid, const int imageSize[2], af::GridGeometry& grid,
                      af::Mat34& P, int size[2])
{
  // What cannot be announced before the data exists: a volume whose geometry follows a fit to its
  // own data (Frame Localization's rewritten geometry: frameFromScanner is fitted in its
  // RequestData), and a camera whose P follows a fit to data (Angiogram Camera fits P to the
  // markers found in the angiogram). The
  // pyramid's extent is a function of both, so for these inputs the only exact announcement is
  // the one made from their data: bring them up to date here. This is the one place where a
  // filter updates its upstream pipeline from RequestInformation; it ends when every such
  // producer can announce its result before it executes, which for a fit it cannot.
  // Only the first of ParaView's MPI ranks computes (vtkAFPieces.h): the others announce nothing
  // rather than compute their inputs whole.
  if (!afvtk::OnFirstRank())
  {
    return false;
  }
  vtkDataObject* data[2] = { nullptr, nullptr };
  for (int port = 0; port < 2; ++port)
  {
    vtkAlgorithmOutput* connection =
      pyramid->GetNumberOfInputConnections(port) ? pyramid->GetInputConnection(port, 0) : nullptr;
    if (!connection)
    {
      return false;
    }
    afvtk::UpdateAsFirstPiece(connection);
    data[port] = connection->GetProducer()->GetOutputDataObject(connection->GetIndex());
  }
  auto* volume = vtkImageData::SafeDownCast(data[0]);
  if (!volume || volume->GetNumberOfPoints() == 0 ||
      !ReadCamera(data[1], imageSize, P, size).empty())
  {
    return false;
  }
  grid = afvtk::GridOfImage(volume);
  return true;
}

/// What the pyramid is, for Over Projection and the representation (vtkAFPyramidRecord.h).
void WriteRecord(const af::PyramidGeometry& pyramid, const af::PyramidParams& params,
                 const af::GridGeometry& grid, vtkDataObject* camera, vtkImageData* output)
{
  afvtk::PyramidRecord record;
  record.Geometry = pyramid;
  record.ImageSize = { params.ImageSize[0], params.ImageSize[1] };
  record.Interpolation = af::KernelName(params.Interpolation);
  record.HasVolume = true;
  record.Volume = grid;
  record.VolumeEndsAtOuterSamples = params.EndAtOuterSamples;
  if (auto* name =
        vtkStringArray::SafeDownCast(camera->GetFieldData()->GetAbstractArray(af::field::ViewName)))
  {
    if (name->GetNumberOfValues() > 0)
    {
      record.ViewName = name->GetValue(0);
    }
  }
  afvtk::WritePyramidRecord(record, output);
}
} // namespace

void vtkAFPerspectivePyramid::FillParams(af::PyramidParams& params) const
{
  params.SliceSpacing = this->SliceSpacing;
  params.DepthRange[0] = this->DepthRange[0];
  params.DepthRange[1] = this->DepthRange[1];
  params.Interpolation = static_cast<af::Kernel>(this->Interpolation);
  params.Antialiasing = static_cast<af::Antialias>(this->Antialiasing);
  params.MaximumSlices = this->MaximumSlices;
  params.Feather = this->Feather;
  params.PixelStep = this->PixelStep;
  params.EndAtOuterSamples = this->VolumeEdges == OUTER_SAMPLE_CENTRES;
}

vtkAFPerspectivePyramid::vtkAFPerspectivePyramid()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

void vtkAFPerspectivePyramid::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ImageSize: " << this->ImageSize[0] << " " << this->ImageSize[1] << "\n"
     << indent << "SliceSpacing: " << this->SliceSpacing << " mm\n"
     << indent << "DepthRange: " << this->DepthRange[0] << " " << this->DepthRange[1] << " mm\n"
     << indent << "Interpolation: " << this->Interpolation << "\n"
     << indent << "VolumeEdges: " << this->VolumeEdges << "\n"
     << indent << "Antialiasing: " << this->Antialiasing << "\n"
     << indent << "FillWithMinimum: " << this->FillWithMinimum << "\n"
     << indent << "OutsideValue: " << this->OutsideValue << "\n"
     << indent << "MaximumSlices: " << this->MaximumSlices << "\n"
     << indent << "PixelStep: " << this->PixelStep << "\n"
     << indent << "Feather: " << this->Feather << " mm\n";
}

int vtkAFPerspectivePyramid::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkImageData" : "vtkDataObject");
  if (port == 1)
  {
    // Optional for the executive only, so that a missing camera reaches RequestData and gets a
    // message that says what to connect.
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkAFPerspectivePyramid::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                                vtkInformationVector* outputs)
{
  // The extent depends on the volume's grid and on the camera. Both are read from what the inputs
  // announce; a plan that fails here is reported by RequestData.
  vtkInformation* out = outputs->GetInformationObject(0);
  out->Set(vtkDataObject::ORIGIN(), 0.0, 0.0, 0.0);
  out->Set(vtkDataObject::SPACING(), 1.0, 1.0, 1.0);
  out->Remove(vtkAFPipelineKeys::GEOMETRY_FROM_DATA()); // this announcement is exact
  af::GridGeometry grid;
  af::Mat34 P;
  af::PyramidParams params;
  const AnnouncedInput announced =
    ReadAnnouncedInputs(inputs, this->ImageSize, grid, P, params.ImageSize);
  if (announced == AnnouncedInput::Nothing)
  {
    return 1;
  }
  if (announced == AnnouncedInput::OnlyWithData &&
      !ReadUpstreamData(this, this->ImageSize, grid, P, params.ImageSize))
  {
    return 1;
  }
  this->FillParams(params);
  af::PyramidGeometry pyramid;
  if (!af::PlanPyramid(grid, P, params, pyramid).empty())
  {
    return 1;
  }
  const int whole[6] = { pyramid.I0, pyramid.I1, pyramid.J0, pyramid.J1, 0, pyramid.Slices - 1 };
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole, 6);
  out->Set(vtkDataObject::SPACING(), pyramid.PixelStep, pyramid.PixelStep, 1.0);
  const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; // pixel columns, rows, slices
  out->Set(vtkDataObject::DIRECTION(), identity, 9);
  out->Set(IMAGE_SIZE(), params.ImageSize, 2);
  vtkDataObject::SetPointDataActiveScalarInfo(out, VTK_FLOAT, 1);
  return 1;
}

int vtkAFPerspectivePyramid::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                 vtkInformationVector*)
{
  // Any output sample may need any voxel; the camera (an angiogram, maybe) is read whole.
  afvtk::RequestWholeInput(inputs);
  for (int c = 0; c < inputs[1]->GetNumberOfInformationObjects(); ++c)
  {
    vtkInformation* camera = inputs[1]->GetInformationObject(c);
    if (camera->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      camera->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
                  camera->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
  return 1;
}

/// What the warp reads of a volume: the volume read once, and what the kernel reads of it.
struct vtkAFPreparedVolume
{
  afvtk::VolumeInputCache Input;
  std::vector<float> Samples; ///< low-passed and/or B-spline coefficients; empty: the voxels
  af::BrickMap Bricks;        ///< of what the linear kernel reads (its vector kernel's layout)
  bool Prepared = false;
  double Blur = 0.0;
  int Kernel = -1;
};

vtkAFPerspectivePyramid::~vtkAFPerspectivePyramid() = default;

std::string vtkAFPerspectivePyramid::ReadVolume(vtkImageData* input, vtkDataArray* chosen)
{
  if (!this->Prepared)
  {
    this->Prepared = std::make_unique<vtkAFPreparedVolume>();
  }
  vtkAFPreparedVolume& p = *this->Prepared;
  const std::string problem = p.Input.Read(input, chosen);
  if (!problem.empty() || p.Input.Changed())
  {
    // A new volume (or none): forget what was prepared from the old one.
    p.Samples.clear();
    p.Bricks = af::BrickMap();
    p.Prepared = false;
  }
  return problem;
}

const float* vtkAFPerspectivePyramid::PreparedSamples(const af::PyramidGeometry& pyramid,
                                                      const af::PyramidParams& params)
{
  vtkAFPreparedVolume& p = *this->Prepared;
  const int kernel = static_cast<int>(params.Interpolation);
  if (!p.Prepared || p.Blur != pyramid.BlurSigma() || p.Kernel != kernel)
  {
    double progress = 0.0;
    bool aborted = false;
    int step = 0;
    const auto parallel =
      [&](std::size_t count, const std::function<void(std::size_t, std::size_t)>& work)
    {
      const double next = PrepareShare * std::min(1.0, ++step / 6.0);
      aborted = aborted ||
        !afvtk::ParallelForWithProgress(this, static_cast<vtkIdType>(count), progress, next,
                                        [&](vtkIdType b, vtkIdType e) { work(b, e); });
      progress = next;
    };
    const float* voxels = p.Input.Volume().Data;
    p.Samples = af::PreparePyramidInput(voxels, p.Input.Grid(), pyramid, params, parallel);
    p.Bricks = params.Interpolation == af::Kernel::Linear && !aborted
      ? af::BuildBrickMap(p.Samples.empty() ? voxels : p.Samples.data(), p.Input.Grid())
      : af::BrickMap();
    p.Prepared = !aborted;
    p.Blur = pyramid.BlurSigma();
    p.Kernel = kernel;
    if (aborted)
    {
      return nullptr;
    }
  }
  return p.Samples.empty() ? p.Input.Volume().Data : p.Samples.data();
}

std::string vtkAFPerspectivePyramid::PlanFromInputs(vtkImageData* input, vtkDataArray* chosen,
                                                    vtkDataObject* camera,
                                                    af::PyramidParams& params,
                                                    af::PyramidGeometry& pyramid)
{
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return "the Input holds no volume; connect a CT or MR volume (vtkImageData with point "
           "scalars) in the camera's coordinates";
  }
  std::string problem;
  af::Mat34 P;
  {
    vtkTimerLogScope timer("Perspective Pyramid: read the volume");
    problem = this->ReadVolume(input, chosen);
  }
  if (!problem.empty())
  {
    return problem;
  }
  problem = ReadCamera(camera, this->ImageSize, P, params.ImageSize);
  if (!problem.empty())
  {
    return problem;
  }
  this->FillParams(params);
  const afvtk::VolumeInput& volume = this->Prepared->Input.Volume();
  params.Fill = static_cast<float>(this->FillWithMinimum ? volume.Minimum : this->OutsideValue);
  // The volume's grid as RequestInformation planned it.
  return af::PlanPyramid(afvtk::GridOfImage(input), P, params, pyramid);
}

vtkFloatArray* vtkAFPerspectivePyramid::SampleBuffer(vtkIdType count)
{
  // A previous pyramid's buffer when the size is the same (a new view of the same volume): its
  // pages are already mapped; touching 256 MB of fresh pages costs more than the warp itself.
  // A buffer is reused only when nothing else holds it (no output of ours, no copy downstream).
  vtkSmartPointer<vtkFloatArray>* free = nullptr;
  for (auto& buffer : this->Buffers)
  {
    if (buffer && buffer->GetReferenceCount() == 1 && buffer->GetNumberOfTuples() == count)
    {
      free = &buffer;
      break;
    }
  }
  if (!free)
  {
    // Replace one that is not of this size or not free, the older first.
    free = &this->Buffers[0];
    for (auto& buffer : this->Buffers)
    {
      if (!buffer || buffer->GetNumberOfTuples() != count || buffer->GetReferenceCount() == 1)
      {
        free = &buffer;
        break;
      }
    }
    // Fresh memory: the first touch of 4 kB pages costs more than the warp of a large pyramid.
    *free = vtkSmartPointer<vtkFloatArray>::Take(afvtk::NewLargeFloatArray(count));
    if (!*free)
    {
      return nullptr;
    }
  }
  // The one used now goes second, so that the older is tried first next time.
  std::swap(*free, this->Buffers[1]);
  return this->Buffers[1];
}

int vtkAFPerspectivePyramid::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                         vtkInformationVector* outputs)
{
  vtkImageData* output = vtkImageData::GetData(outputs, 0);
  output->Initialize();
  // Each phase is a timer-log event (ParaView's Tools > Timer Log), for profiling a new view.
  vtkImageData* input = vtkImageData::GetData(inputs[0]);
  vtkDataObject* camera =
    inputs[1]->GetNumberOfInformationObjects() ? vtkDataObject::GetData(inputs[1]) : nullptr;
  af::PyramidParams params;
  af::PyramidGeometry pyramid;
  const std::string problem =
    this->PlanFromInputs(input, this->GetInputArrayToProcess(0, inputs), camera, params, pyramid);
  if (!problem.empty())
  {
    vtkAFErrorMacro("Perspective Pyramid", problem);
    return 0;
  }

  // The samples the kernel reads (low-passed, B-spline coefficients), then one slice per task.
  const float* samples = nullptr;
  {
    vtkTimerLogScope timer("Perspective Pyramid: low-pass and prefilter");
    samples = this->PreparedSamples(pyramid, params);
  }
  if (!samples)
  {
    return 1;
  }
  const vtkIdType count =
    static_cast<vtkIdType>(pyramid.Width()) * pyramid.Height() * pyramid.Slices;
  vtkFloatArray* scalars = this->SampleBuffer(count);
  if (!scalars)
  {
    vtkErrorMacro("Perspective Pyramid: no memory for " << count
                                                        << " samples; raise SliceSpacing "
                                                           "or PixelStep.");
    return 0;
  }
  const afvtk::VolumeInput& volume = this->Prepared->Input.Volume();
  scalars->SetName(volume.ArrayName.c_str());
  float* result = scalars->GetPointer(0);
  const af::GridGeometry grid = afvtk::GridOfImage(input);
  const af::BrickMap* bricks =
    this->Prepared->Bricks.Voxels.empty() ? nullptr : &this->Prepared->Bricks;
  {
    vtkTimerLogScope timer("Perspective Pyramid: resample the slices");
    if (!afvtk::ParallelForWithProgress(this, pyramid.Slices, PrepareShare, 1.0,
                                        [&](vtkIdType begin, vtkIdType end)
                                        {
                                          af::ResamplePyramidSlices(
                                            samples, grid, pyramid, params, static_cast<int>(begin),
                                            static_cast<int>(end), result, bricks);
                                        }))
    {
      return 1;
    }
  }
  int extent[6] = { pyramid.I0, pyramid.I1, pyramid.J0, pyramid.J1, 0, pyramid.Slices - 1 };
  output->SetExtent(extent);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->SetSpacing(pyramid.PixelStep, pyramid.PixelStep, 1.0);
  output->GetPointData()->SetScalars(scalars);
  WriteRecord(pyramid, params, grid, camera, output);
  return 1;
}
