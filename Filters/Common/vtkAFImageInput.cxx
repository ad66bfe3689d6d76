#include "vtkAFImageInput.h"

#include "vtkAFCommon.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <vtkTemplateAliasMacro.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace afvtk
{
const float* FloatSamples(vtkDataArray* scalars, std::vector<float>& copy)
{
  copy.clear();
  if (scalars->GetDataType() == VTK_FLOAT && scalars->GetNumberOfComponents() == 1)
  {
    // Float input is read in place: copying a large volume costs more than resampling it.
    return static_cast<const float*>(scalars->GetVoidPointer(0));
  }
  const vtkIdType count = scalars->GetNumberOfTuples();
  copy.resize(static_cast<std::size_t>(count));
  if (scalars->GetNumberOfComponents() == 1)
  {
    switch (scalars->GetDataType())
    {
      vtkTemplateMacro({
        const auto* source = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
        std::transform(source, source + count, copy.begin(),
                       [](VTK_TT v) { return static_cast<float>(v); });
        return copy.data();
      });
      default:
        break;
    }
  }
  for (vtkIdType n = 0; n < count; ++n)
  {
    copy[n] = static_cast<float>(scalars->GetComponent(n, 0));
  }
  return copy.data();
}

std::string ReadVolumeInput(vtkImageData* image, vtkDataArray* chosen, VolumeInput& in)
{
  if (!image)
  {
    return "the input is not image data; connect a volume (vtkImageData)";
  }
  image->GetDimensions(in.Dimensions);
  if (in.Dimensions[0] < 1 || in.Dimensions[1] < 1 || in.Dimensions[2] < 1 ||
      image->GetNumberOfPoints() == 0)
  {
    return "the input volume is empty";
  }
  vtkDataArray* scalars = chosen ? chosen : image->GetPointData()->GetScalars();
  if (!scalars)
  {
    return "the input has no point scalars; choose the array to resample";
  }
  if (scalars->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    return "the chosen array is not a point array of the input volume";
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    return "the input scalars have " + std::to_string(scalars->GetNumberOfComponents()) +
      " components; resampling needs one";
  }
  const double* spacing = image->GetSpacing();
  for (int i = 0; i < 3; ++i)
  {
    if (!std::isfinite(spacing[i]) || spacing[i] <= 0)
    {
      std::ostringstream msg;
      msg << "the input's spacing along axis " << i << " is " << spacing[i]
          << "; it must be positive and finite";
      return msg.str();
    }
  }
  in.Origin = af::Vec3(image->GetOrigin());
  in.Spacing = af::Vec3(spacing);
  const vtkMatrix3x3* d = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      in.Direction(r, c) = d->GetElement(r, c);
    }
  }
  if (!in.Origin.allFinite() || !in.Direction.allFinite() ||
      std::abs(in.Direction.determinant()) < 1e-6)
  {
    return "the input's origin or direction matrix is not finite or not invertible";
  }
  // Origin is the position of index (0, 0, 0); the first sample sits at the extent's start.
  int extent[6];
  image->GetExtent(extent);
  in.Origin += in.Direction * in.Spacing.cwiseProduct(af::Vec3(extent[0], extent[2], extent[4]));
  const vtkIdType count = scalars->GetNumberOfTuples();
  in.Data = FloatSamples(scalars, in.Voxels);
  in.Minimum = count > 0 ? *std::min_element(in.Data, in.Data + count) : 0.0;
  in.ArrayName = scalars->GetName() ? scalars->GetName() : "Intensity";
  return "";
}

std::string VolumeInputCache::Read(vtkImageData* image, vtkDataArray* chosen)
{
  vtkDataArray* scalars = chosen ? chosen : image->GetPointData()->GetScalars();
  const af::GridGeometry grid = GridOfImage(image);
  const af::GridGeometry& g = this->Geometry;
  this->Fresh = !(this->Valid && scalars && scalars == this->Array &&
                  scalars->GetMTime() == this->Time && grid.Dimensions == g.Dimensions &&
                  grid.Origin == g.Origin && grid.Spacing == g.Spacing &&
                  grid.Direction == g.Direction);
  if (!this->Fresh)
  {
    return "";
  }
  this->Valid = false;
  this->Input = VolumeInput();
  const std::string problem = ReadVolumeInput(image, chosen, this->Input);
  if (problem.empty())
  {
    this->Geometry = grid;
    this->Array = scalars;
    this->Time = scalars ? scalars->GetMTime() : 0;
    this->Valid = true;
  }
  return problem;
}

bool GridFromInformation(vtkInformation* info, af::GridGeometry& grid)
{
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return false;
  }
  int extent[6];
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  for (int a = 0; a < 3; ++a)
  {
    grid.Dimensions[a] = extent[2 * a + 1] - extent[2 * a] + 1;
  }
  double spacing[3] = { 1, 1, 1 }, origin[3] = { 0, 0, 0 };
  if (info->Has(vtkDataObject::SPACING()))
  {
    info->Get(vtkDataObject::SPACING(), spacing);
  }
  if (info->Has(vtkDataObject::ORIGIN()))
  {
    info->Get(vtkDataObject::ORIGIN(), origin);
  }
  grid.Spacing = af::Vec3(spacing);
  grid.Origin = af::Vec3(origin);
  grid.Direction = af::Mat3::Identity();
  if (info->Has(vtkDataObject::DIRECTION()))
  {
    double d[9];
    info->Get(vtkDataObject::DIRECTION(), d);
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        grid.Direction(r, c) = d[3 * r + c];
      }
    }
  }
  // The grid's origin is its first sample's position (index 0 sits at the extent's start).
  grid.Origin += grid.Direction * grid.Spacing.cwiseProduct(af::Vec3(extent[0], extent[2], extent[4]));
  return grid.Dimensions[0] > 0 && grid.Dimensions[1] > 0 && grid.Dimensions[2] > 0;
}

void SetGridInformation(vtkInformation* info, const af::GridGeometry& grid)
{
  afvtk::AnnounceVolume(info, grid.Dimensions.data(), grid.Origin, grid.Spacing, grid.Direction);
}

af::GridGeometry WholeGridOf(vtkImageData* image, const VolumeInput& input, vtkInformation* info,
                             int held[6])
{
  const int* whole = info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT());
  image->GetExtent(held);
  af::GridGeometry grid = GridOf(input);
  for (int a = 0; a < 3; ++a)
  {
    grid.Dimensions[a] = whole[2 * a + 1] - whole[2 * a] + 1;
    held[2 * a] -= whole[2 * a];
    held[2 * a + 1] -= whole[2 * a];
  }
  grid.Origin = af::Vec3(image->GetOrigin()) +
    input.Direction * input.Spacing.cwiseProduct(af::Vec3(whole[0], whole[2], whole[4]));
  return grid;
}

af::GridGeometry GridOf(const VolumeInput& input)
{
  af::GridGeometry grid;
  grid.Dimensions = { input.Dimensions[0], input.Dimensions[1], input.Dimensions[2] };
  grid.Origin = input.Origin;
  grid.Spacing = input.Spacing;
  grid.Direction = input.Direction;
  return grid;
}

void SetImageGeometry(vtkImageData* image, const int dims[3], const af::Vec3& origin,
                      const af::Vec3& spacing, const af::Mat3& direction)
{
  image->SetExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1);
  image->SetOrigin(origin.data());
  image->SetSpacing(spacing.data());
  image->SetDirectionMatrix(direction(0, 0), direction(0, 1), direction(0, 2), direction(1, 0),
                            direction(1, 1), direction(1, 2), direction(2, 0), direction(2, 1),
                            direction(2, 2));
}
af::GridGeometry GridOfImage(vtkImageData* image)
{
  af::GridGeometry grid;
  int extent[6];
  image->GetExtent(extent);
  for (int a = 0; a < 3; ++a)
  {
    grid.Dimensions[a] = std::max(0, extent[2 * a + 1] - extent[2 * a] + 1);
  }
  grid.Spacing = af::Vec3(image->GetSpacing());
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      grid.Direction(r, c) = image->GetDirectionMatrix()->GetElement(r, c);
    }
  }
  grid.Origin = af::Vec3(image->GetOrigin()) +
    grid.Direction * grid.Spacing.cwiseProduct(af::Vec3(extent[0], extent[2], extent[4]));
  return grid;
}
} // namespace afvtk
