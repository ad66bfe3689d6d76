#include "vtkAFFrameLocalization.h"

#include "afAffineResample.h"
#include "afFrameAcceptance.h"
#include "afFrameLocalization.h"
#include "afRodDetection.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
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

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

vtkStandardNewMacro(vtkAFFrameLocalization);

namespace
{
const char* const RodNames[3] = { "first", "diagonal", "second" };

std::string StringField(vtkDataObject* data, const char* name)
{
  auto* a =
    data ? vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name)) : nullptr;
  return a && a->GetNumberOfValues() > 0 ? a->GetValue(0) : std::string();
}

/// The grid of frame axes that covers the model's localizers with a 10 mm margin.
af::GridGeometry FrameAxesGrid(const af::FrameModel& model, double voxel)
{
  af::Vec3 lo = af::Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const af::FrameLocalizer& l : model.Localizers)
  {
    for (const af::FrameRod& rod : l.Rods)
    {
      lo = lo.cwiseMin(rod.Start).cwiseMin(rod.End);
      hi = hi.cwiseMax(rod.Start).cwiseMax(rod.End);
    }
  }
  af::GridGeometry grid;
  grid.Spacing = af::Vec3::Constant(voxel);
  grid.Origin = lo - af::Vec3::Constant(10.0);
  for (int a = 0; a < 3; ++a)
  {
    grid.Dimensions[a] = static_cast<int>(std::ceil((hi[a] - lo[a] + 20.0) / voxel)) + 1;
  }
  return grid;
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
  af::GridGeometry grid;
  if (!afvtk::GridFromInformation(in, grid))
  {
    return 1;
  }
  if (this->OutputGeometry == RESAMPLE_TO_FRAME_AXES)
  {
    // The frame-axes grid depends on the model only, so it is known before the data.
    af::FrameModel model;
    std::string error;
    const bool named = this->FrameModel == "File"
      ? af::ReadFrameModelFile(this->FrameModelFile, model, error)
      : af::GetEmbeddedFrameModel(this->FrameModel, model, error);
    const double voxel = this->OutputSpacing > 0 ? this->OutputSpacing : grid.Spacing.minCoeff();
    if (named && !model.Localizers.empty() && std::isfinite(voxel) && voxel > 0)
    {
      const af::GridGeometry frame = FrameAxesGrid(model, voxel);
      afvtk::AnnounceVolume(out, frame.Dimensions.data(), frame.Origin, frame.Spacing,
                            frame.Direction);
      return 1;
    }
  }
  afvtk::SetGridInformation(out, grid);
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

  // Check the properties.
  if (!(this->OutlierFactor > 0) || !(this->CollinearityTolerance > 0) ||
      !(this->MaxObliquity > 0 && this->MaxObliquity < 80) || !std::isfinite(this->Threshold) ||
      !(this->OutputSpacing >= 0 && std::isfinite(this->OutputSpacing)))
  {
    vtkErrorMacro("Frame Localization: OutlierFactor and CollinearityTolerance must be positive, "
                  "MaxObliquity between 0 and 80 degrees, Threshold finite and OutputSpacing 0 "
                  "(automatic) or positive.");
    return 0;
  }

  // Read the volume.
  vtkImageData* image = vtkImageData::GetData(inputs[0]);
  afvtk::VolumeInput volume;
  std::string error = afvtk::ReadVolumeInput(image, nullptr, volume);
  if (!error.empty())
  {
    vtkAFErrorMacro("Frame Localization", error);
    return 0;
  }
  const int* dims = volume.Dimensions;
  const af::Mat3 scannerFromIndex = volume.Direction * volume.Spacing.asDiagonal();
  if (!scannerFromIndex.allFinite() || std::abs(scannerFromIndex.determinant()) < 1e-12)
  {
    vtkErrorMacro("Frame Localization: the volume's direction matrix is singular or not finite; "
                  "fix the volume's geometry.");
    return 0;
  }

  // The frame model.
  af::FrameModel model;
  if (this->FrameModel == "Automatic")
  {
    const std::string json = StringField(image, "FrameModel");
    if (json.empty())
    {
      vtkErrorMacro("Frame Localization: the volume names no frame model (field data "
                    "\"FrameModel\"); choose the frame model by name or from a file.");
      return 0;
    }
    if (!af::ParseFrameModel(json, model, error))
    {
      vtkErrorMacro("Frame Localization: the volume's frame model is invalid: " << error << ".");
      return 0;
    }
  }
  else if (this->FrameModel == "File")
  {
    if (!af::ReadFrameModelFile(this->FrameModelFile, model, error))
    {
      vtkAFErrorMacro("Frame Localization", error);
      return 0;
    }
  }
  else if (!af::GetEmbeddedFrameModel(this->FrameModel, model, error))
  {
    vtkAFErrorMacro("Frame Localization", error);
    return 0;
  }

  // The modality, its localizers and the threshold.
  std::string modality = this->Modality == CT ? "CT" : this->Modality == MR ? "MR" : "";
  if (modality.empty())
  {
    modality = StringField(image, "Modality");
    if (modality.empty())
    {
      modality = volume.Minimum < -500.0 ? "CT" : "MR";
    }
    if (modality != "CT" && modality != "MR")
    {
      vtkErrorMacro("Frame Localization: the volume's modality is \""
                    << modality << "\"; rods are found in CT or MR: set Modality.");
      return 0;
    }
  }
  af::FrameLocalizationParams params;
  double rodDiameter = 0.0, rodAngle = 0.0;
  for (std::size_t i = 0; i < model.Localizers.size(); ++i)
  {
    const af::FrameLocalizer& l = model.Localizers[i];
    if (!l.UsedBy(modality))
    {
      continue;
    }
    params.Localizers.push_back(static_cast<int>(i));
    rodDiameter = std::max(rodDiameter, l.RodDiameter);
    const af::Vec3 up = (l.Rods[0].End - l.Rods[0].Start).normalized();
    const af::Vec3 diagonal = (l.Rods[1].End - l.Rods[1].Start).normalized();
    rodAngle =
      std::max(rodAngle, af::Degrees(std::acos(std::min(1.0, std::abs(up.dot(diagonal))))));
  }
  if (params.Localizers.empty())
  {
    vtkErrorMacro("Frame Localization: frame model \""
                  << model.Name << "\" has no N-localizer for " << modality
                  << "; choose the frame model that was imaged.");
    return 0;
  }
  double threshold = this->Threshold;
  std::string rule = "set by the user";
  const std::size_t count = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  if (this->AutomaticThreshold &&
      !af::AutomaticRodThreshold(volume.Data, count, modality, threshold, rule))
  {
    vtkErrorMacro("Frame Localization: the volume has a single value; there are no rods to find.");
    return 0;
  }

  // Rod sections: picked on port 1, or found slice by slice.
  std::vector<af::RodPoint> points;
  const af::Mat3 indexFromScanner = scannerFromIndex.inverse();
  vtkPointSet* picked = vtkPointSet::GetData(inputs[1]);
  const bool usePicked = picked && picked->GetNumberOfPoints() > 0;
  if (usePicked)
  {
    for (vtkIdType i = 0; i < picked->GetNumberOfPoints(); ++i)
    {
      double x[3];
      picked->GetPoint(i, x);
      const af::Vec3 index = indexFromScanner * (af::Vec3(x) - volume.Origin);
      const double k = std::round(index.z());
      if (!index.allFinite() || std::abs(index.z() - k) > 0.25 || k < 0 || k >= dims[2])
      {
        vtkErrorMacro("Frame Localization: picked point "
                      << i << " lies at slice index " << index.z()
                      << ", not on a slice of the volume; pick the rod sections on "
                         "the volume's slices.");
        return 0;
      }
      points.push_back({ static_cast<int>(k), af::Vec3(x) });
    }
  }
  else
  {
    af::RodDetectionParams detection;
    detection.Threshold = threshold;
    detection.RodDiameter = rodDiameter;
    // The most oblique rod, tilted by up to MaxObliquity more, through one slice spacing.
    const double steepest = af::Radians(std::min(80.0, rodAngle + this->MaxObliquity));
    const double sliceStep =
      std::abs((scannerFromIndex.col(2))
                 .dot(scannerFromIndex.col(0).cross(scannerFromIndex.col(1)).normalized()));
    detection.MaxLength = rodDiameter / std::cos(steepest) + sliceStep * std::tan(steepest);
    const std::size_t sliceSize = static_cast<std::size_t>(dims[0]) * dims[1];
    std::vector<std::vector<af::RodSection>> found(dims[2]);
    const bool finished = afvtk::ParallelForWithProgress(
      this, dims[2], 0.0, 0.8,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType k = begin; k < end; ++k)
        {
          const af::SliceImage slice{ volume.Data + k * sliceSize, dims[0], dims[1],
                                      volume.Spacing.x(), volume.Spacing.y() };
          found[k] = af::DetectRodSections(slice, detection);
        }
      });
    if (!finished)
    {
      return 1;
    }
    for (int k = 0; k < dims[2]; ++k)
    {
      for (const af::RodSection& s : found[k])
      {
        points.push_back({ k, volume.Origin + scannerFromIndex * af::Vec3(s.I, s.J, k) });
      }
    }
    if (points.empty())
    {
      vtkErrorMacro("Frame Localization: no rod sections found in any slice at threshold "
                    << threshold << " (" << rule
                    << "); check the modality and the threshold, "
                       "and that the localizer rods are inside the volume.");
      return 0;
    }
  }

  // Locate the frame.
  params.Model = static_cast<af::TransformModel>(this->TransformModel);
  params.RejectOutliers = this->RejectOutliers;
  params.OutlierFactor = this->OutlierFactor;
  params.CollinearityTolerance = this->CollinearityTolerance;
  params.MaxObliquityDegrees = this->MaxObliquity;
  params.SliceSpacing = scannerFromIndex.col(2).norm();
  // LPS scanner coordinates are patient coordinates: the frame's nominal orientation applies.
  params.HasNominal = af::NominalFrameFromPatient(model, params.NominalFrameFromScanner);
  params.HasStack = true;
  params.RequireEverySlice = !usePicked;
  params.Stack.Origin = volume.Origin;
  params.Stack.ScannerFromIndex = scannerFromIndex;
  params.Stack.Dimensions = { dims[0], dims[1], dims[2] };
  af::FrameLocalizationResult result;
  if (!af::LocalizeFrame(points, model, params, result, error))
  {
    // The same sections may fit another shipped frame: name it.
    const std::string better = af::SuggestFrameModel(points, modality, model.Name, params);
    if (!better.empty())
    {
      error +=
        "; this looks like " + af::FrameModelPhrase(better) + ": set FrameModel to " + better;
    }
    vtkAFErrorMacro("Frame Localization", error);
    return 0;
  }
  for (const std::string& w : result.Warnings)
  {
    vtkAFWarningMacro("Frame Localization", w);
  }
  const af::Mat4& frameFromScanner = result.FrameFromScanner;
  this->UpdateProgress(0.85);

  // Port 0: the volume in frame coordinates.
  if (this->OutputGeometry == REWRITE_GEOMETRY)
  {
    volumeOut->ShallowCopy(image);
    const af::Mat3 frameFromIndex = frameFromScanner.topLeftCorner<3, 3>() * scannerFromIndex;
    af::Vec3 spacing;
    af::Mat3 direction;
    for (int c = 0; c < 3; ++c)
    {
      spacing[c] = frameFromIndex.col(c).norm();
      direction.col(c) = frameFromIndex.col(c) / spacing[c];
    }
    afvtk::SetImageGeometry(volumeOut, dims, af::TransformPoint(frameFromScanner, volume.Origin),
                            spacing, direction);
  }
  else
  {
    const double voxel = this->OutputSpacing > 0 ? this->OutputSpacing : volume.Spacing.minCoeff();
    const af::GridGeometry grid = FrameAxesGrid(model, voxel);
    const std::size_t n =
      static_cast<std::size_t>(grid.Dimensions[0]) * grid.Dimensions[1] * grid.Dimensions[2];
    std::vector<float> coefficients(volume.Data, volume.Data + count);
    int inDims[3] = { dims[0], dims[1], dims[2] };
    for (int axis = 0; axis < 3; ++axis)
    {
      const auto items = static_cast<vtkIdType>(af::PrefilterWorkItems(inDims, axis));
      if (!afvtk::ParallelForWithProgress(this, items, 0.85, 0.85,
                                          [&](vtkIdType b, vtkIdType e) {
                                            af::BSplinePrefilterAxis(coefficients.data(), inDims,
                                                                     axis, b, e);
                                          }))
      {
        volumeOut->Initialize();
        return 1;
      }
    }
    vtkNew<vtkFloatArray> scalars;
    scalars->SetName(volume.ArrayName.c_str());
    scalars->SetNumberOfValues(static_cast<vtkIdType>(n));
    const af::Mat4 scannerFromFrame = frameFromScanner.inverse();
    const af::GridGeometry inputGrid = afvtk::GridOf(volume);
    if (!afvtk::ParallelForWithProgress(this, static_cast<vtkIdType>(n), 0.85, 0.95,
                                        [&](vtkIdType b, vtkIdType e)
                                        {
                                          af::ResampleAffine(coefficients.data(), inputGrid, grid,
                                                             scannerFromFrame,
                                                             af::Kernel::CubicBSpline,
                                                             static_cast<float>(volume.Minimum), b,
                                                             e, scalars->GetPointer(0));
                                        }))
    {
      volumeOut->Initialize();
      return 1;
    }
    afvtk::SetImageGeometry(volumeOut, grid.Dimensions.data(), grid.Origin, grid.Spacing,
                            grid.Direction);
    volumeOut->GetPointData()->SetScalars(scalars);
    volumeOut->GetFieldData()->ShallowCopy(image->GetFieldData());
  }

  // Port 1: every section at its frame position.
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
  std::vector<double> pointResidual(points.size(), std::nan(""));
  std::vector<int> pointUsed(points.size(), 0);
  std::vector<std::string> pointExcluded(points.size());
  std::vector<af::Vec3> pointModel(points.size(), af::Vec3::Constant(std::nan("")));
  for (const af::NSection& s : result.Sections)
  {
    const af::FrameLocalizer& l = model.Localizers[s.Localizer];
    const double gate = 0.5 * l.RodDiameter + this->CollinearityTolerance;
    std::ostringstream why;
    why.setf(std::ios::fixed);
    why.precision(2);
    if (s.OffRod)
    {
      why << "off its rod: a parallel-rod section " << s.RodDistance
          << " mm from its rod, more than " << gate << " mm (radius + collinearity tolerance)";
    }
    else if (s.Outlier)
    {
      why << "outlier: diagonal residual " << s.Residual << " mm";
    }
    for (int r = 0; r < 3; ++r)
    {
      pointUsed[s.Points[r]] = s.Used ? 1 : 0;
      pointExcluded[s.Points[r]] = why.str();
      if (r == 1)
      {
        pointResidual[s.Points[r]] = s.Residual;
        pointModel[s.Points[r]] = s.Frame;
        continue;
      }
      // A parallel-rod section: its model position is the nearest point of its rod.
      const af::Vec3 p = af::TransformPoint(frameFromScanner, points[s.Points[r]].Scanner);
      const af::Vec3 u = (l.Rods[r].End - l.Rods[r].Start).normalized();
      const af::Vec3 d = p - l.Rods[r].Start;
      pointResidual[s.Points[r]] = (d - d.dot(u) * u).norm();
      pointModel[s.Points[r]] = l.Rods[r].Start + d.dot(u) * u;
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const af::Vec3 p = af::TransformPoint(frameFromScanner, points[i].Scanner);
    verts->InsertNextCell(1);
    verts->InsertCellPoint(framePoints->InsertNextPoint(p.data()));
    const int l = result.PointLocalizer[i];
    const std::string name = l >= 0 ? model.Localizers[l].Name : "";
    const std::string rod = l >= 0 ? RodNames[result.PointRod[i]] : "";
    labels->InsertNextValue(l >= 0 ? name + "/" + rod : "");
    localizers->InsertNextValue(name);
    rods->InsertNextValue(rod);
    sliceIds->InsertNextValue(points[i].Slice);
    used->InsertNextValue(pointUsed[i]);
    excluded->InsertNextValue(l >= 0 ? pointExcluded[i] : "not assigned to a localizer");
    assigned->InsertNextValue(l >= 0 ? 1 : 0);
    scannerPositions->InsertNextTuple(points[i].Scanner.data());
    modelPositions->InsertNextTuple(pointModel[i].data());
    residuals->InsertNextValue(pointResidual[i]);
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

  // Port 2: the slices.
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
  std::map<int, int> offRodBySlice;
  for (const af::NSection& s : result.Sections)
  {
    offRodBySlice[s.Slice] += s.OffRod ? 1 : 0;
  }
  for (const af::SliceLocalization& s : result.Slices)
  {
    offRodColumn->InsertNextValue(offRodBySlice[s.Slice]);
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

  // The transform and residuals on every output.
  for (vtkDataObject* out :
       std::initializer_list<vtkDataObject*>{ volumeOut, sectionsOut, slicesOut })
  {
    if (out != volumeOut)
    {
      out->GetFieldData()->Initialize();
    }
    AddSummary(out->GetFieldData(), result, modality, threshold, model, this->TransformModel);
  }

  // The summary for the GUI.
  std::ostringstream info;
  info.setf(std::ios::fixed);
  info.precision(3);
  info << "Frame \"" << model.Name << "\", " << modality << ", "
       << (usePicked ? "picked sections"
                     : "threshold " + std::to_string(threshold) + " (" + rule + ")")
       << "\n"
       << result.SectionsUsed << " N sections used in " << result.SlicesUsed << " slices ("
       << result.Outliers << " outliers, " << result.OffRod << " off their rods):";
  for (int l : params.Localizers)
  {
    info << " " << model.Localizers[l].Name << " " << result.SectionsPerLocalizer[l] << "/"
         << result.ExpectedPerLocalizer[l];
  }
  info << " (sections found / slices that clearly cut the localizer)";
  info << "\nresidual RMS " << result.RmsResidual << " mm (max " << result.MaxResidual
       << "), parallel rods " << result.RodRms << " mm";
  if (this->TransformModel != RIGID)
  {
    info << ", scale " << result.Scale;
  }
  for (const std::string& w : result.Warnings)
  {
    info << "\nwarning: " << w;
  }
  this->LocalizationInfo = info.str();
  this->UpdateProgress(1.0);
  return 1;
}
