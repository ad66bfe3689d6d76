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

constexpr const char* Label = "Angiogram Camera";

/// The markers paired by label: frame positions X and pixels x, in the same order.
struct Markers
{
  std::vector<std::string> Labels;
  std::vector<af::Vec3> X;
  std::vector<af::Vec2> x;
  std::vector<std::string> Unmatched; ///< image markers with no frame position
};

/// Pair the 3D markers (frame mm) and the 2D markers (pixels) by label; "" or what to fix.
std::string PairMarkers(vtkPointSet* frameMarkers, vtkPointSet* imageMarkers, Markers& m)
{
  std::map<std::string, af::Vec3> frame, image;
  std::string error = afvtk::ReadLabelledPoints(frameMarkers, "3D marker", frame);
  if (error.empty())
  {
    error = afvtk::ReadLabelledPoints(imageMarkers, "2D marker", image);
  }
  if (!error.empty())
  {
    return error;
  }
  for (const auto& [label, pixel] : image)
  {
    const auto partner = frame.find(label);
    if (partner == frame.end())
    {
      m.Unmatched.push_back(label);
      continue;
    }
    m.Labels.push_back(label);
    m.X.push_back(partner->second);
    m.x.emplace_back(pixel.x(), pixel.y());
  }
  return "";
}

/// What the angiogram (or the properties that override it) says of the camera: the image size,
/// the pixel spacing and the source-to-detector distance.
struct Detector
{
  int Size[2] = { 0, 0 };       ///< 0 0: unknown
  std::vector<double> Spacing;  ///< mm, from the field data
  double PixelMm = 0.0;         ///< PixelSpacing, else the field data's; 0: unknown
  std::vector<double> Distance; ///< SourceToDetectorDistance, mm
  std::vector<double> Piercing; ///< PiercingPoint, px
};

/// A standard deviation from a variance (0 for a negative one, rounding's).
double Deviation(double variance)
{
  return std::sqrt(std::max(0.0, variance));
}

/// The detector from the angiogram and the properties that override it (ImageSize, PixelSpacing);
/// "" or what to fix. `warning` says when ImageSize overrides the angiogram's size.
std::string ReadDetector(vtkImageData* angiogram, const int imageSize[2], double pixelSpacing,
                         Detector& d, std::string& warning)
{
  int dims[3] = { 0, 0, 0 };
  if (angiogram)
  {
    angiogram->GetDimensions(dims);
  }
  d.Size[0] = dims[0];
  d.Size[1] = dims[1];
  if (imageSize[0] != 0 || imageSize[1] != 0)
  {
    if (imageSize[0] < 1 || imageSize[1] < 1)
    {
      return "ImageSize must be 0 0 (the angiogram's) or a positive width and height in pixels "
             "(got " +
        std::to_string(imageSize[0]) + " x " + std::to_string(imageSize[1]) + ")";
    }
    if (angiogram && (dims[0] != imageSize[0] || dims[1] != imageSize[1]))
    {
      warning = "ImageSize " + std::to_string(imageSize[0]) + " x " + std::to_string(imageSize[1]) +
        " overrides the " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
        " angiogram";
    }
    d.Size[0] = imageSize[0];
    d.Size[1] = imageSize[1];
  }
  d.Spacing = afvtk::FieldValues(angiogram, "ImagerPixelSpacing");
  if (d.Spacing.empty())
  {
    d.Spacing = afvtk::FieldValues(angiogram, "PixelSpacing");
  }
  d.PixelMm = pixelSpacing > 0 ? pixelSpacing : d.Spacing.empty() ? 0.0 : d.Spacing[0];
  d.Distance = afvtk::FieldValues(angiogram, "SourceToDetectorDistance");
  d.Piercing = afvtk::FieldValues(angiogram, "PiercingPoint");
  return "";
}

/// The intrinsics the fit may hold: the focal length (FocalLength, else the source-to-detector
/// distance over the pixel spacing) and the piercing point (PiercingPoint when used, else the
/// angiogram's, else the image's centre); both known or the fit finds them.
void SetKnownIntrinsics(const Detector& d, double focalLength, bool usePiercingPoint,
                        const double piercingPoint[2], af::CameraFitOptions& options)
{
  double f = focalLength;
  if (!(f > 0) && !d.Distance.empty() && !d.Spacing.empty() && d.Spacing[0] > 0)
  {
    f = d.Distance[0] / d.Spacing[0];
  }
  double u0 = piercingPoint[0], v0 = piercingPoint[1];
  if (!usePiercingPoint)
  {
    u0 = v0 = std::nan("");
    if (d.Piercing.size() == 2)
    {
      u0 = d.Piercing[0];
      v0 = d.Piercing[1];
    }
    else if (d.Size[0] > 0)
    {
      u0 = 0.5 * (d.Size[0] - 1);
      v0 = 0.5 * (d.Size[1] - 1);
    }
  }
  if (f > 0 && std::isfinite(u0) && std::isfinite(v0))
  {
    options.HasKnownIntrinsics = true;
    const double fv = d.Spacing.size() == 2 && d.Spacing[1] > 0 && !(focalLength > 0)
      ? d.Distance[0] / d.Spacing[1]
      : f;
    options.KnownK << f, 0.0, u0, 0.0, fv, v0, 0.0, 0.0, 1.0;
  }
}

/// The camera's values, for the table and as field data: P first, the fit's quality, the
/// decomposition, the ParaView view camera, and the image size when known.
std::vector<Column> CameraColumns(const af::CameraFit& fit, std::size_t markers, const Detector& d,
                                  const af::ViewCamera& view, int width, int height)
{
  const af::CameraDecomposition& cam = fit.Camera;
  std::vector<double> matrix(12), rotation(9);
  for (int i = 0; i < 12; ++i)
  {
    matrix[i] = fit.P(i / 4, i % 4);
  }
  for (int i = 0; i < 9; ++i)
  {
    rotation[i] = cam.R(i / 3, i % 3);
  }
  const double inliers =
    static_cast<double>(std::count(fit.Inliers.begin(), fit.Inliers.end(), true));
  const double focalMm =
    d.PixelMm > 0 ? 0.5 * (std::abs(cam.Fu) + cam.Fv) * d.PixelMm : std::nan("");
  std::vector<Column> columns = {
    { af::field::ProjectionMatrix, matrix },
    { "RMSResidual", { fit.RmsPx } },
    { "Markers", { static_cast<double>(markers) } },
    { "Inliers", { inliers } },
    { "FocalLengthPixels", { std::abs(cam.Fu), cam.Fv } },
    { "FocalDistance", { focalMm } },
    { "PixelAspect", { cam.Fv / std::abs(cam.Fu) } },
    { "Skew", { cam.Skew } },
    { "PiercingPoint", { cam.U0, cam.V0 } },
    { af::field::SourcePosition, { cam.Source.x(), cam.Source.y(), cam.Source.z() } },
    { "Rotation", rotation },
    { "SourceStd",
      { Deviation(fit.SourceCovariance(0, 0)), Deviation(fit.SourceCovariance(1, 1)),
        Deviation(fit.SourceCovariance(2, 2)) } },
    { "PiercingStd",
      { Deviation(fit.PiercingCovariance(0, 0)), Deviation(fit.PiercingCovariance(1, 1)) } },
    { "PixelNoise", { fit.PixelNoise } },
    { "ConditionNumber", { fit.ConditionNumber } },
    { "Mirrored", { fit.Mirrored ? 1.0 : 0.0 } },
    { "ViewPosition", { cam.Source.x(), cam.Source.y(), cam.Source.z() } },
    { "ViewFocalPoint", { view.FocalPoint.x(), view.FocalPoint.y(), view.FocalPoint.z() } },
    { "ViewUp", { view.ViewUp.x(), view.ViewUp.y(), view.ViewUp.z() } },
    { "ViewAngle", { view.ViewAngle } },
    { "WindowCenter", { view.WindowCenter[0], view.WindowCenter[1] } },
  };
  if (d.Size[0] > 0)
  {
    columns.push_back({ af::field::ImageSize, { double(width), double(height) } });
  }
  return columns;
}

/// Ports 1 and 2: the source, the frustum at the detector's distance (or a quarter beyond the
/// markers) and every marker's ray, the camera's values as field data.
void WriteGeometry(const af::CameraFit& fit, const Markers& m, int width, int height,
                   double detector, vtkPolyData* geometry)
{
  const af::CameraDecomposition& cam = fit.Camera;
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
  const auto cell = [&](const char* what, const std::string& label, double residual, int inlier)
  {
    kind->InsertNextValue(what);
    rayLabel->InsertNextValue(label);
    rayResidual->InsertNextValue(residual);
    rayInlier->InsertNextValue(inlier);
  };
  const vtkIdType source = points->InsertNextPoint(cam.Source.data());
  verts->InsertNextCell(1, &source);
  cell("Source", "", std::nan(""), 1);
  const double corners[4][2] = {
    { -0.5, -0.5 }, { width - 0.5, -0.5 }, { width - 0.5, height - 0.5 }, { -0.5, height - 0.5 }
  };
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
    cell("Frustum", "", std::nan(""), 1);
  }
  for (std::size_t i = 0; i < m.X.size(); ++i)
  {
    // The ray of the marker's measured pixel, to the marker's depth and a little beyond.
    const double d = 1.15 * af::ProjectiveDepth(fit.P, m.X[i]);
    const af::Vec3 end = BackProject(fit.P, m.x[i].x(), m.x[i].y(), d);
    const vtkIdType ray[2] = { source, points->InsertNextPoint(end.data()) };
    lines->InsertNextCell(2, ray);
    cell("Ray", m.Labels[i], fit.Residuals[i], fit.Inliers[i] ? 1 : 0);
  }
  geometry->SetPoints(points);
  geometry->SetVerts(verts);
  geometry->SetLines(lines);
  for (vtkAbstractArray* a :
       std::initializer_list<vtkAbstractArray*>{ kind, rayLabel, rayResidual, rayInlier })
  {
    geometry->GetCellData()->AddArray(a);
  }
}

/// Port 2: every marker's measured and projected pixel, residual and inlier flag.
void WriteResiduals(const af::CameraFit& fit, const Markers& m, vtkTable* residualTable)
{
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
  for (std::size_t i = 0; i < m.X.size(); ++i)
  {
    const af::Vec2 p = af::Project(fit.P, m.X[i]);
    labelColumn->InsertNextValue(m.Labels[i]);
    measured->InsertNextTuple2(m.x[i].x(), m.x[i].y());
    projected->InsertNextTuple2(p.x(), p.y());
    residual->InsertNextValue(fit.Residuals[i]);
    inlier->InsertNextValue(fit.Inliers[i] ? 1 : 0);
  }
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
         labelColumn, measured, projected, residual, inlier })
  {
    residualTable->AddColumn(a);
  }
}

/// The markers paired by label and the detector (ReadDetector) from the filter's inputs; "" or
/// what to fix. `warnings` says what was left out or overridden.
std::string ReadInputs(vtkInformationVector** inputs, const int imageSize[2], double pixelSpacing,
                       Markers& m, Detector& d, std::vector<std::string>& warnings)
{
  std::string warning;
  std::string error =
    PairMarkers(vtkPointSet::GetData(inputs[0]), vtkPointSet::GetData(inputs[1]), m);
  if (error.empty())
  {
    error = ReadDetector(vtkImageData::GetData(inputs[2]), imageSize, pixelSpacing, d, warning);
  }
  if (!error.empty())
  {
    return error;
  }
  if (!m.Unmatched.empty())
  {
    std::string list;
    for (const std::string& l : m.Unmatched)
    {
      list += (list.empty() ? "'" : ", '") + l + "'";
    }
    warnings.push_back("image markers without a 3D position are left out: " + list);
  }
  if (!warning.empty())
  {
    warnings.push_back(warning);
  }
  return "";
}

/// The size of the image the view camera and frustum take: the detector's, or 2 u0 + 1 by
/// 2 v0 + 1 pixels when it is unknown.
void ViewSize(const Detector& d, const af::CameraDecomposition& cam, int& width, int& height)
{
  width = d.Size[0] > 0 ? d.Size[0] : static_cast<int>(std::ceil(2 * std::abs(cam.U0) + 1));
  height = d.Size[1] > 0 ? d.Size[1] : static_cast<int>(std::ceil(2 * cam.V0 + 1));
}

/// The markers' mean depth in front of the source under the fitted P, mm.
double MeanDepth(const af::CameraFit& fit, const Markers& m)
{
  double depth = 0.0;
  for (const af::Vec3& p : m.X)
  {
    depth += af::ProjectiveDepth(fit.P, p) / static_cast<double>(m.X.size());
  }
  return depth;
}

/// The camera's columns and the fit's model, reason and warnings: one row of the table, and the
/// same values as field data of the geometry.
void WriteCameraTable(const af::CameraFit& fit, const std::vector<Column>& columns, vtkTable* table,
                      vtkFieldData* fd)
{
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
  for (const Column& c : columns)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(c.Name.c_str());
    a->SetNumberOfComponents(static_cast<int>(c.Values.size()));
    a->InsertNextTuple(c.Values.data());
    table->AddColumn(a);
    afvtk::AddValues(fd, c.Name.c_str(), c.Values.data(), static_cast<int>(c.Values.size()));
  }
  for (const auto& s : strings)
  {
    vtkNew<vtkStringArray> a;
    a->SetName(s.first);
    a->InsertNextValue(s.second);
    table->AddColumn(a);
    afvtk::AddString(fd, s.first, s.second);
  }
}

/// The summary for the GUI (CameraInfo).
std::string Summary(const af::CameraFit& fit, std::size_t markers, double pixelMm)
{
  const af::CameraDecomposition& cam = fit.Camera;
  std::ostringstream info;
  info.setf(std::ios::fixed);
  info.precision(3);
  info << af::CameraModelName(fit.Model) << " camera from " << markers << " markers ("
       << std::count(fit.Inliers.begin(), fit.Inliers.end(), true) << " inliers): RMS " << fit.RmsPx
       << " px\nsource (" << cam.Source.x() << ", " << cam.Source.y() << ", " << cam.Source.z()
       << ") mm +- (" << Deviation(fit.SourceCovariance(0, 0)) << ", "
       << Deviation(fit.SourceCovariance(1, 1)) << ", " << Deviation(fit.SourceCovariance(2, 2))
       << "); piercing point (" << cam.U0 << ", " << cam.V0 << ") px; focal length "
       << std::abs(cam.Fu) << " px";
  if (pixelMm > 0)
  {
    info << " (" << 0.5 * (std::abs(cam.Fu) + cam.Fv) * pixelMm << " mm)";
  }
  info << "\n" << fit.Reason;
  for (const std::string& w : fit.Warnings)
  {
    info << "\nwarning: " << w;
  }
  return info.str();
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
     << indent << "PiercingPoint: " << this->PiercingPoint[0] << ", " << this->PiercingPoint[1]
     << "\n"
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
  if (!(this->InlierThreshold > 0) || !(this->PixelNoise >= 0) ||
      !std::isfinite(this->PixelNoise) || !(this->FocalLength >= 0) ||
      !std::isfinite(this->FocalLength) || !(this->PixelSpacing >= 0) ||
      !std::isfinite(this->PixelSpacing))
  {
    vtkAFErrorMacro(Label,
                    "InlierThreshold must be positive; PixelNoise, FocalLength and "
                    "PixelSpacing 0 (automatic) or positive");
    return 0;
  }

  // Pair the markers by label; read the angiogram's size, pixel spacing, source-to-detector
  // distance and piercing point.
  Markers m;
  Detector d;
  std::vector<std::string> warnings;
  std::string error = ReadInputs(inputs, this->ImageSize, this->PixelSpacing, m, d, warnings);
  if (!error.empty())
  {
    vtkAFErrorMacro(Label, error);
    return 0;
  }
  for (const std::string& w : warnings)
  {
    vtkAFWarningMacro(Label, w);
  }

  // Fit the camera.
  af::CameraFitOptions options;
  options.Model = static_cast<af::CameraModel>(this->CameraModel);
  options.Robust = this->Robust;
  options.InlierThreshold = this->InlierThreshold;
  options.PixelNoise = this->PixelNoise;
  SetKnownIntrinsics(d, this->FocalLength, this->UsePiercingPoint != 0, this->PiercingPoint,
                     options);
  af::CameraFit fit;
  if (!af::CalibrateCamera(m.X, m.x, options, fit, error))
  {
    vtkAFErrorMacro(Label, error);
    return 0;
  }
  for (const std::string& w : fit.Warnings)
  {
    vtkAFWarningMacro(Label, w);
  }

  // A ParaView camera: at the source, looking along the optical axis, up = -v (row 0 on top),
  // its focal point at the markers' mean depth.
  const double depth = MeanDepth(fit, m);
  if (d.Size[0] == 0)
  {
    vtkAFWarningMacro(Label,
                      "the image size is unknown (no angiogram on port 2, ImageSize 0 0); "
                      "the view camera and frustum take 2 u0 + 1 by 2 v0 + 1 pixels. Set "
                      "ImageSize or connect the angiogram");
  }
  int width = 0, height = 0;
  ViewSize(d, fit.Camera, width, height);
  const af::ViewCamera view = af::ViewOfDetector(fit.Camera, width, height, depth);

  // Port 0: the table, one row; port 1: source, frustum and rays with the same values as field
  // data; port 2: every marker's residual; the summary.
  WriteCameraTable(fit, CameraColumns(fit, m.X.size(), d, view, width, height), table,
                   geometry->GetFieldData());
  const double detector = !d.Distance.empty() && d.Distance[0] > 0 ? d.Distance[0] : 1.25 * depth;
  WriteGeometry(fit, m, width, height, detector, geometry);
  WriteResiduals(fit, m, residualTable);
  this->CameraInfo = Summary(fit, m.X.size(), d.PixelMm);
  return 1;
}
