#include "vtkAFStereotacticPhantom.h"

#include "afFieldNames.h"
#include "afPhantomAngiograms.h"
#include "afPhantomScene.h"
#include "afPhantomVolume.h"
#include "vtkAFCommon.h"
#include "vtkAFPipelineKeys.h"

#include <vtkDataObject.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationStringKey.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <cstdio>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkAFStereotacticPhantom);

struct vtkAFStereotacticPhantom::Parameters
{
  af::FrameModel Frame;
  af::AcquisitionParams Acquisition;
  af::AngiographyParams Angiography;
};

namespace
{
const char* const FrameModelName = "AngioFusionPhantom";

// Output ports: the volume, one image per angiogram view (in MakeStereoViews' order), the truth.
constexpr int VolumePort = 0;
constexpr int FirstAngiogramPort = 1;
constexpr int AngiogramCount = 4;
constexpr int TruthPort = FirstAngiogramPort + AngiogramCount;
constexpr int PortCount = TruthPort + 1;

// Sample the volume, a range of slices per call.
struct VolumeSampler
{
  const af::PhantomScene& Scene;
  const af::VolumeGeometry& Geometry;
  const af::AcquisitionParams& Params;
  float* Intensity;
  std::uint8_t* Labels;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    af::SampleVolumeSlices(Scene, Geometry, Params, static_cast<int>(begin), static_cast<int>(end),
                           Intensity, Labels);
  }
};

// Render all views, a range of (view, row) pairs per call.
struct AngiogramRenderer
{
  const af::PhantomScene& Scene;
  const std::vector<af::AngiogramView>& Views;
  const af::AngiographyParams& Params;
  std::vector<float*> Unsubtracted, Subtracted, Markers;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    const int height = Params.ImageDimensions[1];
    for (vtkIdType n = begin; n < end; ++n)
    {
      const int view = static_cast<int>(n / height);
      const int row = static_cast<int>(n % height);
      af::RenderAngiogramRows(Scene, Views[view], Params, view, row, row + 1, Unsubtracted[view],
                              Subtracted[view], Markers[view]);
    }
  }
};

template <class Array>
Array* AddPointArray(vtkImageData* image, const char* name, vtkIdType count)
{
  vtkNew<Array> array;
  array->SetName(name);
  array->SetNumberOfTuples(count);
  image->GetPointData()->AddArray(array);
  return array;
}

// The truth every output carries: the frame's pose, the cameras, the pellets and the rods.
void AddTruth(vtkFieldData* fd, const af::PhantomScene& scene, const af::VolumeGeometry& geometry,
              const std::vector<af::AngiogramView>& views, const std::string& modality)
{
  afvtk::AddMatrix(fd, "FrameFromScanner", geometry.FrameFromScanner);
  afvtk::AddMatrix(fd, "ScannerFromFrame", geometry.ScannerFromFrame);
  afvtk::AddString(fd, "Modality", modality);
  afvtk::AddString(fd, "FrameModelName", scene.GetFrameModel().Name);
  afvtk::AddString(fd, "FrameModel", scene.GetFrameModel().Json);

  vtkNew<vtkDoubleArray> matrices;
  matrices->SetName("ProjectionMatrices");
  matrices->SetNumberOfComponents(12);
  vtkNew<vtkStringArray> viewNames;
  viewNames->SetName("ViewNames");
  for (const af::AngiogramView& view : views)
  {
    double p[12];
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        p[4 * r + c] = view.P(r, c);
      }
    }
    matrices->InsertNextTuple(p);
    viewNames->InsertNextValue(view.Name);
  }
  fd->AddArray(matrices);
  fd->AddArray(viewNames);

  vtkNew<vtkStringArray> pelletLabels;
  pelletLabels->SetName("PelletLabels");
  vtkNew<vtkDoubleArray> pelletPositions;
  pelletPositions->SetName("PelletPositions");
  pelletPositions->SetNumberOfComponents(3);
  for (const af::FramePellet& pellet : scene.GetFrameModel().Pellets)
  {
    pelletLabels->InsertNextValue(pellet.Label);
    pelletPositions->InsertNextTuple(pellet.Position.data());
  }
  fd->AddArray(pelletLabels);
  fd->AddArray(pelletPositions);

  vtkNew<vtkStringArray> rodNames;
  rodNames->SetName("RodNames");
  vtkNew<vtkDoubleArray> rodSegments;
  rodSegments->SetName("RodSegments");
  rodSegments->SetNumberOfComponents(6);
  for (const auto& rod : scene.GetRods())
  {
    const double segment[6] = { rod.Shape.Start.x(), rod.Shape.Start.y(), rod.Shape.Start.z(),
                                rod.Shape.End.x(),   rod.Shape.End.y(),   rod.Shape.End.z() };
    rodNames->InsertNextValue(rod.Name);
    rodSegments->InsertNextTuple(segment);
  }
  fd->AddArray(rodNames);
  fd->AddArray(rodSegments);

  // The head's nested ellipsoids (frame mm): centre, semi-axes, and axes (columns, row-major 3x3).
  vtkNew<vtkStringArray> regionNames;
  regionNames->SetName("RegionNames");
  vtkNew<vtkDoubleArray> regionShapes;
  regionShapes->SetName("RegionEllipsoids");
  regionShapes->SetNumberOfComponents(15);
  for (const auto& region : scene.GetRegions())
  {
    double shape[15];
    for (int i = 0; i < 3; ++i)
    {
      shape[i] = region.Shape.Centre[i];
      shape[3 + i] = region.Shape.SemiAxes[i];
      for (int c = 0; c < 3; ++c)
      {
        shape[6 + 3 * i + c] = region.Shape.Axes(i, c);
      }
    }
    regionNames->InsertNextValue(af::TissueName(region.Inside));
    regionShapes->InsertNextTuple(shape);
  }
  fd->AddArray(regionNames);
  fd->AddArray(regionShapes);
}

void AddViewFieldData(vtkFieldData* fd, const af::AngiogramView& view,
                      const af::PhantomScene& scene)
{
  afvtk::AddMatrix(fd, af::field::ProjectionMatrix, view.P);
  afvtk::AddString(fd, af::field::ViewName, view.Name);
  afvtk::AddString(fd, "ViewDirection", view.Direction);
  afvtk::AddString(fd, "Eye", view.Eye);
  afvtk::AddValues(fd, "GantryAngle", &view.GantryAngle, 1);
  const double spacing[2] = { view.PixelSpacing, view.PixelSpacing };
  afvtk::AddValues(fd, "ImagerPixelSpacing", spacing, 2);
  afvtk::AddValues(fd, "SourceToDetectorDistance", &view.SourceToDetector, 1);
  afvtk::AddValues(fd, "SourceToPatientDistance", &view.SourceToIsocenter, 1);
  afvtk::AddValues(fd, af::field::SourcePosition, view.Source.data(), 3);
  const double piercing[2] = { view.K(0, 2), view.K(1, 2) };
  afvtk::AddValues(fd, "PiercingPoint", piercing, 2);
  const double focal[2] = { view.K(0, 0), view.K(1, 1) };
  afvtk::AddValues(fd, "FocalLengthPixels", focal, 2);

  vtkNew<vtkDoubleArray> projections;
  projections->SetName("PelletProjections");
  projections->SetNumberOfComponents(2);
  vtkNew<vtkUnsignedCharArray> visible;
  visible->SetName("PelletVisible");
  for (const af::FramePellet& pellet : scene.GetFrameModel().Pellets)
  {
    const af::Vec2 x = af::Project(view.P, pellet.Position);
    projections->InsertNextTuple(x.data());
    visible->InsertNextValue(x.x() >= -0.5 && x.y() >= -0.5 && x.x() <= view.Width - 0.5 &&
                             x.y() <= view.Height - 0.5);
  }
  fd->AddArray(projections);
  fd->AddArray(visible);
}

/// The truth table's columns: one row per pellet, rod, vessel joint and vessel segment, its
/// points in frame and scanner mm, its radii and its projection in every view.
class TruthTable
{
public:
  TruthTable(const af::VolumeGeometry& g, const std::vector<af::AngiogramView>& views)
    : Geometry(g)
    , Views(views)
  {
    this->Label->SetName("Label");
    this->Kind->SetName("Kind");
    this->Plate->SetName("Plate");
    const char* const coordinateNames[12] = { "FrameX",      "FrameY",      "FrameZ",
                                              "FrameEndX",   "FrameEndY",   "FrameEndZ",
                                              "ScannerX",    "ScannerY",    "ScannerZ",
                                              "ScannerEndX", "ScannerEndY", "ScannerEndZ" };
    for (const char* name : coordinateNames)
    {
      this->Columns.push_back(vtkSmartPointer<vtkDoubleArray>::New());
      this->Columns.back()->SetName(name);
    }
    for (const af::AngiogramView& view : views)
    {
      for (const char* axis : { "u_", "v_" })
      {
        this->Projections.push_back(vtkSmartPointer<vtkDoubleArray>::New());
        this->Projections.back()->SetName((axis + view.Name).c_str());
      }
    }
    // Radii (mm) of the rows that have one: vessel joints and segments (a segment's at both ends).
    this->Radius->SetName("Radius");
    this->EndRadius->SetName("EndRadius");
  }

  /// A row from frame point a to b (a point: a == b, projected into every view).
  void AddRow(const std::string& l, const char* k, const std::string& p, const af::Vec3& a,
              const af::Vec3& b, bool isPoint, double r0 = std::numeric_limits<double>::quiet_NaN(),
              double r1 = std::numeric_limits<double>::quiet_NaN())
  {
    this->Radius->InsertNextValue(r0);
    this->EndRadius->InsertNextValue(r1);
    this->Label->InsertNextValue(l);
    this->Kind->InsertNextValue(k);
    this->Plate->InsertNextValue(p);
    const af::Vec3 sa = af::TransformPoint(this->Geometry.ScannerFromFrame, a);
    const af::Vec3 sb = af::TransformPoint(this->Geometry.ScannerFromFrame, b);
    const af::Vec3* points[4] = { &a, &b, &sa, &sb };
    for (int n = 0; n < 12; ++n)
    {
      this->Columns[n]->InsertNextValue((*points[n / 3])[n % 3]);
    }
    for (std::size_t v = 0; v < this->Views.size(); ++v)
    {
      const af::Vec2 x = isPoint ? af::Project(this->Views[v].P, a)
                                 : af::Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
      this->Projections[2 * v]->InsertNextValue(x.x());
      this->Projections[2 * v + 1]->InsertNextValue(x.y());
    }
  }

  void WriteTo(vtkTable* table) const
  {
    table->AddColumn(this->Label);
    table->AddColumn(this->Kind);
    table->AddColumn(this->Plate);
    for (auto& c : this->Columns)
    {
      table->AddColumn(c);
    }
    table->AddColumn(this->Radius);
    table->AddColumn(this->EndRadius);
    for (auto& c : this->Projections)
    {
      table->AddColumn(c);
    }
  }

private:
  const af::VolumeGeometry& Geometry;
  const std::vector<af::AngiogramView>& Views;
  vtkNew<vtkStringArray> Label, Kind, Plate;
  std::vector<vtkSmartPointer<vtkDoubleArray>> Columns, Projections;
  vtkNew<vtkDoubleArray> Radius, EndRadius;
};

/// `format` (one %zu) with the number j: the truth table's row labels.
std::string Numbered(const char* format, std::size_t j)
{
  char name[32];
  std::snprintf(name, sizeof(name), format, j);
  return name;
}

void FillTruthTable(vtkTable* table, const af::PhantomScene& scene, const af::VolumeGeometry& g,
                    const std::vector<af::AngiogramView>& views)
{
  TruthTable truth(g, views);
  for (const af::FramePellet& pellet : scene.GetFrameModel().Pellets)
  {
    truth.AddRow(pellet.Label, "Pellet", pellet.Plate, pellet.Position, pellet.Position, true);
  }
  for (const af::FrameLocalizer& loc : scene.GetFrameModel().Localizers)
  {
    for (const auto& sceneRod : scene.GetRods())
    {
      for (const af::FrameRod& rod : loc.Rods)
      {
        if (rod.Name == sceneRod.Name)
        {
          truth.AddRow(rod.Name, "Rod", loc.Plate, rod.Start, rod.End, false);
        }
      }
    }
  }
  // The vessel tree's joints (branch and bend points): targets for triangulation and planning.
  const std::vector<af::Sphere>& joints = scene.GetVesselJoints();
  for (std::size_t j = 0; j < joints.size(); ++j)
  {
    truth.AddRow(Numbered("Vessel-%02zu", j), "VesselJoint", "", joints[j].Centre, joints[j].Centre,
                 true, joints[j].Radius, joints[j].Radius);
  }
  // The vessel tree's segments (truncated cones between joints): centrelines and radii, the
  // truth for distances from a planned path.
  const std::vector<af::Frustum>& segments = scene.GetVesselSegments();
  for (std::size_t j = 0; j < segments.size(); ++j)
  {
    truth.AddRow(Numbered("VesselSegment-%02zu", j), "VesselSegment", "", segments[j].Start,
                 segments[j].End, false, segments[j].StartRadius, segments[j].EndRadius);
  }
  truth.WriteTo(table);
}
/// The phantom's volume sampled onto its grid (Intensity and TissueLabel), progress from 0 to
/// `share`; false when the user aborted.
bool SampleVolume(vtkAlgorithm* algorithm, const af::PhantomScene& scene,
                  const af::VolumeGeometry& geometry, const af::AcquisitionParams& acquisition,
                  double share, vtkImageData* volume)
{
  volume->SetExtent(0, geometry.Dimensions[0] - 1, 0, geometry.Dimensions[1] - 1, 0,
                    geometry.Dimensions[2] - 1);
  volume->SetSpacing(geometry.Spacing.data());
  volume->SetOrigin(geometry.Origin.data());
  volume->SetDirectionMatrix(
    geometry.Direction(0, 0), geometry.Direction(0, 1), geometry.Direction(0, 2),
    geometry.Direction(1, 0), geometry.Direction(1, 1), geometry.Direction(1, 2),
    geometry.Direction(2, 0), geometry.Direction(2, 1), geometry.Direction(2, 2));
  const vtkIdType voxels = volume->GetNumberOfPoints();
  vtkFloatArray* intensity = AddPointArray<vtkFloatArray>(volume, "Intensity", voxels);
  vtkUnsignedCharArray* labels = AddPointArray<vtkUnsignedCharArray>(volume, "TissueLabel", voxels);
  volume->GetPointData()->SetActiveScalars("Intensity");
  const VolumeSampler sampler{ scene, geometry, acquisition, intensity->GetPointer(0),
                               labels->GetPointer(0) };
  return afvtk::ParallelForWithProgress(algorithm, geometry.Dimensions[2], 0.0, share, sampler);
}

/// Every view's angiogram (Unsubtracted, Subtracted, Markers) with the truth and the view's own
/// field data, progress from `share` to 1; false when the user aborted.
bool RenderAngiograms(vtkAlgorithm* algorithm, const af::PhantomScene& scene,
                      const af::VolumeGeometry& geometry,
                      const std::vector<af::AngiogramView>& views,
                      const af::AngiographyParams& angiography, const std::string& modality,
                      double share, const std::vector<vtkImageData*>& angiograms)
{
  const int width = angiography.ImageDimensions[0];
  const int height = angiography.ImageDimensions[1];
  AngiogramRenderer renderer{ scene, views, angiography, {}, {}, {} };
  for (std::size_t v = 0; v < views.size(); ++v)
  {
    vtkImageData* image = angiograms[v];
    image->SetExtent(0, width - 1, 0, height - 1, 0, 0);
    image->SetOrigin(0, 0, 0);
    image->SetSpacing(1, 1, 1);
    const vtkIdType pixels = image->GetNumberOfPoints();
    renderer.Unsubtracted.push_back(
      AddPointArray<vtkFloatArray>(image, "Unsubtracted", pixels)->GetPointer(0));
    renderer.Subtracted.push_back(
      AddPointArray<vtkFloatArray>(image, "Subtracted", pixels)->GetPointer(0));
    renderer.Markers.push_back(
      AddPointArray<vtkFloatArray>(image, "Markers", pixels)->GetPointer(0));
    image->GetPointData()->SetActiveScalars("Unsubtracted");
    AddTruth(image->GetFieldData(), scene, geometry, views, modality);
    AddViewFieldData(image->GetFieldData(), views[v], scene);
  }
  return afvtk::ParallelForWithProgress(algorithm, static_cast<vtkIdType>(views.size()) * height,
                                        share, 1.0, renderer);
}
} // namespace

vtkAFStereotacticPhantom::vtkAFStereotacticPhantom()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(PortCount);
}

vtkAFStereotacticPhantom::~vtkAFStereotacticPhantom() = default;

int vtkAFStereotacticPhantom::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port < 0 || port >= PortCount)
  {
    return 0;
  }
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == TruthPort ? "vtkTable" : "vtkImageData");
  return 1;
}

// Errors are reported once, from RequestData; RequestInformation only needs to know.
#define ReportError(message)                                                                       \
  do                                                                                               \
  {                                                                                                \
    if (report)                                                                                    \
    {                                                                                              \
      vtkErrorMacro(message);                                                                      \
    }                                                                                              \
  } while (false)

bool vtkAFStereotacticPhantom::ReadParameters(Parameters& params, bool report)
{
  std::string error;
  if (!af::GetEmbeddedFrameModel(FrameModelName, params.Frame, error))
  {
    ReportError("The phantom's frame model is missing from this build: " << error);
    return false;
  }
  if (this->Modality != CT && this->Modality != MR)
  {
    ReportError("Modality must be 0 (CT) or 1 (MR), got " << this->Modality);
    return false;
  }
  if (this->SliceOrientation < AXIAL || this->SliceOrientation > SAGITTAL)
  {
    ReportError("SliceOrientation must be 0 (axial), 1 (coronal) or 2 (sagittal), got "
                << this->SliceOrientation);
    return false;
  }
  af::AcquisitionParams& a = params.Acquisition;
  a.Imaging = this->Modality == CT ? af::Modality::CT : af::Modality::MR;
  a.Orientation = static_cast<af::SliceOrientation>(this->SliceOrientation);
  a.SliceDimensions = { this->SliceDimensions[0], this->SliceDimensions[1] };
  a.PixelSpacing = { this->PixelSpacing[0], this->PixelSpacing[1] };
  a.NumberOfSlices = this->NumberOfSlices;
  a.SliceSpacing = this->SliceSpacing;
  a.SliceThickness = this->SliceThickness;
  a.GantryTilt = this->GantryTilt;
  a.FrameRotation = af::Vec3(this->FrameRotation);
  a.FrameTranslation = af::Vec3(this->FrameTranslation);
  a.PartialVolumeSamples = this->PartialVolumeSamples;
  a.NoiseStandardDeviation = this->NoiseStandardDeviation;
  a.Seed = static_cast<std::uint64_t>(static_cast<std::uint32_t>(this->Seed));
  error = af::ValidateAcquisition(a);
  if (!error.empty())
  {
    ReportError("Stereotactic Phantom: " << error << ".");
    return false;
  }

  af::AngiographyParams& g = params.Angiography;
  g.ImageDimensions = { this->AngiogramDimensions[0], this->AngiogramDimensions[1] };
  g.PixelSpacing = this->DetectorPixelSpacing;
  g.SourceToDetector = this->SourceToDetectorDistance;
  g.SourceToIsocenter = this->SourceToIsocenterDistance;
  g.Isocenter = af::Vec3(this->Isocenter);
  g.StereoAngle = this->StereoAngle;
  g.DetectorSubsamples = this->DetectorSubsamples;
  g.NoiseStandardDeviation = this->AngiogramNoise;
  g.Seed = a.Seed;
  const af::PhantomScene scene(params.Frame, a.Imaging);
  error = af::ValidateAngiography(g, scene);
  if (!error.empty())
  {
    ReportError("Stereotactic Phantom: " << error << ".");
    return false;
  }
  return true;
}

#undef ReportError

int vtkAFStereotacticPhantom::RequestInformation(vtkInformation*, vtkInformationVector**,
                                                 vtkInformationVector* outputs)
{
  const int empty[6] = { 0, -1, 0, -1, 0, -1 };
  Parameters params;
  if (!this->ReadParameters(params, /*report=*/false))
  {
    // RequestData reports what is wrong; announce empty images until then.
    for (int port = VolumePort; port < TruthPort; ++port)
    {
      outputs->GetInformationObject(port)->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(),
                                               empty, 6);
      outputs->GetInformationObject(port)->Remove(vtkAFPipelineKeys::PROJECTION_MATRIX());
      outputs->GetInformationObject(port)->Remove(vtkAFPipelineKeys::FRAME_MODEL());
    }
    return 1;
  }

  // The volume: scanner mm, possibly sheared by a gantry tilt.
  vtkInformation* info = outputs->GetInformationObject(VolumePort);
  const af::VolumeGeometry g = af::MakeVolumeGeometry(params.Acquisition);
  afvtk::AnnounceVolume(info, g.Dimensions.data(), g.Origin, g.Spacing, g.Direction);
  // The frame model its field data will name: Frame Localization's frame-axes grid follows from it.
  info->Set(vtkAFPipelineKeys::FRAME_MODEL(), params.Frame.Json.c_str());

  // The angiograms: point (u, v) is pixel (column, row).
  const int width = params.Angiography.ImageDimensions[0];
  const int height = params.Angiography.ImageDimensions[1];
  const int imageExtent[6] = { 0, width - 1, 0, height - 1, 0, 0 };
  const double unitSpacing[3] = { 1.0, 1.0, 1.0 };
  const double zeroOrigin[3] = { 0.0, 0.0, 0.0 };
  // Their cameras follow from the properties: announce them, so that a filter downstream (the
  // Perspective Pyramid) plans its output without running the phantom.
  const std::vector<af::AngiogramView> views = af::MakeStereoViews(params.Angiography);
  for (int port = FirstAngiogramPort; port < TruthPort; ++port)
  {
    vtkInformation* imageInfo = outputs->GetInformationObject(port);
    imageInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(),
                   this->GenerateAngiograms ? imageExtent : empty, 6);
    imageInfo->Set(vtkDataObject::SPACING(), unitSpacing, 3);
    imageInfo->Set(vtkDataObject::ORIGIN(), zeroOrigin, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(imageInfo, VTK_FLOAT, 1);
    if (this->GenerateAngiograms)
    {
      vtkAFPipelineKeys::AnnounceProjection(imageInfo, views[port - FirstAngiogramPort].P);
    }
    else
    {
      imageInfo->Remove(vtkAFPipelineKeys::PROJECTION_MATRIX());
    }
  }
  return 1;
}

int vtkAFStereotacticPhantom::RequestData(vtkInformation*, vtkInformationVector**,
                                          vtkInformationVector* outputs)
{
  Parameters params;
  if (!this->ReadParameters(params, /*report=*/true))
  {
    // Leave no stale result of an earlier, valid run behind.
    for (int port = 0; port < this->GetNumberOfOutputPorts(); ++port)
    {
      if (vtkDataObject* output = vtkDataObject::GetData(outputs, port))
      {
        output->Initialize();
      }
    }
    return 0;
  }
  vtkImageData* volume = vtkImageData::GetData(outputs, VolumePort);
  vtkTable* truth = vtkTable::GetData(outputs, TruthPort);
  std::vector<vtkImageData*> angiograms;
  for (int port = FirstAngiogramPort; port < TruthPort; ++port)
  {
    angiograms.push_back(vtkImageData::GetData(outputs, port));
  }
  if (!volume || !truth || std::count(angiograms.begin(), angiograms.end(), nullptr) > 0)
  {
    vtkErrorMacro("Output data objects are missing or of the wrong type.");
    return 0;
  }

  const af::PhantomScene scene(params.Frame, params.Acquisition.Imaging);
  const af::VolumeGeometry geometry = af::MakeVolumeGeometry(params.Acquisition);
  const std::vector<af::AngiogramView> views = af::MakeStereoViews(params.Angiography);
  assert(views.size() == AngiogramCount);
  const std::string modality = this->Modality == CT ? "CT" : "MR";

  // Sample the volume, then render the angiograms.
  const double volumeShare = this->GenerateAngiograms ? 0.4 : 1.0;
  if (!SampleVolume(this, scene, geometry, params.Acquisition, volumeShare, volume))
  {
    volume->Initialize();
    return 1;
  }
  AddTruth(volume->GetFieldData(), scene, geometry, views, modality);
  afvtk::AddString(volume->GetFieldData(), "IntensityUnits", modality == "CT" ? "HU" : "a.u.");
  afvtk::AddValues(volume->GetFieldData(), "GantryTilt", &this->GantryTilt, 1);
  afvtk::AddValues(volume->GetFieldData(), "SliceStep", geometry.SliceStep().data(), 3);
  afvtk::AddValues(volume->GetFieldData(), "SliceNormal", geometry.SliceNormal.data(), 3);
  afvtk::AddValues(volume->GetFieldData(), "SliceThickness", &this->SliceThickness, 1);
  if (this->GenerateAngiograms &&
      !RenderAngiograms(this, scene, geometry, views, params.Angiography, modality, volumeShare,
                        angiograms))
  {
    for (vtkImageData* image : angiograms)
    {
      image->Initialize();
    }
    return 1;
  }

  FillTruthTable(truth, scene, geometry, views);
  AddTruth(truth->GetFieldData(), scene, geometry, views, modality);
  return 1;
}

void vtkAFStereotacticPhantom::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Modality: " << (this->Modality == CT ? "CT" : "MR") << "\n";
  os << indent << "SliceOrientation: " << this->SliceOrientation << "\n";
  os << indent << "SliceDimensions: " << this->SliceDimensions[0] << " " << this->SliceDimensions[1]
     << "\n";
  os << indent << "PixelSpacing: " << this->PixelSpacing[0] << " " << this->PixelSpacing[1] << "\n";
  os << indent << "NumberOfSlices: " << this->NumberOfSlices << "\n";
  os << indent << "SliceSpacing: " << this->SliceSpacing << "\n";
  os << indent << "SliceThickness: " << this->SliceThickness << "\n";
  os << indent << "GantryTilt: " << this->GantryTilt << "\n";
  os << indent << "FrameRotation: " << this->FrameRotation[0] << " " << this->FrameRotation[1]
     << " " << this->FrameRotation[2] << "\n";
  os << indent << "FrameTranslation: " << this->FrameTranslation[0] << " "
     << this->FrameTranslation[1] << " " << this->FrameTranslation[2] << "\n";
  os << indent << "PartialVolumeSamples: " << this->PartialVolumeSamples << "\n";
  os << indent << "NoiseStandardDeviation: " << this->NoiseStandardDeviation << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "GenerateAngiograms: " << this->GenerateAngiograms << "\n";
  os << indent << "AngiogramDimensions: " << this->AngiogramDimensions[0] << " "
     << this->AngiogramDimensions[1] << "\n";
  os << indent << "DetectorPixelSpacing: " << this->DetectorPixelSpacing << "\n";
  os << indent << "SourceToDetectorDistance: " << this->SourceToDetectorDistance << "\n";
  os << indent << "SourceToIsocenterDistance: " << this->SourceToIsocenterDistance << "\n";
  os << indent << "Isocenter: " << this->Isocenter[0] << " " << this->Isocenter[1] << " "
     << this->Isocenter[2] << "\n";
  os << indent << "StereoAngle: " << this->StereoAngle << "\n";
  os << indent << "DetectorSubsamples: " << this->DetectorSubsamples << "\n";
  os << indent << "AngiogramNoise: " << this->AngiogramNoise << "\n";
}
