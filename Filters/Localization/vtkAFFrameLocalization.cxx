#include "vtkAFFrameLocalization.h"

#include "afAffineResample.h"
#include "afFrameAcceptance.h"
#include "afFrameGrid.h"
#include "afFrameLocalization.h"
#include "afLocalizationInputs.h"
#include "afLocalizationReport.h"
#include "afRodDetection.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "vtkAFPipelineKeys.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationStringKey.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkAFFrameLocalization);

/// Every property and input of one run, read and checked once (ReadParams).
struct vtkAFFrameLocalizationParams
{
  vtkImageData* Image = nullptr;
  afvtk::VolumeInput Volume;
  af::SliceStack Stack; ///< the volume's slices, scanner mm
  af::FrameModel Model;
  std::string Modality; ///< "CT" or "MR"
  af::ModalityLocalizers Localizers;
  double Threshold = 0.0;        ///< image units: the property, or the histogram's
  std::string ThresholdRule;     ///< how the threshold was chosen, in words
  std::vector<af::Vec3> Picked; ///< the picked rod sections, scanner mm (empty: detect them)
};

namespace
{
const char* const RodNames[3] = { "first", "diagonal", "second" };

std::string StringField(vtkDataObject* data, const char* name)
{
  auto* a =
    data ? vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name)) : nullptr;
  return a && a->GetNumberOfValues() > 0 ? a->GetValue(0) : std::string();
}

/// The frame model a FrameModel property names ("Automatic": the volume's field data).
bool ReadModel(const std::string& name, const std::string& file, vtkDataObject* image,
               af::FrameModel& model, std::string& error)
{
  if (name == "Automatic")
  {
    const std::string json = StringField(image, "FrameModel");
    if (json.empty())
    {
      error = "the volume names no frame model (field data \"FrameModel\"); choose the frame "
              "model by name or from a file";
      return false;
    }
    if (!af::ParseFrameModel(json, model, error))
    {
      error = "the volume's frame model is invalid: " + error;
      return false;
    }
    return true;
  }
  return name == "File" ? af::ReadFrameModelFile(file, model, error)
                        : af::GetEmbeddedFrameModel(name, model, error);
}

void AddSummary(vtkFieldData* fd, const af::FrameLocalizationResult& r, const std::string& modality,
                double threshold, const af::FrameModel& model, int transformModel)
{
  static const char* const models[3] = { "Rigid", "Similarity", "Affine" };
  afvtk::AddMatrix(fd, "FrameFromScanner", r.FrameFromScanner);
  afvtk::AddMatrix(fd, "ScannerFromFrame", af::Mat4(r.FrameFromScanner.inverse()));
  const std::pair<const char*, double> values[] = {
    { "RMSResidual", r.RmsResidual },
    { "MaxResidual", r.MaxResidual },
    { "RodRMSResidual", r.RodRms },
    { "SlicesUsed", r.SlicesUsed },
    { "SectionsUsed", r.SectionsUsed },
    { "Outliers", r.Outliers },
    { "OffRod", r.OffRod },
    { "Scale", r.Scale },
    { "Threshold", threshold },
  };
  for (const auto& v : values)
  {
    afvtk::AddValues(fd, v.first, &v.second, 1);
  }
  afvtk::AddString(fd, "Modality", modality);
  afvtk::AddString(fd, "FrameModelName", model.Name);
  afvtk::AddString(fd, "FrameModel", model.Json);
  afvtk::AddString(fd, "TransformModel", models[transformModel]);
  std::string warnings;
  for (const std::string& w : r.Warnings)
  {
    warnings += (warnings.empty() ? "" : "\n") + w;
  }
  afvtk::AddString(fd, "LocalizationWarnings", warnings);
}

/// Port 1: every section at its frame position, with what the localisation says of it.
void WriteSections(const std::vector<af::RodPoint>& points, const af::FrameModel& model,
                   const std::vector<af::SectionReport>& reports, vtkPolyData* sectionsOut)
{
  vtkNew<vtkPoints> framePoints;
  framePoints->SetDataTypeToDouble();
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkStringArray> labels, localizers, rods, excluded;
  excluded->SetName("Excluded");
  labels->SetName("Label");
  localizers->SetName("Localizer");
  rods->SetName("Rod");
  vtkNew<vtkIntArray> sliceIds, used, assigned;
  sliceIds->SetName("Slice");
  used->SetName("Used");
  assigned->SetName("Assigned");
  vtkNew<vtkDoubleArray> scannerPositions, modelPositions, residuals;
  scannerPositions->SetName("ScannerPosition");
  scannerPositions->SetNumberOfComponents(3);
  modelPositions->SetName("ModelPosition");
  modelPositions->SetNumberOfComponents(3);
  residuals->SetName("Residual");
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const af::SectionReport& r = reports[i];
    verts->InsertNextCell(1);
    verts->InsertCellPoint(framePoints->InsertNextPoint(r.Frame.data()));
    const bool isAssigned = r.Localizer >= 0;
    const std::string name = isAssigned ? model.Localizers[r.Localizer].Name : "";
    const std::string rod = isAssigned ? RodNames[r.Rod] : "";
    labels->InsertNextValue(isAssigned ? name + "/" + rod : "");
    localizers->InsertNextValue(name);
    rods->InsertNextValue(rod);
    sliceIds->InsertNextValue(points[i].Slice);
    used->InsertNextValue(r.Used ? 1 : 0);
    excluded->InsertNextValue(r.Excluded);
    assigned->InsertNextValue(isAssigned ? 1 : 0);
    scannerPositions->InsertNextTuple(points[i].Scanner.data());
    modelPositions->InsertNextTuple(r.Model.data());
    residuals->InsertNextValue(r.Residual);
  }
  sectionsOut->SetPoints(framePoints);
  sectionsOut->SetVerts(verts);
  vtkPointData* pd = sectionsOut->GetPointData();
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
         labels, localizers, rods, sliceIds, used, excluded, assigned, scannerPositions,
         modelPositions, residuals })
  {
    pd->AddArray(a);
  }
}

/// Port 2: one row per slice holding sections, with the slice's own fit.
void WriteSlices(const af::FrameLocalizationResult& result, vtkTable* slicesOut)
{
  vtkNew<vtkIntArray> sliceColumn, sectionColumn, usedColumn, hasColumn;
  sliceColumn->SetName("Slice");
  sectionColumn->SetName("Sections");
  usedColumn->SetName("Used");
  hasColumn->SetName("HasTransform");
  vtkNew<vtkDoubleArray> rmsColumn, mmColumn, degColumn, translationColumn, matrixColumn;
  rmsColumn->SetName("RMSResidual");
  mmColumn->SetName("DeviationMm");
  degColumn->SetName("DeviationDegrees");
  translationColumn->SetName("Translation");
  translationColumn->SetNumberOfComponents(3);
  matrixColumn->SetName("FrameFromScanner");
  matrixColumn->SetNumberOfComponents(16);
  vtkNew<vtkIntArray> offRodColumn;
  offRodColumn->SetName("OffRod");
  const std::vector<int> offRod = af::OffRodPerSlice(result);
  for (std::size_t row = 0; row < result.Slices.size(); ++row)
  {
    const af::SliceLocalization& s = result.Slices[row];
    offRodColumn->InsertNextValue(offRod[row]);
    sliceColumn->InsertNextValue(s.Slice);
    sectionColumn->InsertNextValue(s.Sections);
    usedColumn->InsertNextValue(s.Used);
    hasColumn->InsertNextValue(s.HasTransform ? 1 : 0);
    rmsColumn->InsertNextValue(s.Rms);
    mmColumn->InsertNextValue(s.DeviationMm);
    degColumn->InsertNextValue(s.DeviationDegrees);
    const af::Vec3 t = s.FrameFromScanner.topRightCorner<3, 1>();
    const double nan = std::nan("");
    const double tuple[3] = { s.HasTransform ? t.x() : nan, s.HasTransform ? t.y() : nan,
                              s.HasTransform ? t.z() : nan };
    translationColumn->InsertNextTuple(tuple);
    double m[16];
    for (int r = 0; r < 16; ++r)
    {
      m[r] = s.HasTransform ? s.FrameFromScanner(r / 4, r % 4) : nan;
    }
    matrixColumn->InsertNextTuple(m);
  }
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
         sliceColumn, sectionColumn, usedColumn, offRodColumn, rmsColumn, hasColumn, mmColumn,
         degColumn, translationColumn, matrixColumn })
  {
    slicesOut->AddColumn(a);
  }
}
} // namespace

vtkAFFrameLocalization::vtkAFFrameLocalization()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
}

void vtkAFFrameLocalization::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FrameModel: " << this->FrameModel << "\n"
     << indent << "FrameModelFile: " << this->FrameModelFile << "\n"
     << indent << "Modality: " << this->Modality << "\n"
     << indent << "AutomaticThreshold: " << this->AutomaticThreshold << "\n"
     << indent << "Threshold: " << this->Threshold << "\n"
     << indent << "TransformModel: " << this->TransformModel << "\n"
     << indent << "RejectOutliers: " << this->RejectOutliers << "\n"
     << indent << "OutlierFactor: " << this->OutlierFactor << "\n"
     << indent << "CollinearityTolerance: " << this->CollinearityTolerance << " mm\n"
     << indent << "MaxObliquity: " << this->MaxObliquity << " degrees\n"
     << indent << "OutputGeometry: " << this->OutputGeometry << "\n"
     << indent << "OutputSpacing: " << this->OutputSpacing << " mm\n";
}

int vtkAFFrameLocalization::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkImageData" : "vtkPointSet");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkAFFrameLocalization::FillOutputPortInformation(int port, vtkInformation* info)
{
  static const char* const types[3] = { "vtkImageData", "vtkPolyData", "vtkTable" };
  info->Set(vtkDataObject::DATA_TYPE_NAME(), types[port]);
  return 1;
}

int vtkAFFrameLocalization::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                               vtkInformationVector* outputs)
{
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  vtkInformation* out = outputs->GetInformationObject(0);
  out->Remove(vtkAFPipelineKeys::GEOMETRY_FROM_DATA());
  af::GridGeometry grid;
  if (!afvtk::GridFromInformation(in, grid))
  {
    return 1;
  }
  if (this->OutputGeometry == RESAMPLE_TO_FRAME_AXES)
  {
    // The frame-axes grid depends on the model only, so it is known before the data: the named
    // model, or the one the input announces it will carry ("Automatic"). A model that cannot be
    // read is reported by RequestData, with an empty output.
    af::FrameModel model;
    std::string error;
    const char* announced = vtkAFPipelineKeys::Announcing(in, vtkAFPipelineKeys::FRAME_MODEL())
                              ->Get(vtkAFPipelineKeys::FRAME_MODEL());
    const bool automatic = this->FrameModel == "Automatic";
    const bool known = automatic
      ? announced && af::ParseFrameModel(announced, model, error)
      : ReadModel(this->FrameModel, this->FrameModelFile, nullptr, model, error);
    const double voxel = af::FrameAxesVoxel(this->OutputSpacing, grid.Spacing);
    if (known && !model.Localizers.empty() && std::isfinite(voxel) && voxel > 0)
    {
      const af::GridGeometry frame = af::FrameAxesGrid(model, voxel);
      afvtk::AnnounceVolume(out, frame.Dimensions.data(), frame.Origin, frame.Spacing,
                            frame.Direction);
      return 1;
    }
    // An automatic model that the input does not announce comes with the data: so does the grid.
    afvtk::SetGridInformation(out, grid);
    if (automatic && !announced)
    {
      out->Set(vtkAFPipelineKeys::GEOMETRY_FROM_DATA(), 1);
    }
    return 1;
  }
  // Rewritten geometry: the input's samples, so its extent; but the origin, spacing and direction
  // follow the frameFromScanner fitted to the data, unknown until RequestData has run. Announce
  // the extent only, and say that the rest comes with the data (as vtkResampleToImage announces
  // only the extent when its bounds come from its input's data).
  const int extent[6] = { 0, grid.Dimensions[0] - 1, 0, grid.Dimensions[1] - 1,
                          0, grid.Dimensions[2] - 1 };
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  out->Remove(vtkDataObject::ORIGIN());
  out->Remove(vtkDataObject::SPACING());
  out->Remove(vtkDataObject::DIRECTION());
  out->Set(vtkAFPipelineKeys::GEOMETRY_FROM_DATA(), 1);
  // The input's own samples, so its scalars' type.
  if (in->Has(vtkDataObject::POINT_DATA_VECTOR()))
  {
    out->CopyEntry(in, vtkDataObject::POINT_DATA_VECTOR(), 1);
  }
  return 1;
}

int vtkAFFrameLocalization::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                                vtkInformationVector*)
{
  afvtk::RequestWholeInput(inputs);
  return 1;
}

int vtkAFFrameLocalization::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                        vtkInformationVector* outputs)
{
  vtkImageData* volumeOut = vtkImageData::GetData(outputs, 0);
  vtkPolyData* sectionsOut = vtkPolyData::GetData(outputs, 1);
  vtkTable* slicesOut = vtkTable::GetData(outputs, 2);
  volumeOut->Initialize();
  sectionsOut->Initialize();
  slicesOut->Initialize();
  this->LocalizationInfo.clear();

  // Read and check every property and input, find the rod sections, locate the frame.
  vtkAFFrameLocalizationParams p;
  std::vector<af::RodPoint> points;
  af::FrameLocalizationResult result;
  bool aborted = false;
  std::string problem = this->ReadParams(inputs, p);
  if (problem.empty())
  {
    problem = this->FindSections(p, points, aborted);
  }
  if (problem.empty() && !aborted)
  {
    problem = this->Localize(p, points, result);
  }
  if (aborted)
  {
    return 1;
  }
  if (!problem.empty())
  {
    vtkAFErrorMacro("Frame Localization", problem);
    return 0;
  }
  this->UpdateProgress(0.85);

  // Write the outputs: the volume, its sections, its slices, and the fit on each.
  this->WriteVolume(p, result, volumeOut, aborted);
  if (aborted)
  {
    volumeOut->Initialize();
    return 1;
  }
  WriteSections(points, p.Model,
                af::ReportSections(points, p.Model, result, this->CollinearityTolerance),
                sectionsOut);
  WriteSlices(result, slicesOut);
  for (vtkDataObject* out :
       std::initializer_list<vtkDataObject*>{ volumeOut, sectionsOut, slicesOut })
  {
    if (out != volumeOut)
    {
      out->GetFieldData()->Initialize();
    }
    AddSummary(out->GetFieldData(), result, p.Modality, p.Threshold, p.Model,
               this->TransformModel);
  }
  this->LocalizationInfo =
    af::LocalizationSummary(p.Model, p.Modality, { !p.Picked.empty(), p.Threshold, p.ThresholdRule },
                            p.Localizers.Localizers, result, this->TransformModel == RIGID);
  this->UpdateProgress(1.0);
  return 1;
}

std::string vtkAFFrameLocalization::ReadParams(vtkInformationVector** inputs,
                                               vtkAFFrameLocalizationParams& p) const
{
  // The properties.
  if (!(this->OutlierFactor > 0) || !(this->CollinearityTolerance > 0) ||
      !(this->MaxObliquity > 0 && this->MaxObliquity < 80) || !std::isfinite(this->Threshold) ||
      !(this->OutputSpacing >= 0 && std::isfinite(this->OutputSpacing)))
  {
    return "OutlierFactor and CollinearityTolerance must be positive, MaxObliquity between 0 and "
           "80 degrees, Threshold finite and OutputSpacing 0 (automatic) or positive";
  }

  // The volume and its slices.
  p.Image = vtkImageData::GetData(inputs[0]);
  std::string error = afvtk::ReadVolumeInput(p.Image, nullptr, p.Volume);
  if (!error.empty())
  {
    return error;
  }
  const int* dims = p.Volume.Dimensions;
  p.Stack.Origin = p.Volume.Origin;
  p.Stack.ScannerFromIndex = p.Volume.Direction * p.Volume.Spacing.asDiagonal();
  p.Stack.Dimensions = { dims[0], dims[1], dims[2] };
  if (!p.Stack.ScannerFromIndex.allFinite() ||
      std::abs(p.Stack.ScannerFromIndex.determinant()) < 1e-12)
  {
    return "the volume's direction matrix is singular or not finite; fix the volume's geometry";
  }

  // The frame model, the modality and the localizers it images.
  if (!ReadModel(this->FrameModel, this->FrameModelFile, p.Image, p.Model, error))
  {
    return error;
  }
  p.Modality = af::ResolveModality(this->Modality == CT ? "CT" : this->Modality == MR ? "MR" : "",
                                   StringField(p.Image, "Modality"), p.Volume.Minimum, error);
  if (p.Modality.empty())
  {
    return error;
  }
  p.Localizers = af::LocalizersFor(p.Model, p.Modality);
  if (p.Localizers.Localizers.empty())
  {
    return "frame model \"" + p.Model.Name + "\" has no N-localizer for " + p.Modality +
      "; choose the frame model that was imaged";
  }

  // The threshold: the property, or the histogram's for the modality.
  p.Threshold = this->Threshold;
  p.ThresholdRule = "set by the user";
  const std::size_t count = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  if (this->AutomaticThreshold &&
      !af::AutomaticRodThreshold(p.Volume.Data, count, p.Modality, p.Threshold, p.ThresholdRule))
  {
    return "the volume has a single value; there are no rods to find";
  }

  // The picked rod sections, if any.
  if (vtkPointSet* picked = vtkPointSet::GetData(inputs[1]))
  {
    for (vtkIdType i = 0; i < picked->GetNumberOfPoints(); ++i)
    {
      double x[3];
      picked->GetPoint(i, x);
      p.Picked.emplace_back(x);
    }
  }
  return "";
}

std::string vtkAFFrameLocalization::FindSections(const vtkAFFrameLocalizationParams& p,
                                                 std::vector<af::RodPoint>& points, bool& aborted)
{
  if (!p.Picked.empty())
  {
    return af::SnapPickedSections(p.Picked, p.Stack, points);
  }
  af::RodDetectionParams detection;
  detection.Threshold = p.Threshold;
  detection.RodDiameter = p.Localizers.RodDiameter;
  detection.MaxLength = af::MaxRodSectionLength(p.Localizers.RodDiameter,
                                                p.Localizers.RodAngleDegrees, this->MaxObliquity,
                                                p.Stack.ScannerFromIndex);
  const int* dims = p.Volume.Dimensions;
  const std::size_t sliceSize = static_cast<std::size_t>(dims[0]) * dims[1];
  std::vector<std::vector<af::RodSection>> found(dims[2]);
  aborted = !afvtk::ParallelForWithProgress(
    this, dims[2], 0.0, 0.8,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType k = begin; k < end; ++k)
      {
        const af::SliceImage slice{ p.Volume.Data + k * sliceSize, dims[0], dims[1],
                                    p.Volume.Spacing.x(), p.Volume.Spacing.y() };
        found[k] = af::DetectRodSections(slice, detection);
      }
    });
  if (aborted)
  {
    return "";
  }
  points = af::RodPointsOfSlices(found, p.Stack);
  if (points.empty())
  {
    std::ostringstream problem;
    problem << "no rod sections found in any slice at threshold " << p.Threshold << " ("
            << p.ThresholdRule
            << "); check the modality and the threshold, and that the localizer rods are inside "
               "the volume";
    return problem.str();
  }
  return "";
}

std::string vtkAFFrameLocalization::Localize(const vtkAFFrameLocalizationParams& p,
                                             const std::vector<af::RodPoint>& points,
                                             af::FrameLocalizationResult& result)
{
  af::FrameLocalizationParams params;
  params.Localizers = p.Localizers.Localizers;
  params.Model = static_cast<af::TransformModel>(this->TransformModel);
  params.RejectOutliers = this->RejectOutliers;
  params.OutlierFactor = this->OutlierFactor;
  params.CollinearityTolerance = this->CollinearityTolerance;
  params.MaxObliquityDegrees = this->MaxObliquity;
  params.SliceSpacing = p.Stack.ScannerFromIndex.col(2).norm();
  // LPS scanner coordinates are patient coordinates: the frame's nominal orientation applies.
  params.HasNominal = af::NominalFrameFromPatient(p.Model, params.NominalFrameFromScanner);
  params.HasStack = true;
  params.RequireEverySlice = p.Picked.empty();
  params.Stack = p.Stack;
  std::string error;
  if (!af::LocalizeFrame(points, p.Model, params, result, error))
  {
    // The same sections may fit another shipped frame: name it.
    const std::string better = af::SuggestFrameModel(points, p.Modality, p.Model.Name, params);
    if (!better.empty())
    {
      error +=
        "; this looks like " + af::FrameModelPhrase(better) + ": set FrameModel to " + better;
    }
    return error;
  }
  for (const std::string& w : result.Warnings)
  {
    vtkAFWarningMacro("Frame Localization", w);
  }
  return "";
}

void vtkAFFrameLocalization::WriteVolume(const vtkAFFrameLocalizationParams& p,
                                         const af::FrameLocalizationResult& result,
                                         vtkImageData* volumeOut, bool& aborted)
{
  const af::GridGeometry scannerGrid = afvtk::GridOf(p.Volume);
  if (this->OutputGeometry == REWRITE_GEOMETRY)
  {
    // The same samples; the fit moves the grid.
    volumeOut->ShallowCopy(p.Image);
    const af::GridGeometry frame = af::FrameGridOf(scannerGrid, result.FrameFromScanner);
    afvtk::SetImageGeometry(volumeOut, frame.Dimensions.data(), frame.Origin, frame.Spacing,
                            frame.Direction);
    return;
  }
  // Resample onto the frame-axes grid: cubic B-spline coefficients, then one value per voxel.
  const af::GridGeometry grid =
    af::FrameAxesGrid(p.Model, af::FrameAxesVoxel(this->OutputSpacing, p.Volume.Spacing));
  std::vector<float> coefficients(p.Volume.Data, p.Volume.Data + scannerGrid.Count());
  int inDims[3] = { scannerGrid.Dimensions[0], scannerGrid.Dimensions[1],
                    scannerGrid.Dimensions[2] };
  for (int axis = 0; axis < 3 && !aborted; ++axis)
  {
    const auto items = static_cast<vtkIdType>(af::PrefilterWorkItems(inDims, axis));
    aborted = !afvtk::ParallelForWithProgress(
      this, items, 0.85, 0.85,
      [&](vtkIdType b, vtkIdType e)
      { af::BSplinePrefilterAxis(coefficients.data(), inDims, axis, b, e); });
  }
  if (aborted)
  {
    return;
  }
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName(p.Volume.ArrayName.c_str());
  scalars->SetNumberOfValues(static_cast<vtkIdType>(grid.Count()));
  const af::Mat4 scannerFromFrame = result.FrameFromScanner.inverse();
  aborted = !afvtk::ParallelForWithProgress(
    this, static_cast<vtkIdType>(grid.Count()), 0.85, 0.95,
    [&](vtkIdType b, vtkIdType e)
    {
      af::ResampleAffine(coefficients.data(), scannerGrid, grid, scannerFromFrame,
                         af::Kernel::CubicBSpline, static_cast<float>(p.Volume.Minimum), b, e,
                         scalars->GetPointer(0));
    });
  if (aborted)
  {
    return;
  }
  afvtk::SetImageGeometry(volumeOut, grid.Dimensions.data(), grid.Origin, grid.Spacing,
                          grid.Direction);
  volumeOut->GetPointData()->SetScalars(scalars);
  volumeOut->GetFieldData()->ShallowCopy(p.Image->GetFieldData());
}
