#include "vtkAFPyramidRecord.h"

#include "vtkAFCommon.h"

#include "afFieldNames.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>

namespace afvtk
{
namespace
{
std::string FieldString(vtkFieldData* fd, const char* name)
{
  auto* strings = vtkStringArray::SafeDownCast(fd->GetAbstractArray(name));
  return strings && strings->GetNumberOfValues() > 0 ? strings->GetValue(0) : std::string();
}

/// The first value of a field-data entry, or `fallback`.
double FieldValue(vtkFieldData* fd, const char* name, double fallback)
{
  vtkDataArray* a = fd->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : fallback;
}
} // namespace

af::DetectorCamera PyramidRecord::Detector() const
{
  af::DetectorCamera camera;
  camera.PixelStep = this->Geometry.PixelStep;
  camera.P = af::DetectorCamera::DetectorP(this->Geometry.P, camera.PixelStep);
  camera.ImageSize = this->ImageSize;
  camera.Mirrored = this->Geometry.P.leftCols<3>().determinant() < 0;
  return camera;
}

void WritePyramidRecord(const PyramidRecord& record, vtkImageData* pyramid)
{
  namespace field = af::field;
  const af::PyramidGeometry& g = record.Geometry;
  vtkFieldData* fd = pyramid->GetFieldData();
  AddMatrix(fd, field::ProjectionMatrix, record.Detector().P);
  const double pixelStep = g.PixelStep;
  AddValues(fd, field::PixelStep, &pixelStep, 1);
  const double size[2] = { double(record.ImageSize[0]), double(record.ImageSize[1]) };
  AddValues(fd, field::ImageSize, size, 2);
  vtkNew<vtkDoubleArray> depths;
  depths->SetName(field::PyramidDepths);
  depths->SetNumberOfTuples(g.Slices);
  for (int k = 0; k < g.Slices; ++k)
  {
    depths->SetValue(k, g.Depth(k));
  }
  fd->AddArray(depths);
  const double spacing = g.DepthStep();
  AddValues(fd, field::PyramidSliceSpacing, &spacing, 1);
  AddValues(fd, field::AntialiasingSigma, &g.AntialiasingSigma, 1);
  AddValues(fd, field::FeatherSigma, &g.FeatherSigma, 1);
  const double supersampling = g.Supersampling;
  AddValues(fd, field::Supersampling, &supersampling, 1);
  AddValues(fd, field::PixelTent, &g.PixelTent, 1);
  AddString(fd, field::PyramidInterpolation, record.Interpolation);
  const af::Vec3 source = -g.P.leftCols<3>().inverse() * g.P.col(3);
  AddValues(fd, field::SourcePosition, source.data(), 3);
  if (record.HasVolume)
  {
    // Over Projection checks that a source volume connected for its gradients is this one.
    const std::vector<double> grid = af::GridRecord(record.Volume);
    AddValues(fd, field::VolumeGrid, grid.data(), static_cast<int>(grid.size()));
    const double edges = record.VolumeEndsAtOuterSamples ? 1.0 : 0.0;
    AddValues(fd, field::VolumeEdges, &edges, 1);
  }
  if (!record.ViewName.empty())
  {
    AddString(fd, field::ViewName, record.ViewName);
  }
}

std::string ReadPyramidRecord(vtkImageData* pyramid, PyramidRecord& record)
{
  namespace field = af::field;
  record = PyramidRecord();
  if (!pyramid || pyramid->GetNumberOfPoints() == 0)
  {
    return "the input holds no pyramid; connect a Perspective Pyramid output";
  }
  vtkFieldData* fd = pyramid->GetFieldData();
  af::Mat34 P;
  vtkDataArray* depths = fd->GetArray(field::PyramidDepths);
  if (!ReadProjectionMatrix(pyramid, P).empty() || !depths)
  {
    return "the input has no pyramid camera (field data ProjectionMatrix and PyramidDepths); "
           "connect a Perspective Pyramid output";
  }
  int extent[6];
  pyramid->GetExtent(extent);
  const vtkIdType slices = extent[5] - extent[4] + 1;
  if (depths->GetNumberOfTuples() != slices || slices < 2)
  {
    return "the input's PyramidDepths does not match its slices; connect the Perspective "
           "Pyramid output unchanged";
  }
  // A coarser pyramid (PixelStep s) is the pyramid of the camera whose pixel u' is u / s.
  const double s = FieldValue(fd, field::PixelStep, 1.0);
  const std::string stepProblem = af::CheckPixelStep(s, false, "the input's PixelStep");
  if (!stepProblem.empty())
  {
    return stepProblem + "; connect the Perspective Pyramid output unchanged";
  }
  af::PyramidGeometry& g = record.Geometry;
  g.PixelStep = static_cast<int>(s);
  af::DetectorCamera detector;
  detector.P = P;
  detector.PixelStep = g.PixelStep;
  g.P = detector.SteppedP();
  g.I0 = extent[0];
  g.I1 = extent[1];
  g.J0 = extent[2];
  g.J1 = extent[3];
  g.Slices = static_cast<int>(slices);
  g.FarDepth = depths->GetComponent(0, 0);
  g.NearDepth = depths->GetComponent(slices - 1, 0);
  if (!(g.NearDepth > 0) || !(g.FarDepth > g.NearDepth))
  {
    return "the input's PyramidDepths are not positive and decreasing; connect the Perspective "
           "Pyramid output unchanged";
  }
  g.AntialiasingSigma = FieldValue(fd, field::AntialiasingSigma, 0.0);
  g.FeatherSigma = FieldValue(fd, field::FeatherSigma, 0.0);
  g.Supersampling = static_cast<int>(FieldValue(fd, field::Supersampling, 1.0));
  g.PixelTent = FieldValue(fd, field::PixelTent, 0.0);

  record.ImageSize = { g.PixelStep * extent[1] + 1, g.PixelStep * extent[3] + 1 };
  vtkDataArray* imageSize = fd->GetArray(field::ImageSize);
  if (imageSize && imageSize->GetNumberOfComponents() * imageSize->GetNumberOfTuples() >= 2)
  {
    const bool oneTuple = imageSize->GetNumberOfComponents() >= 2;
    record.ImageSize = { static_cast<int>(imageSize->GetComponent(0, 0)),
                         static_cast<int>(oneTuple ? imageSize->GetComponent(0, 1)
                                                   : imageSize->GetComponent(1, 0)) };
  }
  record.Interpolation = FieldString(fd, field::PyramidInterpolation);
  record.HasVolume = af::GridFromRecord(FieldValues(pyramid, field::VolumeGrid), record.Volume);
  record.VolumeEndsAtOuterSamples = FieldValue(fd, field::VolumeEdges, 0.0) != 0.0;
  record.ViewName = FieldString(fd, field::ViewName);
  return "";
}
} // namespace afvtk
