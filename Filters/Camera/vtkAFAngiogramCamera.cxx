#include "vtkAFAngiogramCamera.h"

#include "afCameraCalibration.h"
#include "afDetectorCamera.h"
#include "afFieldNames.h"
#include "vtkAFCommon.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkAFAngiogramCamera);

namespace
{
/// One named row of values: a column of `count` components in the table and a field-data array.
struct Column
{
  std::string Name;
  std::vector<double> Values;
};

/// A point of the ray from the source through pixel (u, v) at depth `depth` mm (normalised P).
af::Vec3 BackProject(const af::Mat34& P, double u, double v, double depth)
{
  // x = P [X 1] with x2 = depth: M X = depth (u, v, 1) - p4.
  const af::Vec3 rhs = depth * af::Vec3(u, v, 1.0) - P.col(3);
  return P.leftCols<3>().lu().solve(rhs);
}
} // namespace

vtkAFAngiogramCamera::vtkAFAngiogramCamera()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(3);
  this->SetNumberOfOutputPorts(3);
}

void vtkAFAngiogramCamera::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CameraModel: " << this->CameraModel << "\n"
     << indent << "Robust: " << this->Robust << "\n"
     << indent << "InlierThreshold: " << this->InlierThreshold << " px\n"
     << indent << "PixelNoise: " << this->PixelNoise << " px\n"
     << indent << "FocalLength: " << this->FocalLength << " px\n"
     << indent << "UsePiercingPoint: " << this->UsePiercingPoint << "\n"
     << indent << "PiercingPoint: " << this->PiercingPoint[0] << ", " << this->PiercingPoint[1] << "\n"
     << indent << "PixelSpacing: " << this->PixelSpacing << " mm\n"
     << indent << "ImageSize: " << this->ImageSize[0] << " " << this->ImageSize[1] << "\n";
}

int vtkAFAngiogramCamera::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 2 ? "vtkImageData" : "vtkPointSet");
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkAFAngiogramCamera::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 1 ? "vtkPolyData" : "vtkTable");
  return 1;
}

int vtkAFAngiogramCamera::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                      vtkInformationVector* outputs)
{
  vtkTable* table = vtkTable::GetData(outputs, 0);
  vtkPolyData* geometry = vtkPolyData::GetData(outputs, 1);
  vtkTable* residualTable = vtkTable::GetData(outputs, 2);
  table->Initialize();
  geometry->Initialize();
  residualTable->Initialize();
  this->CameraInfo.clear();
  if (!(this->InlierThreshold > 0) || !(this->PixelNoise >= 0) || !std::isfinite(this->PixelNoise) ||
      !(this->FocalLength >= 0) || !std::isfinite(this->FocalLength) || !(this->PixelSpacing >= 0) ||
      !std::isfinite(this->PixelSpacing))
  {
    vtkErrorMacro("Angiogram Camera: InlierThreshold must be positive; PixelNoise, FocalLength and "
                  "PixelSpacing 0 (automatic) or positive.");
    return 0;
  }

  // Pair the markers by label.
  std::map<std::string, af::Vec3> frame, image;
  std::string error = afvtk::ReadLabelledPoints(vtkPointSet::GetData(inputs[0]), "3D marker", frame);
  if (error.empty())
  {
    error = afvtk::ReadLabelledPoints(vtkPointSet::GetData(inputs[1]), "2D marker", image);
  }
  if (!error.empty())
  {
    vtkAFErrorMacro("Angiogram Camera", error);
    return 0;
  }
  std::vector<std::string> labels, unmatched;
  std::vector<af::Vec3> X;
  std::vector<af::Vec2> x;
  for (const auto& [label, pixel] : image)
  {
    const auto partner = frame.find(label);
    if (partner == frame.end())
    {
      unmatched.push_back(label);
      continue;
    }
    labels.push_back(label);
    X.push_back(partner->second);
    x.emplace_back(pixel.x(), pixel.y());
  }
  if (!unmatched.empty())
  {
    std::string list;
    for (const std::string& l : unmatched)
    {
      list += (list.empty() ? "'" : ", '") + l + "'";
    }
    vtkWarningMacro("Angiogram Camera: image markers without a 3D position are left out: " << list << ".");
  }

  // Metadata of the angiogram: size, pixel spacing, source-to-detector distance, piercing point.
  vtkImageData* angiogram = vtkImageData::GetData(inputs[2]);
  int dims[3] = { 0, 0, 0 };
  if (angiogram)
  {
    angiogram->GetDimensions(dims);
  }
  if (this->ImageSize[0] != 0 || this->ImageSize[1] != 0)
  {
    if (this->ImageSize[0] < 1 || this->ImageSize[1] < 1)
    {
      vtkErrorMacro("Angiogram Camera: ImageSize must be 0 0 (the angiogram's) or a positive width "
                    "and height in pixels (got "
                    << this->ImageSize[0] << " x " << this->ImageSize[1] << ").");
      return 0;
    }
    if (angiogram && (dims[0] != this->ImageSize[0] || dims[1] != this->ImageSize[1]))
    {
      vtkWarningMacro("Angiogram Camera: ImageSize " << this->ImageSize[0] << " x "
                                                     << this->ImageSize[1] << " overrides the "
                                                     << dims[0] << " x " << dims[1]
                                                     << " angiogram.");
    }
    dims[0] = this->ImageSize[0];
    dims[1] = this->ImageSize[1];
  }
  std::vector<double> spacing = afvtk::FieldValues(angiogram, "ImagerPixelSpacing");
  if (spacing.empty())
  {
    spacing = afvtk::FieldValues(angiogram, "PixelSpacing");
  }
  const double pixelMm = this->PixelSpacing > 0 ? this->PixelSpacing : spacing.empty() ? 0.0 : spacing[0];
  const std::vector<double> sid = afvtk::FieldValues(angiogram, "SourceToDetectorDistance");
  const std::vector<double> piercing = afvtk::FieldValues(angiogram, "PiercingPoint");
  af::CameraFitOptions options;
  options.Model = static_cast<af::CameraModel>(this->CameraModel);
  options.Robust = this->Robust;
  options.InlierThreshold = this->InlierThreshold;
  options.PixelNoise = this->PixelNoise;
  double f = this->FocalLength;
  if (!(f > 0) && !sid.empty() && !spacing.empty() && spacing[0] > 0)
  {
    f = sid[0] / spacing[0];
  }
  double u0 = this->PiercingPoint[0], v0 = this->PiercingPoint[1];
  if (!this->UsePiercingPoint)
  {
    u0 = v0 = std::nan("");
    if (piercing.size() == 2)
    {
      u0 = piercing[0];
      v0 = piercing[1];
    }
    else if (dims[0] > 0)
    {
      u0 = 0.5 * (dims[0] - 1);
      v0 = 0.5 * (dims[1] - 1);
    }
  }
  if (f > 0 && std::isfinite(u0) && std::isfinite(v0))
  {
    options.HasKnownIntrinsics = true;
    const double fv = spacing.size() == 2 && spacing[1] > 0 && !(this->FocalLength > 0)
      ? sid[0] / spacing[1]
      : f;
    options.KnownK << f, 0.0, u0, 0.0, fv, v0, 0.0, 0.0, 1.0;
  }

  af::CameraFit fit;
  if (!af::CalibrateCamera(X, x, options, fit, error))
  {
    vtkAFErrorMacro("Angiogram Camera", error);
    return 0;
  }
  for (const std::string& w : fit.Warnings)
  {
    vtkAFWarningMacro("Angiogram Camera", w);
  }
  const af::CameraDecomposition& cam = fit.Camera;

  // A ParaView camera: at the source, looking along the optical axis, up = -v (row 0 on top),
  // its focal point at the markers' mean depth.
  double depth = 0.0;
  for (const af::Vec3& p : X)
  {
    depth += af::ProjectiveDepth(fit.P, p) / static_cast<double>(X.size());
  }
  if (dims[0] == 0)
  {
    vtkWarningMacro("Angiogram Camera: the image size is unknown (no angiogram on port 2, ImageSize "
                    "0 0); the view camera and frustum take 2 u0 + 1 by 2 v0 + 1 pixels. Set "
                    "ImageSize or connect the angiogram.");
  }
  const int width = dims[0] > 0 ? dims[0] : static_cast<int>(std::ceil(2 * std::abs(cam.U0) + 1));
  const int height = dims[1] > 0 ? dims[1] : static_cast<int>(std::ceil(2 * cam.V0 + 1));
  const af::ViewCamera view = af::ViewOfDetector(cam, width, height, depth);
  const af::Vec3& focal = view.FocalPoint;
  const af::Vec3& up = view.ViewUp;
  const double viewAngle = view.ViewAngle;
  const double windowCenter[2] = { view.WindowCenter[0], view.WindowCenter[1] };

  // The camera's values, for the table and as field data.
  const auto sd = [](double variance) { return std::sqrt(std::max(0.0, variance)); };
  std::vector<Column> columns = {
    { "RMSResidual", { fit.RmsPx } },
    { "Markers", { static_cast<double>(X.size()) } },
    { "Inliers", { static_cast<double>(std::count(fit.Inliers.begin(), fit.Inliers.end(), true)) } },
    { "FocalLengthPixels", { std::abs(cam.Fu), cam.Fv } },
    { "FocalDistance", { pixelMm > 0 ? 0.5 * (std::abs(cam.Fu) + cam.Fv) * pixelMm : std::nan("") } },
    { "PixelAspect", { cam.Fv / std::abs(cam.Fu) } },
    { "Skew", { cam.Skew } },
    { "PiercingPoint", { cam.U0, cam.V0 } },
    { af::field::SourcePosition, { cam.Source.x(), cam.Source.y(), cam.Source.z() } },
    { "Rotation", std::vector<double>(9) },
    { "SourceStd", { sd(fit.SourceCovariance(0, 0)), sd(fit.SourceCovariance(1, 1)), sd(fit.SourceCovariance(2, 2)) } },
    { "PiercingStd", { sd(fit.PiercingCovariance(0, 0)), sd(fit.PiercingCovariance(1, 1)) } },
    { "PixelNoise", { fit.PixelNoise } },
    { "ConditionNumber", { fit.ConditionNumber } },
    { "Mirrored", { fit.Mirrored ? 1.0 : 0.0 } },
    { "ViewPosition", { cam.Source.x(), cam.Source.y(), cam.Source.z() } },
    { "ViewFocalPoint", { focal.x(), focal.y(), focal.z() } },
    { "ViewUp", { up.x(), up.y(), up.z() } },
    { "ViewAngle", { viewAngle } },
    { "WindowCenter", { windowCenter[0], windowCenter[1] } },
  };
  for (int i = 0; i < 9; ++i)
  {
    columns[9].Values[i] = cam.R(i / 3, i % 3);
  }
  std::vector<double> matrix(12);
  for (int i = 0; i < 12; ++i)
  {
    matrix[i] = fit.P(i / 4, i % 4);
  }
  columns.insert(columns.begin(), { af::field::ProjectionMatrix, matrix });
  if (dims[0] > 0)
  {
    columns.push_back({ af::field::ImageSize, { double(width), double(height) } });
  }
  std::string warnings;
  for (const std::string& w : fit.Warnings)
  {
    warnings += (warnings.empty() ? "" : "\n") + w;
  }
  const std::pair<const char*, std::string> strings[] = {
    { "CameraModel", af::CameraModelName(fit.Model) },
    { "ModelReason", fit.Reason },
    { "Warnings", warnings },
  };

  // Port 0: the table, one row.
  for (const Column& c : columns)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(c.Name.c_str());
    a->SetNumberOfComponents(static_cast<int>(c.Values.size()));
    a->InsertNextTuple(c.Values.data());
    table->AddColumn(a);
  }
  for (const auto& s : strings)
  {
    vtkNew<vtkStringArray> a;
    a->SetName(s.first);
    a->InsertNextValue(s.second);
    table->AddColumn(a);
  }

  // Port 1: source, frustum and rays, the values as field data.
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines, verts;
  vtkNew<vtkStringArray> kind, rayLabel;
  kind->SetName("Kind");
  rayLabel->SetName("Label");
  vtkNew<vtkDoubleArray> rayResidual;
  rayResidual->SetName("Residual");
  vtkNew<vtkIntArray> rayInlier;
  rayInlier->SetName("Inlier");
  const vtkIdType source = points->InsertNextPoint(cam.Source.data());
  verts->InsertNextCell(1, &source);
  kind->InsertNextValue("Source");
  rayLabel->InsertNextValue("");
  rayResidual->InsertNextValue(std::nan(""));
  rayInlier->InsertNextValue(1);
  const double detector = !sid.empty() && sid[0] > 0 ? sid[0] : 1.25 * depth;
  const double corners[4][2] = { { -0.5, -0.5 }, { width - 0.5, -0.5 }, { width - 0.5, height - 0.5 },
                                 { -0.5, height - 0.5 } };
  vtkIdType cornerIds[5];
  for (int c = 0; c < 4; ++c)
  {
    const af::Vec3 p = BackProject(fit.P, corners[c][0], corners[c][1], detector);
    cornerIds[c] = points->InsertNextPoint(p.data());
    const vtkIdType edge[2] = { source, cornerIds[c] };
    lines->InsertNextCell(2, edge);
  }
  cornerIds[4] = cornerIds[0];
  lines->InsertNextCell(5, cornerIds);
  for (int c = 0; c < 5; ++c)
  {
    kind->InsertNextValue("Frustum");
    rayLabel->InsertNextValue("");
    rayResidual->InsertNextValue(std::nan(""));
    rayInlier->InsertNextValue(1);
  }
  for (std::size_t i = 0; i < X.size(); ++i)
  {
    // The ray of the marker's measured pixel, to the marker's depth and a little beyond.
    const double d = 1.15 * af::ProjectiveDepth(fit.P, X[i]);
    const af::Vec3 end = BackProject(fit.P, x[i].x(), x[i].y(), d);
    const vtkIdType ray[2] = { source, points->InsertNextPoint(end.data()) };
    lines->InsertNextCell(2, ray);
    kind->InsertNextValue("Ray");
    rayLabel->InsertNextValue(labels[i]);
    rayResidual->InsertNextValue(fit.Residuals[i]);
    rayInlier->InsertNextValue(fit.Inliers[i] ? 1 : 0);
  }
  geometry->SetPoints(points);
  geometry->SetVerts(verts);
  geometry->SetLines(lines);
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{ kind, rayLabel, rayResidual, rayInlier })
  {
    geometry->GetCellData()->AddArray(a);
  }
  vtkFieldData* fd = geometry->GetFieldData();
  for (const Column& c : columns)
  {
    afvtk::AddValues(fd, c.Name.c_str(), c.Values.data(), static_cast<int>(c.Values.size()));
  }
  for (const auto& s : strings)
  {
    afvtk::AddString(fd, s.first, s.second);
  }

  // Port 2: every marker's residual.
  vtkNew<vtkStringArray> labelColumn;
  labelColumn->SetName("Label");
  vtkNew<vtkDoubleArray> measured, projected, residual;
  measured->SetName("Measured");
  measured->SetNumberOfComponents(2);
  projected->SetName("Projected");
  projected->SetNumberOfComponents(2);
  residual->SetName("Residual");
  vtkNew<vtkIntArray> inlier;
  inlier->SetName("Inlier");
  for (std::size_t i = 0; i < X.size(); ++i)
  {
    const af::Vec2 p = af::Project(fit.P, X[i]);
    labelColumn->InsertNextValue(labels[i]);
    measured->InsertNextTuple2(x[i].x(), x[i].y());
    projected->InsertNextTuple2(p.x(), p.y());
    residual->InsertNextValue(fit.Residuals[i]);
    inlier->InsertNextValue(fit.Inliers[i] ? 1 : 0);
  }
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{ labelColumn, measured, projected, residual, inlier })
  {
    residualTable->AddColumn(a);
  }

  // The summary.
  std::ostringstream info;
  info.setf(std::ios::fixed);
  info.precision(3);
  info << af::CameraModelName(fit.Model) << " camera from " << X.size() << " markers ("
       << std::count(fit.Inliers.begin(), fit.Inliers.end(), true) << " inliers): RMS " << fit.RmsPx
       << " px\nsource (" << cam.Source.x() << ", " << cam.Source.y() << ", " << cam.Source.z()
       << ") mm +- (" << sd(fit.SourceCovariance(0, 0)) << ", " << sd(fit.SourceCovariance(1, 1)) << ", "
       << sd(fit.SourceCovariance(2, 2)) << "); piercing point (" << cam.U0 << ", " << cam.V0
       << ") px; focal length " << std::abs(cam.Fu) << " px";
  if (pixelMm > 0)
  {
    info << " (" << 0.5 * (std::abs(cam.Fu) + cam.Fv) * pixelMm << " mm)";
  }
  info << "\n" << fit.Reason;
  for (const std::string& w : fit.Warnings)
  {
    info << "\nwarning: " << w;
  }
  this->CameraInfo = info.str();
  return 1;
}
